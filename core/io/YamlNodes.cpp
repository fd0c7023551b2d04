// Checked cv::FileNode reads.
#include "YamlNodes.h"

#include <opencv2/core.hpp>

#include <cmath>
#include <fstream>
#include <iterator>

namespace sorter::yaml {

bool openForRead(const std::string& path, cv::FileStorage& fs, std::string& error) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        error = path + ": cannot open the file (does it exist and is it readable?)";
        return false;
    }
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto dot = path.find_last_of('.');
    const std::string ext = dot == std::string::npos ? "" : path.substr(dot);
    return openText(text, path, ext == ".yaml" || ext == ".yml", fs, error);
}

bool openText(std::string text, const std::string& where, bool yaml, cv::FileStorage& fs,
              std::string& error) {
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
        error = where + ": the file is empty";
        return false;
    }
    // OpenCV's YAML reader wants the "%YAML:1.0" directive; a hand-written .yaml file often has
    // none.
    if (yaml && text.rfind("%YAML", 0) != 0)
        text = "%YAML:1.0\n" + text;
    try {
        const int format = yaml ? cv::FileStorage::FORMAT_YAML : cv::FileStorage::FORMAT_AUTO;
        if (!fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | format)) {
            error = where + ": not a YAML, JSON or XML file that OpenCV can read";
            return false;
        }
    } catch (const cv::Exception& e) {
        error = where + ": malformed file (not valid YAML, JSON or XML): " + e.err;
        return false;
    }
    return true;
}

bool number(const cv::FileNode& parent, const char* key, double& out, const std::string& where,
            std::string& error) {
    const cv::FileNode n = parent[key];
    if (n.empty() || n.isNone()) {
        error = where + ": missing key '" + key + "'";
        return false;
    }
    if (!n.isReal() && !n.isInt()) {
        error = where + ": '" + key + "' must be a number";
        return false;
    }
    out = n.real();
    if (!std::isfinite(out)) {
        error = where + ": '" + key + "' must be a finite number";
        return false;
    }
    return true;
}

bool integer(const cv::FileNode& parent, const char* key, int& out, const std::string& where,
             std::string& error) {
    const cv::FileNode n = parent[key];
    if (n.empty() || n.isNone()) {
        error = where + ": missing key '" + key + "'";
        return false;
    }
    if (!n.isInt()) {
        error = where + ": '" + key + "' must be an integer";
        return false;
    }
    out = static_cast<int>(n);
    return true;
}

bool text(const cv::FileNode& parent, const char* key, std::string& out, const std::string& where,
          std::string& error) {
    const cv::FileNode n = parent[key];
    if (n.empty() || n.isNone()) {
        error = where + ": missing key '" + key + "'";
        return false;
    }
    if (!n.isString()) {
        error = where + ": '" + key + "' must be a string";
        return false;
    }
    out = n.string();
    return true;
}

bool numbers(const cv::FileNode& node, int count, std::vector<double>& out,
             const std::string& where, std::string& error) {
    if (node.empty() || node.isNone()) {
        error = where + ": missing";
        return false;
    }
    if (!node.isSeq() || (count >= 0 && static_cast<int>(node.size()) != count) ||
        node.size() == 0) {
        error = where + ": must be a list of " +
                (count >= 0 ? std::to_string(count) : std::string("one or more")) + " numbers";
        return false;
    }
    out.clear();
    for (const cv::FileNode& item : node) {
        if (!item.isReal() && !item.isInt()) {
            error = where + ": every entry must be a number";
            return false;
        }
        out.push_back(item.real());
        if (!std::isfinite(out.back())) {
            error = where + ": every entry must be a finite number";
            return false;
        }
    }
    return true;
}

} // namespace sorter::yaml
