// Grade tables (physical grading) as OpenCV YAML files.
#pragma once

#include "core/Grading.h"
#include "core/Result.h"

#include <string>

namespace sorter {

// Each grade: name, min_mm, max_mm (-1: no upper bound), color [R, G, B] and bin (1 to
// kBinCount; optional in a table of up to kBinCount grades, where grade i goes to bin i).
Result<GradeTable> loadGradeTable(const std::string& path);
// The same from YAML text in memory; `where` names it in messages.
Result<GradeTable> gradeTableFromYaml(const std::string& text, const std::string& where);
std::string gradeTableToYaml(const GradeTable& table);
std::string saveGradeTable(const GradeTable& table, const std::string& path);

} // namespace sorter
