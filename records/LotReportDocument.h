// A lot's report as a page to print: HTML for a browser, and PDF through Qt's own paged painting
// (QTextDocument on a QPdfWriter).
#pragma once

#include "FruitRecord.h"

#include "core/Result.h"

#include <QString>

namespace sorter {

// The whole report as one HTML page (no scripts, no external files): the lot, counts and shares
// per grade, bin and outcome, the size distribution (quantiles and a bar per 5 mm class), the
// misses and why, fruit per minute, first and last record.
QString lotReportHtml(const LotReport& report);

// The report written to `path`, atomically: HTML when the name ends in .html or .htm, PDF when it
// ends in .pdf (this needs a QGuiApplication; refused without one). The bytes written, or why not.
Result<qint64> saveLotReport(const LotReport& report, const QString& path);

} // namespace sorter
