// Checked reads from cv::FileStorage nodes: every missing key or wrong type becomes a message that
// names the file and the key, never a silent default.
#pragma once

#include <opencv2/core/persistence.hpp>

#include <string>
#include <vector>

namespace sorter::yaml {

// Opens a YAML/JSON/XML file for reading; on failure returns false and says why in `error`.
bool openForRead(const std::string& path, cv::FileStorage& fs, std::string& error);
// The same for text already in memory (`where` names it in messages; `yaml`: the text is YAML).
bool openText(std::string text, const std::string& where, bool yaml, cv::FileStorage& fs,
              std::string& error);

// Reads a required number. On failure sets `error` to "<where>: <key> ..." and returns false.
bool number(const cv::FileNode& parent, const char* key, double& out, const std::string& where,
            std::string& error);
bool integer(const cv::FileNode& parent, const char* key, int& out, const std::string& where,
             std::string& error);
bool text(const cv::FileNode& parent, const char* key, std::string& out, const std::string& where,
          std::string& error);
// A required number within [lo, hi] (`unit` for the message: "mm", "deg").
bool numberIn(const cv::FileNode& parent, const char* key, double lo, double hi, const char* unit,
              double& out, const std::string& where, std::string& error);
// An OpenCV matrix node (`!!opencv-matrix`) read only when its declared rows and cols are
// `rows` x `cols` (a `cols` of -1: any from 1 to `maxCols`): a file that declares 99999999999 rows
// is refused before OpenCV allocates for it. An absent key leaves `out` empty and returns true
// only when `optional`.
bool matrix(const cv::FileNode& parent, const char* key, int rows, int cols, int maxCols,
            bool optional, cv::Mat& out, const std::string& where, std::string& error);
// A sequence of exactly `count` numbers (count < 0: any length >= 1).
bool numbers(const cv::FileNode& node, int count, std::vector<double>& out,
             const std::string& where, std::string& error);
// The same, each number within [lo, hi].
bool numbersIn(const cv::FileNode& node, int count, double lo, double hi, const char* unit,
               std::vector<double>& out, const std::string& where, std::string& error);

} // namespace sorter::yaml
