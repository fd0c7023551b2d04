// The arm and camera models a subcommand works with: defaults from the paper, or from --arm FILE,
// --camera-height MM and --size WxH.
#pragma once

#include "CliSupport.h"
#include "core/ArmModel.h"
#include "core/CameraModel.h"

#include <optional>

namespace sorter::cli {

void addArmOptions(Command& cmd);
void addCameraOptions(Command& cmd);

// Empty optional: the error was already reported (exit code in `exitCode`).
std::optional<ArmModel> armFromOptions(Command& cmd, int& exitCode);
std::optional<CameraModel> cameraFromOptions(Command& cmd, int& exitCode);

} // namespace sorter::cli
