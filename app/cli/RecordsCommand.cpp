// sorter-cli records: the lots in a records file, a lot's records, its CSV and its report.
#include "Commands.h"

#include "CliSupport.h"
#include "records/LineServer.h"
#include "records/LotReportDocument.h"
#include "records/RecordStore.h"

#include <QDir>
#include <QJsonArray>
#include <QJsonObject>
#include <QTextStream>

#include <memory>

namespace sorter::cli {

namespace {

QJsonObject lotJson(const LotInfo& l) {
    return QJsonObject{
        {QStringLiteral("id"), l.id},
        {QStringLiteral("name"), l.name},
        {QStringLiteral("grower"), l.grower},
        {QStringLiteral("variety"), l.variety},
        {QStringLiteral("note"), l.note},
        {QStringLiteral("start"), l.startUtc.toString(Qt::ISODateWithMs)},
        {QStringLiteral("end"),
         l.open() ? QJsonValue() : QJsonValue(l.endUtc.toString(Qt::ISODateWithMs))}};
}

QJsonObject recordJson(const FruitRecord& r) {
    QJsonObject o{{QStringLiteral("time"), r.timeUtc.toString(Qt::ISODateWithMs)},
                  {QStringLiteral("cell"), r.cell},
                  {QStringLiteral("sequence"), r.sequence},
                  {QStringLiteral("table_mm"), QJsonArray{r.xMm, r.yMm}},
                  {QStringLiteral("diameter_mm"), r.diameterMm},
                  {QStringLiteral("flattening"), r.flattening},
                  {QStringLiteral("grade"), r.grade},
                  {QStringLiteral("grade_name"), r.gradeName},
                  {QStringLiteral("bin"), r.bin},
                  {QStringLiteral("outcome"), r.outcome},
                  {QStringLiteral("reason"), r.reason},
                  {QStringLiteral("attempts"), r.attempts},
                  {QStringLiteral("cycle_s"), r.cycleS},
                  {QStringLiteral("simulated"), r.simulated}};
    if (r.trueDiameterMm)
        o.insert(QStringLiteral("true_diameter_mm"), *r.trueDiameterMm);
    if (r.trueBin)
        o.insert(QStringLiteral("true_bin"), *r.trueBin);
    if (r.hueDeg)
        o.insert(QStringLiteral("hue_deg"), *r.hueDeg);
    if (r.chroma)
        o.insert(QStringLiteral("chroma"), *r.chroma);
    if (r.colourShare)
        o.insert(QStringLiteral("colour_share"), *r.colourShare);
    if (!r.stage.isEmpty())
        o.insert(QStringLiteral("stage"), r.stage);
    if (r.cci)
        o.insert(QStringLiteral("cci"), *r.cci);
    return o;
}

template <class Map> QJsonObject countsJson(const Map& m) {
    QJsonObject o;
    for (const auto& [key, n] : m) {
        if constexpr (std::is_same_v<std::decay_t<decltype(key)>, int>)
            o.insert(QString::number(key), n);
        else
            o.insert(key, n);
    }
    return o;
}

QJsonObject reportJson(const LotReport& r) {
    QJsonArray histogram;
    for (int n : r.histogram)
        histogram.append(n);
    return QJsonObject{
        {QStringLiteral("lot"), lotJson(r.lot)},
        {QStringLiteral("fruit"), r.fruit},
        {QStringLiteral("per_outcome"), countsJson(r.perOutcome)},
        {QStringLiteral("per_grade"), countsJson(r.perGrade)},
        {QStringLiteral("per_bin"), countsJson(r.perBin)},
        {QStringLiteral("miss_reasons"), countsJson(r.missReasons)},
        {QStringLiteral("diameter_mm"), QJsonObject{{QStringLiteral("min"), r.diameterMin},
                                                    {QStringLiteral("p10"), r.diameterP10},
                                                    {QStringLiteral("median"), r.diameterP50},
                                                    {QStringLiteral("p90"), r.diameterP90},
                                                    {QStringLiteral("max"), r.diameterMax}}},
        {QStringLiteral("histogram"), QJsonObject{{QStringLiteral("from_mm"), r.histogramFromMm},
                                                  {QStringLiteral("step_mm"), 5},
                                                  {QStringLiteral("counts"), histogram}}},
        {QStringLiteral("first"), r.firstUtc.toString(Qt::ISODateWithMs)},
        {QStringLiteral("last"), r.lastUtc.toString(Qt::ISODateWithMs)},
        {QStringLiteral("fruit_per_minute"), r.fruitPerMinute}};
}

QString reportText(const LotReport& r) {
    QString text;
    QTextStream ts(&text);
    ts << "lot " << r.lot.id << " " << r.lot.name;
    if (!r.lot.grower.isEmpty())
        ts << " (" << r.lot.grower << (r.lot.variety.isEmpty() ? "" : ", ") << r.lot.variety << ")";
    ts << ": " << r.fruit << " fruit, " << r.firstUtc.toString(Qt::ISODate) << " to "
       << r.lastUtc.toString(Qt::ISODate) << ", " << formatNumber(r.fruitPerMinute, 1)
       << " fruit/min\n";
    for (const auto& [outcome, n] : r.perOutcome)
        ts << "  " << outcome << ": " << n << " ("
           << formatNumber(100.0 * n / std::max(1, r.fruit), 1) << " %)\n";
    for (const auto& [grade, n] : r.perGrade)
        ts << "  grade " << grade << ": " << n << '\n';
    for (const auto& [bin, n] : r.perBin)
        ts << "  bin " << bin << ": " << n << " sorted\n";
    for (const auto& [why, n] : r.missReasons)
        ts << "  not sorted, " << why << ": " << n << '\n';
    ts << "  diameter: " << formatNumber(r.diameterMin, 1) << " - "
       << formatNumber(r.diameterMax, 1) << " mm, median " << formatNumber(r.diameterP50, 1)
       << " mm (10 - 90 %: " << formatNumber(r.diameterP10, 1) << " - "
       << formatNumber(r.diameterP90, 1) << ")\n";
    return text;
}

QJsonObject cellReportJson(const LineCellReport& c) {
    QJsonObject grades;
    for (const auto& [g, n] : c.perGrade)
        grades.insert(g, n);
    QJsonObject o{{QStringLiteral("fruit"), c.fruit},
                  {QStringLiteral("sorted"), c.sorted},
                  {QStringLiteral("per_grade"), grades},
                  {QStringLiteral("first"), c.firstUtc.toString(Qt::ISODate)},
                  {QStringLiteral("last"), c.lastUtc.toString(Qt::ISODate)}};
    if (!c.cell.isEmpty())
        o.insert(QStringLiteral("cell"), c.cell);
    return o;
}

// records line-report: the line's server, across its cells.
int lineReport(Command& cmd, LineServer& server) {
    const Result<LineReport> rep = server.report(cmd.value(QStringLiteral("lot")));
    if (!rep)
        return cmd.failure(QString::fromStdString(rep.error()));
    QJsonArray cells;
    QString text;
    for (const LineCellReport& c : rep->cells) {
        cells.append(cellReportJson(c));
        text += QStringLiteral("%1: %2 fruit, %3 sorted, %4 to %5\n")
                    .arg(c.cell)
                    .arg(c.fruit)
                    .arg(c.sorted)
                    .arg(c.firstUtc.toString(Qt::ISODate), c.lastUtc.toString(Qt::ISODate));
    }
    text += QStringLiteral("line: %1 fruit, %2 sorted, over %3 cell(s)\n")
                .arg(rep->total.fruit)
                .arg(rep->total.sorted)
                .arg(rep->cells.size());
    return cmd.success(QJsonObject{{QStringLiteral("server"), server.spec().describe()},
                                   {QStringLiteral("cells"), cells},
                                   {QStringLiteral("total"), cellReportJson(rep->total)}},
                       text);
}

} // namespace

int runRecords(const QStringList& args) {
    Command cmd(QStringLiteral("records"),
                QStringLiteral("sorter-cli records lots|show LOT|export LOT --csv FILE|report LOT "
                               "[--html FILE]|sync --server URL|line-report --server URL [--lot "
                               "NAME] [--db FILE] [--json]"),
                args);
    cmd.addOption({QStringLiteral("db"),
                   QStringLiteral("The records file (default: the application's, %1).")
                       .arg(defaultRecordsPath()),
                   QStringLiteral("FILE")});
    cmd.addOption({QStringLiteral("csv"), QStringLiteral("With export: the CSV file to write."),
                   QStringLiteral("FILE")});
    cmd.addOption({QStringLiteral("html"),
                   QStringLiteral("With report: also write it as a page to print (HTML)."),
                   QStringLiteral("FILE")});
    cmd.addOption({QStringLiteral("server"),
                   QStringLiteral("With sync and line-report: the line's server, "
                                  "postgresql://USER[:PASSWORD]@HOST[:PORT]/DATABASE."),
                   QStringLiteral("URL")});
    cmd.addOption({QStringLiteral("lot"),
                   QStringLiteral("With line-report: only the lots of this name, across the "
                                  "cells."),
                   QStringLiteral("NAME")});
    if (!cmd.parse(1, 2))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    const QString what = cmd.positional()[0];
    const bool toServer = what == QLatin1String("sync") || what == QLatin1String("line-report");
    const bool needsLot = what != QLatin1String("lots") && !toServer;
    if (what != QLatin1String("lots") && what != QLatin1String("show") &&
        what != QLatin1String("export") && what != QLatin1String("report") && !toServer)
        return cmd.usageError(QStringLiteral(
            "records takes lots, show LOT, export LOT, report LOT, sync or line-report"));
    std::unique_ptr<LineServer> server;
    if (toServer) {
        if (!cmd.isSet(QStringLiteral("server")))
            return cmd.usageError(QStringLiteral("%1 needs --server URL").arg(what));
        const Result<LineServerSpec> spec =
            LineServerSpec::parse(cmd.value(QStringLiteral("server")));
        if (!spec)
            return cmd.usageError(QString::fromStdString(spec.error()));
        server = std::make_unique<LineServer>(spec.value());
        if (const Result<bool> up = server->connect(); !up)
            return cmd.failure(QString::fromStdString(up.error()));
        if (what == QLatin1String("line-report"))
            return lineReport(cmd, *server);
    }
    if (needsLot != (cmd.positional().size() == 2))
        return cmd.usageError(needsLot ? QStringLiteral("%1 needs a lot (its id or name)").arg(what)
                                       : QStringLiteral("%1 takes no lot").arg(what));
    if (what == QLatin1String("export") && !cmd.isSet(QStringLiteral("csv")))
        return cmd.usageError(QStringLiteral("export needs --csv FILE"));
    const QString path =
        cmd.isSet(QStringLiteral("db")) ? cmd.value(QStringLiteral("db")) : defaultRecordsPath();
    if (!QFileInfo::exists(path))
        return cmd.failure(QStringLiteral("no records file at %1 (sort with records on, or give "
                                          "--db FILE)")
                               .arg(path));
    RecordStore store;
    if (const auto opened = store.open(path); !opened)
        return cmd.failure(QString::fromStdString(opened.error()));
    if (server) { // sync: what the file's outbox holds, to the server
        const Result<int> sent = flushOutbox(store, *server);
        const Result<int> left = store.outboxSize();
        const QJsonObject out{{QStringLiteral("server"), server->spec().describe()},
                              {QStringLiteral("sent"), sent ? sent.value() : 0},
                              {QStringLiteral("waiting"), left ? left.value() : -1}};
        if (!sent)
            return cmd.failure(QString::fromStdString(sent.error()), out);
        return cmd.success(out, QStringLiteral("%1 records sent to %2, %3 waiting\n")
                                    .arg(sent.value())
                                    .arg(server->spec().describe())
                                    .arg(left ? left.value() : -1));
    }
    if (what == QLatin1String("lots")) {
        const auto lots = store.lots();
        if (!lots)
            return cmd.failure(QString::fromStdString(lots.error()));
        QJsonArray a;
        QString text;
        for (const LotInfo& l : lots.value()) {
            a.append(lotJson(l));
            text += QStringLiteral("%1  %2  %3 - %4  %5 %6\n")
                        .arg(l.id)
                        .arg(l.name, l.startUtc.toString(Qt::ISODate),
                             l.open() ? QStringLiteral("open") : l.endUtc.toString(Qt::ISODate),
                             l.grower, l.variety);
        }
        return cmd.success(QJsonObject{{QStringLiteral("lots"), a}}, text);
    }
    const auto lot = store.findLot(cmd.positional()[1]);
    if (!lot)
        return cmd.failure(QString::fromStdString(lot.error()));
    if (what == QLatin1String("report")) {
        const auto rep = store.report(lot->id);
        if (!rep)
            return cmd.failure(QString::fromStdString(rep.error()));
        QJsonObject out = reportJson(rep.value());
        QString text = reportText(rep.value());
        if (cmd.isSet(QStringLiteral("html"))) {
            const QString page = cmd.value(QStringLiteral("html"));
            if (!page.endsWith(QLatin1String(".html"), Qt::CaseInsensitive) &&
                !page.endsWith(QLatin1String(".htm"), Qt::CaseInsensitive))
                return cmd.usageError(QStringLiteral("--html needs a file named .html or .htm"));
            const Result<qint64> saved = saveLotReport(rep.value(), page);
            if (!saved)
                return cmd.failure(QString::fromStdString(saved.error()));
            out.insert(QStringLiteral("html"), page);
            text += QStringLiteral("report page written to %1\n").arg(page);
        }
        return cmd.success(out, text);
    }
    const auto records = store.records(lot->id);
    if (!records)
        return cmd.failure(QString::fromStdString(records.error()));
    if (what == QLatin1String("export")) {
        const QString csv = cmd.value(QStringLiteral("csv"));
        const auto written = exportCsv(records.value(), csv);
        if (!written)
            return cmd.failure(QString::fromStdString(written.error()));
        return cmd.success(QJsonObject{{QStringLiteral("lot"), lotJson(lot.value())},
                                       {QStringLiteral("rows"), written.value()},
                                       {QStringLiteral("csv"), csv}},
                           QStringLiteral("%1 records of lot %2 written to %3\n")
                               .arg(written.value())
                               .arg(lot->name, csv));
    }
    QJsonArray rows;
    QString text = csvHeader() + QLatin1Char('\n');
    for (const FruitRecord& r : records.value()) {
        rows.append(recordJson(r));
        text += csvRow(r) + QLatin1Char('\n');
    }
    return cmd.success(QJsonObject{{QStringLiteral("lot"), lotJson(lot.value())},
                                   {QStringLiteral("records"), rows}},
                       text);
}

} // namespace sorter::cli
