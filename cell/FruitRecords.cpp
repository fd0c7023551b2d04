// CycleReport to FruitRecord.
#include "FruitRecords.h"

#include "core/vision/Colour.h"

#include <cmath>

namespace sorter {

QString outcomeOf(const CycleReport& r) {
    if (r.grasped)
        return QStringLiteral("sorted");
    if (r.flagged)
        return QStringLiteral("flagged");
    if (r.grade < 0)
        return QStringLiteral("out_of_grade");
    if (r.unreachable) // said by the flag, not the reason, which is in the window's language
        return QStringLiteral("unreachable");
    return QStringLiteral("missed");
}

FruitRecord recordOf(const CycleReport& r, const GradeTable& table, const QString& cell) {
    FruitRecord out;
    // When the test ended (a fruit left flagged is recorded later, once it stays left).
    out.timeUtc = r.endedMsUtc > 0 ? QDateTime::fromMSecsSinceEpoch(r.endedMsUtc, Qt::UTC)
                                   : QDateTime::currentDateTimeUtc();
    out.cell = cell;
    out.xMm = r.tableMm.x();
    out.yMm = r.tableMm.y();
    out.diameterMm = r.diameterMm;
    out.flattening = r.flattening;
    out.hueDeg = r.hueDeg;
    out.chroma = r.chroma;
    out.colourShare = r.fruitColourShare;
    if (r.colourMeasured) {
        out.stage = QString::fromLatin1(toString(TomatoStage(r.stage)));
        if (std::isfinite(r.cci))
            out.cci = r.cci;
    }
    out.thumbnailJpeg = QByteArray(reinterpret_cast<const char*>(r.thumbnailJpeg.data()),
                                   qsizetype(r.thumbnailJpeg.size()));
    out.grade = r.grade;
    out.gradeName = r.grade >= 0 && r.grade < int(table.grades.size())
                        ? QString::fromStdString(table.grades[std::size_t(r.grade)].name)
                        : QStringLiteral("out of grade");
    out.bin = r.bin >= 0 ? r.bin + 1 : -1; // numbered as grade tables number them, from 1
    out.outcome = outcomeOf(r);
    out.reason = QString::fromStdString(r.reason);
    out.attempts = r.attempt;
    out.cycleS = r.cycleTimeS;
    out.simulated = r.simulated;
    if (r.simulated) {
        out.trueDiameterMm = r.trueDiameterMm;
        if (r.trueBin >= 0)
            out.trueBin = r.trueBin + 1;
    }
    return out;
}

} // namespace sorter
