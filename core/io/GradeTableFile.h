// Grade tables (physical grading) as OpenCV YAML files.
#pragma once

#include "../Grading.h"
#include "../Result.h"

#include <string>

namespace sorter {

Result<GradeTable> loadGradeTable(const std::string& path);
std::string gradeTableToYaml(const GradeTable& table);
std::string saveGradeTable(const GradeTable& table, const std::string& path);

} // namespace sorter
