// A finished test as the records keep it: its outcome in words, the bin it went to, and in
// simulation the truth.
#pragma once

#include "SortStatistics.h"
#include "core/Grading.h"
#include "records/FruitRecord.h"

namespace sorter {

// "sorted" (put in a bin), "flagged" (left: the detector flagged it), "out_of_grade" (outside every
// grade, left), "unreachable" (out of the arm's reach) or "missed" (not grasped after its
// attempts, or given up).
QString outcomeOf(const CycleReport& report);

FruitRecord recordOf(const CycleReport& report, const GradeTable& table, const QString& cell);

} // namespace sorter
