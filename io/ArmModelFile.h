// The arm model as an OpenCV YAML file (angles in degrees, lengths in mm).
#pragma once

#include "core/ArmModel.h"
#include "core/Result.h"

#include <string>

namespace sorter {

Result<ArmModel> loadArmModel(const std::string& path);
std::string armModelToYaml(const ArmModel& arm);
// Returns an empty string on success, else the reason; the file is replaced atomically.
std::string saveArmModel(const ArmModel& arm, const std::string& path);

} // namespace sorter
