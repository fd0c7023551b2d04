// Label placement in the live view: labels never cover each other when there is room, stay next
// to their own fruit and inside the view, and prefer places clear of other fruit.
#include "ui/LabelLayout.h"

#include <QtTest>

#include <random>

using namespace sorter::ui;

namespace {

double overlapArea(const QRectF& a, const QRectF& b) {
    const QRectF i = a.intersected(b);
    return i.isValid() ? i.width() * i.height() : 0.0;
}

// Distance between the label and its fruit's box (0 when touching or overlapping).
double gapTo(const QRectF& label, const QRectF& fruit) {
    const double dx = std::max({0.0, fruit.left() - label.right(), label.left() - fruit.right()});
    const double dy = std::max({0.0, fruit.top() - label.bottom(), label.top() - fruit.bottom()});
    return std::hypot(dx, dy);
}

} // namespace

class TestLabelLayout : public QObject {
    Q_OBJECT
  private slots:
    void aLoneLabelSitsUnderItsFruit();
    void aClusterGetsLabelsClearOfEachOther();
    void labelsStayInsideTheView();
};

void TestLabelLayout::aLoneLabelSitsUnderItsFruit() {
    const QRectF fruit(100, 100, 40, 40);
    const auto r = placeLabels({fruit}, {QSizeF(120, 16)}, QRectF(0, 0, 800, 600));
    QCOMPARE(r.size(), size_t(1));
    QCOMPARE(r[0].center().x(), fruit.center().x());
    QCOMPARE(r[0].top(), fruit.bottom() + 2);
}

void TestLabelLayout::aClusterGetsLabelsClearOfEachOther() {
    // The live view's worst case: fruit touching in a diagonal row (as the simulation drops
    // them), with labels wider than the fruit. The old rule (centred under each centroid) put
    // neighbouring labels on top of each other here.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(-6, 6);
    for (int trial = 0; trial < 50; ++trial) {
        std::vector<QRectF> fruit;
        std::vector<QSizeF> sizes;
        for (int i = 0; i < 6; ++i) {
            fruit.emplace_back(300 + 45 * i + jitter(rng), 250 + 12 * i + jitter(rng), 48, 48);
            sizes.emplace_back(170, 16);
        }
        // The case is a real one: labels centred under their fruit would overlap.
        int naiveOverlaps = 0;
        for (std::size_t i = 0; i < fruit.size(); ++i)
            for (std::size_t j = 0; j < i; ++j) {
                auto under = [&](std::size_t k) {
                    return QRectF(fruit[k].center().x() - 85, fruit[k].center().y() + 10, 170, 16);
                };
                naiveOverlaps += overlapArea(under(i), under(j)) > 0;
            }
        QVERIFY(naiveOverlaps > 0);
        const QRectF view(0, 0, 930, 560);
        const auto labels = placeLabels(fruit, sizes, view);
        QCOMPARE(labels.size(), fruit.size());
        for (std::size_t i = 0; i < labels.size(); ++i) {
            QVERIFY(view.contains(labels[i]));
            QCOMPARE(labels[i].size(), sizes[i]);
            // Near its own fruit: within five label heights (the view draws a leader line
            // to a label that does not touch its fruit).
            QVERIFY2(gapTo(labels[i], fruit[i]) <= 5 * 18, qPrintable(QString::number(trial)));
            for (std::size_t j = 0; j < i; ++j)
                QVERIFY2(
                    overlapArea(labels[i], labels[j]) == 0,
                    qPrintable(
                        QStringLiteral("trial %1: labels %2 and %3").arg(trial).arg(i).arg(j)));
        }
    }
}

void TestLabelLayout::labelsStayInsideTheView() {
    // A fruit at the bottom right corner: its label goes above or left, whole.
    const QRectF view(0, 0, 400, 300);
    const QRectF fruit(360, 260, 40, 40);
    const auto r = placeLabels({fruit}, {QSizeF(150, 16)}, view);
    QVERIFY(view.contains(r[0]));
    QCOMPARE(overlapArea(r[0], fruit), 0.0);
}

QTEST_MAIN(TestLabelLayout)
#include "tst_labellayout.moc"
