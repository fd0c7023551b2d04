// Whole-file writes that never leave a half-written file behind (QSaveFile: write, then rename).
#pragma once

#include <string>

namespace sorter {

// Writes `contents` to `path` atomically. Returns an empty string on success, else the reason.
std::string writeFileAtomically(const std::string& path, const std::string& contents);

} // namespace sorter
