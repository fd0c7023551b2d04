// sorter: the operator application. With no arguments it runs the cell in simulation.
#include "ui/MainWindow.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QTimer>

#include <cstdio>

int main(int argc, char** argv) {
    QApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("Sorter"));
    QApplication::setOrganizationName(QStringLiteral("Sorter"));
    QApplication::setApplicationVersion(QStringLiteral(SORTER_VERSION));

    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("Machine-vision fruit-sorting cell: operator application."));
    parser.addHelpOption();
    parser.addVersionOption();
    const QCommandLineOption quitAfter(QStringLiteral("quit-after"),
                                       QStringLiteral("Close the window after MS milliseconds."),
                                       QStringLiteral("MS"));
    const QCommandLineOption screenshot(QStringLiteral("screenshot"),
                                        QStringLiteral("Save the window as a PNG, then quit."),
                                        QStringLiteral("FILE"));
    const QCommandLineOption afterMs(QStringLiteral("after-ms"),
                                     QStringLiteral("With --screenshot: wait MS milliseconds first "
                                                    "(default 500)."),
                                     QStringLiteral("MS"));
    parser.addOptions({quitAfter, screenshot, afterMs});
    parser.process(app);

    auto parseMs = [&](const QCommandLineOption& o, int fallback) {
        if (!parser.isSet(o))
            return fallback;
        bool ok = false;
        const int v = parser.value(o).toInt(&ok);
        if (!ok || v < 0) {
            std::fprintf(stderr, "sorter: --%s needs a non-negative number of milliseconds\n",
                         qPrintable(o.names().first()));
            std::exit(2);
        }
        return v;
    };

    sorter::ui::MainWindow window;
    window.show();

    if (parser.isSet(screenshot)) {
        const QString file = parser.value(screenshot);
        QTimer::singleShot(parseMs(afterMs, 500), &window, [&window, file] {
            const bool saved = window.grab().save(file, "PNG");
            if (!saved)
                std::fprintf(stderr, "sorter: cannot write the screenshot to %s\n",
                             qPrintable(file));
            QApplication::exit(saved ? 0 : 1);
        });
    }
    if (parser.isSet(quitAfter))
        QTimer::singleShot(parseMs(quitAfter, 0), &window, &QWidget::close);
    return app.exec();
}
