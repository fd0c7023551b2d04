// The main window starts, shows the hardware model it was given, and closes cleanly.
#include "core/Angles.h"
#include "ui/MainWindow.h"

#include <QTableWidget>
#include <QtTest>

using namespace sorter;

class TestMainWindow : public QObject {
    Q_OBJECT
  private slots:
    void showsTheArmItWasGiven();
    void closesCleanly();
};

void TestMainWindow::showsTheArmItWasGiven() {
    ArmModel arm = ArmModel::paper();
    arm.dh[2].aMm = 101.5;
    arm.limits[1] = {degToRad(-45), degToRad(120)};
    ui::MainWindow w(arm);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    auto* table = w.findChild<QTableWidget*>(QStringLiteral("dhTable"));
    QVERIFY(table);
    QCOMPARE(table->rowCount(), 4);
    QCOMPARE(table->item(2, 0)->text(), QStringLiteral("101.50"));
    QCOMPARE(table->item(0, 1)->text(), QStringLiteral("95.00"));
    QCOMPARE(table->item(1, 4)->text(), QStringLiteral("-45.0"));
    QCOMPARE(table->item(1, 5)->text(), QStringLiteral("120.0"));
}

void TestMainWindow::closesCleanly() {
    auto* w = new ui::MainWindow;
    w->setAttribute(Qt::WA_DeleteOnClose);
    QPointer<ui::MainWindow> guard(w);
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w));
    QVERIFY(w->close());
    QTRY_VERIFY(guard.isNull());
}

QTEST_MAIN(TestMainWindow)
#include "tst_mainwindow.moc"
