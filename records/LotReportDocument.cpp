// The lot's report page: HTML in the subset QTextDocument lays out (tables, widths, colours), so
// that the browser and the PDF show the same page.
#include "LotReportDocument.h"

#include <QBuffer>
#include <QFileInfo>
#include <QGuiApplication>
#include <QPageLayout>
#include <QPageSize>
#include <QPdfWriter>
#include <QSaveFile>
#include <QTextDocument>

#include <algorithm>

namespace sorter {

namespace {

QString esc(const QString& s) {
    return s.toHtmlEscaped();
}

QString when(const QDateTime& t) {
    return t.isValid() ? t.toUTC().toString(QStringLiteral("yyyy-MM-dd HH:mm:ss")) + " UTC"
                       : QStringLiteral("-");
}

QString share(int n, int of) {
    return of > 0 ? QString::number(100.0 * n / of, 'f', 1) + " %" : QStringLiteral("-");
}

// Rows of name, count, share for one tally.
template <class Map, class Name> QString countRows(const Map& tally, int total, Name name) {
    QString rows;
    for (const auto& [key, n] : tally)
        rows += QStringLiteral("<tr><td>%1</td><td align=\"right\">%2</td>"
                               "<td align=\"right\">%3</td></tr>")
                    .arg(esc(name(key)))
                    .arg(n)
                    .arg(share(n, total));
    return rows;
}

QString table(const QString& title, const QString& head, const QString& rows) {
    return QStringLiteral("<h2>%1</h2><table border=\"1\" cellspacing=\"0\" cellpadding=\"4\">"
                          "<tr>%2</tr>%3</table>")
        .arg(title, head,
             rows.isEmpty() ? QStringLiteral("<tr><td colspan=\"3\">none</td></tr>") : rows);
}

QString histogramRows(const LotReport& r) {
    const int peak =
        r.histogram.empty() ? 0 : *std::max_element(r.histogram.begin(), r.histogram.end());
    QString rows;
    for (std::size_t k = 0; k < r.histogram.size(); ++k) {
        const int n = r.histogram[k];
        const double from = r.histogramFromMm + 5.0 * double(k);
        const int width = peak > 0 ? std::max(1, 300 * n / peak) : 1;
        rows += QStringLiteral("<tr><td>%1 - %2 mm</td><td align=\"right\">%3</td><td>"
                               "<table cellspacing=\"0\" cellpadding=\"0\"><tr>"
                               "<td width=\"%4\" bgcolor=\"%5\">&nbsp;</td></tr></table>"
                               "</td></tr>")
                    .arg(from, 0, 'f', 0)
                    .arg(from + 5, 0, 'f', 0)
                    .arg(n)
                    .arg(width)
                    .arg(n > 0 ? QStringLiteral("#3a7d44") : QStringLiteral("#ffffff"));
    }
    return rows;
}

} // namespace

QString lotReportHtml(const LotReport& r) {
    const LotInfo& lot = r.lot;
    const int sorted = r.perOutcome.count(QStringLiteral("sorted"))
                           ? r.perOutcome.at(QStringLiteral("sorted"))
                           : 0;
    QString h = QStringLiteral("<!DOCTYPE html><html><head><meta charset=\"utf-8\">"
                               "<title>Lot %1: %2</title></head><body>")
                    .arg(lot.id)
                    .arg(esc(lot.name));
    h += QStringLiteral("<h1>Lot %1: %2</h1>").arg(lot.id).arg(esc(lot.name));
    h += QStringLiteral("<table cellpadding=\"2\">"
                        "<tr><td>Grower</td><td>%1</td></tr><tr><td>Variety</td><td>%2</td></tr>"
                        "<tr><td>Note</td><td>%3</td></tr>"
                        "<tr><td>Opened</td><td>%4</td></tr><tr><td>Closed</td><td>%5</td></tr>"
                        "<tr><td>First record</td><td>%6</td></tr>"
                        "<tr><td>Last record</td><td>%7</td></tr>"
                        "<tr><td>Fruit</td><td>%8 (%9 sorted)</td></tr>"
                        "<tr><td>Fruit per minute</td><td>%10</td></tr></table>")
             .arg(esc(lot.grower), esc(lot.variety), esc(lot.note), when(lot.startUtc),
                  lot.open() ? QStringLiteral("open") : when(lot.endUtc), when(r.firstUtc),
                  when(r.lastUtc))
             .arg(r.fruit)
             .arg(sorted)
             .arg(r.fruitPerMinute, 0, 'f', 1);
    const QString countHead = QStringLiteral("<th>%1</th><th>fruit</th><th>share</th>");
    h += table(QStringLiteral("Grades"), countHead.arg(QStringLiteral("grade")),
               countRows(r.perGrade, r.fruit, [](const QString& g) { return g; }));
    h += table(QStringLiteral("Bins"), countHead.arg(QStringLiteral("bin")),
               countRows(r.perBin, sorted, [](int b) { return QStringLiteral("bin %1").arg(b); }));
    h += table(QStringLiteral("Outcomes"), countHead.arg(QStringLiteral("outcome")),
               countRows(r.perOutcome, r.fruit, [](const QString& o) { return o; }));
    h += table(QStringLiteral("Not sorted, and why"), countHead.arg(QStringLiteral("reason")),
               countRows(r.missReasons, r.fruit, [](const QString& o) { return o; }));
    h += QStringLiteral("<h2>Sizes</h2><p>Diameter: smallest %1 mm; 10th percentile %2 mm, "
                        "median %3 mm, 90th percentile %4 mm; largest %5 mm.</p>")
             .arg(r.diameterMin, 0, 'f', 1)
             .arg(r.diameterP10, 0, 'f', 1)
             .arg(r.diameterP50, 0, 'f', 1)
             .arg(r.diameterP90, 0, 'f', 1)
             .arg(r.diameterMax, 0, 'f', 1);
    h += QStringLiteral("<table cellspacing=\"0\" cellpadding=\"2\"><tr><th>diameter</th>"
                        "<th>fruit</th><th></th></tr>%1</table>")
             .arg(histogramRows(r));
    h += QStringLiteral("</body></html>");
    return h;
}

Result<qint64> saveLotReport(const LotReport& report, const QString& path) {
    const QString suffix = QFileInfo(path).suffix().toLower();
    const bool pdf = suffix == QLatin1String("pdf");
    if (!pdf && suffix != QLatin1String("html") && suffix != QLatin1String("htm"))
        return Result<qint64>::failure(path.toStdString() +
                                       ": name the report .pdf, .html or .htm");
    QByteArray bytes;
    if (pdf) {
        if (!qobject_cast<QGuiApplication*>(QCoreApplication::instance()))
            return Result<qint64>::failure(
                "a PDF report needs the operator application; save it as .html here");
        QBuffer buffer(&bytes);
        buffer.open(QIODevice::WriteOnly);
        QPdfWriter writer(&buffer); // the PDF is whole once print() has ended its painter
        writer.setTitle(QStringLiteral("Lot %1: %2").arg(report.lot.id).arg(report.lot.name));
        writer.setCreator(QStringLiteral("Sorter"));
        writer.setPageSize(QPageSize(QPageSize::A4));
        writer.setPageMargins(QMarginsF(15, 15, 15, 15), QPageLayout::Millimeter);
        QTextDocument doc;
        doc.setHtml(lotReportHtml(report));
        doc.print(&writer);
    } else {
        bytes = lotReportHtml(report).toUtf8();
    }
    QSaveFile out(path);
    if (!out.open(QIODevice::WriteOnly) || out.write(bytes) != bytes.size() || !out.commit())
        return Result<qint64>::failure(path.toStdString() + ": not written (" +
                                       out.errorString().toStdString() +
                                       "); check the folder exists and may be written");
    return Result<qint64>::success(bytes.size());
}

} // namespace sorter
