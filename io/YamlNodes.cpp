// Checked cv::FileNode reads.
#include "YamlNodes.h"

#include "InputFile.h"

#include <opencv2/core.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

namespace sorter::yaml {

bool openForRead(const std::string& path, cv::FileStorage& fs, std::string& error) {
    const Result<std::vector<unsigned char>> bytes = readInputFile(path, InputKind::Yaml);
    if (!bytes) {
        error = bytes.error();
        return false;
    }
    const std::string text(bytes.value().begin(), bytes.value().end());
    const auto dot = path.find_last_of('.');
    const std::string ext = dot == std::string::npos ? "" : path.substr(dot);
    return openText(text, path, ext == ".yaml" || ext == ".yml", fs, error);
}

namespace {

// The line of the first whole number of 10 or more digits outside comments and quotes (0 if
// none). OpenCV reads whole numbers as 32-bit and wraps larger ones without a word
// (99999999999 becomes 1215752191), so one that wrapped into range would pass every check.
int wrappingInteger(const std::string& text, std::string& number) {
    int line = 1;
    char quote = 0;
    bool comment = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\n') {
            ++line;
            comment = false;
            quote = 0; // YAML scalars on one line here
            continue;
        }
        if (comment)
            continue;
        if (quote) {
            if (c == quote)
                quote = 0;
            continue;
        }
        if (c == '"' || c == '\'') {
            quote = c;
            continue;
        }
        if (c == '#') {
            comment = true;
            continue;
        }
        if (!std::isdigit(static_cast<unsigned char>(c)))
            continue;
        std::size_t end = i;
        while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end])))
            ++end;
        const bool partOfWord =
            (i > 0 && (std::isalnum(static_cast<unsigned char>(text[i - 1])) ||
                       text[i - 1] == '.' || text[i - 1] == '_')) ||
            (end < text.size() && (std::isalpha(static_cast<unsigned char>(text[end])) ||
                                   text[end] == '.' || text[end] == '_'));
        if (!partOfWord && end - i >= 10) {
            number = text.substr(i, end - i);
            return line;
        }
        i = end - 1;
    }
    return 0;
}

// The first key that appears twice in one mapping, anywhere in the tree ("a.b" for nested
// mappings); empty if none. OpenCV keeps both and returns the first; a person editing the file
// meant one of them.
std::string duplicateKey(const cv::FileNode& node, const std::string& prefix, int depth = 0) {
    if (depth > 64)
        return {};
    if (node.isMap()) {
        std::vector<std::string> keys;
        for (auto it = node.begin(); it != node.end(); ++it) {
            const cv::FileNode child = *it;
            const std::string name = child.name();
            if (std::find(keys.begin(), keys.end(), name) != keys.end())
                return prefix + name;
            keys.push_back(name);
            if (std::string d = duplicateKey(child, prefix + name + ".", depth + 1); !d.empty())
                return d;
        }
    } else if (node.isSeq()) {
        int i = 0;
        for (auto it = node.begin(); it != node.end(); ++it, ++i)
            if (std::string d = duplicateKey(*it, prefix + std::to_string(i) + ".", depth + 1);
                !d.empty())
                return d;
    }
    return {};
}

enum class Probe { Parsed, Refused, TooSlow, NotRun };

// OpenCV 4.6's YAML reader never returns on some malformed text (found by fuzzing: "{ :", an
// indented "a: -b" followed by two plain lines, a stray "]" at the start of a line), and
// cv::FileStorage cannot be stopped from outside. So the text is parsed first in a child
// process, which is killed when it has not finished in time; only text that parsed there is
// parsed here. The child only parses and leaves with _exit (no handlers, no flushing).
Probe parseInChild(const std::string& text, int format, int timeoutMs) {
    const pid_t pid = ::fork();
    if (pid < 0)
        return Probe::NotRun;
    if (pid == 0) {
        int code = 1;
        try {
            cv::FileStorage fs;
            code = fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | format) ? 0 : 1;
        } catch (...) {
            code = 1;
        }
        ::_exit(code);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeoutMs);
    auto pause = std::chrono::microseconds(50);
    while (true) {
        int status = 0;
        const pid_t done = ::waitpid(pid, &status, WNOHANG);
        if (done == pid)
            return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? Probe::Parsed : Probe::Refused;
        if (done < 0 && errno != EINTR)
            return Probe::NotRun; // reaped elsewhere: parse here as before
        if (std::chrono::steady_clock::now() >= deadline) {
            ::kill(pid, SIGKILL);
            while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
            }
            return Probe::TooSlow;
        }
        std::this_thread::sleep_for(pause);
        pause = std::min(pause * 2, std::chrono::microseconds(5000));
    }
}

} // namespace

bool openText(std::string text, const std::string& where, bool yaml, cv::FileStorage& fs,
              std::string& error) {
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
        error = where + ": the file is empty";
        return false;
    }
    // A NUL would end the text silently for the parser: whatever follows it would be ignored.
    if (const auto nul = text.find('\0'); nul != std::string::npos) {
        const auto line = std::count(text.begin(), text.begin() + std::ptrdiff_t(nul), '\n') + 1;
        error = where + ": a NUL byte at line " + std::to_string(line) +
                ": not a text file (or a damaged one)";
        return false;
    }
    std::string big;
    if (const int line = wrappingInteger(text, big); line > 0) {
        error = where + ": line " + std::to_string(line) + ": the whole number " + big +
                " is too large to be read exactly (OpenCV keeps 32 bits); give a value in range";
        return false;
    }
    // OpenCV's YAML reader wants the "%YAML:1.0" directive; a hand-written .yaml file often has
    // none.
    if (yaml && text.rfind("%YAML", 0) != 0)
        text = "%YAML:1.0\n" + text;
    const int format = yaml ? cv::FileStorage::FORMAT_YAML : cv::FileStorage::FORMAT_AUTO;
    // A 2 MB file (the largest read) parses in well under a second; a second per MB beyond the
    // first two is slack for a busy machine.
    const int timeoutMs = 2000 + int(text.size() / 1000);
    if (parseInChild(text, format, timeoutMs) == Probe::TooSlow) {
        error = where + ": malformed file: OpenCV's reader did not finish it within " +
                std::to_string(timeoutMs / 1000) +
                " s (it loops on some broken files); check its syntax near the last change";
        return false;
    }
    try {
        if (!fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | format)) {
            error = where + ": not a YAML, JSON or XML file that OpenCV can read";
            return false;
        }
    } catch (const cv::Exception& e) {
        error = where + ": malformed file (not valid YAML, JSON or XML): " + e.err;
        return false;
    } catch (const std::exception& e) {
        // OpenCV's parser also lets std::length_error out (found by fuzzing).
        error = where + ": malformed file (not valid YAML, JSON or XML): " + e.what();
        return false;
    }
    if (const std::string d = duplicateKey(fs.root(), ""); !d.empty()) {
        error = where + ": the key '" + d + "' is given twice; keep one";
        fs.release();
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

bool numberIn(const cv::FileNode& parent, const char* key, double lo, double hi, const char* unit,
              double& out, const std::string& where, std::string& error) {
    if (!number(parent, key, out, where, error))
        return false;
    if (out < lo || out > hi) {
        char text[128];
        std::snprintf(text, sizeof text, "%.6g; it must be within %g to %g %s", out, lo, hi, unit);
        error = where + ": '" + key + "' is " + text;
        return false;
    }
    return true;
}

bool matrix(const cv::FileNode& parent, const char* key, int rows, int cols, int maxCols,
            bool optional, cv::Mat& out, const std::string& where, std::string& error) {
    out.release();
    const cv::FileNode n = parent[key];
    if (n.empty() || n.isNone()) {
        if (optional)
            return true;
        error = where + ": missing key '" + key + "'";
        return false;
    }
    const std::string shape = std::to_string(rows) + " x " +
                              (cols > 0 ? std::to_string(cols) : "1 to " + std::to_string(maxCols));
    if (!n.isMap() || !n["rows"].isInt() || !n["cols"].isInt() || !n["data"].isSeq()) {
        error =
            where + ": '" + key + "' must be an OpenCV matrix (rows, cols, dt, data) of " + shape;
        return false;
    }
    const int r = int(n["rows"]), c = int(n["cols"]);
    // The declared size, then the data's own length, before anything is allocated for them.
    const bool shapeOk = r == rows && (cols > 0 ? c == cols : c >= 1 && c <= maxCols);
    if (!shapeOk || n["data"].size() != std::size_t(r) * std::size_t(c)) {
        error = where + ": '" + key + "' must be " + shape + " (the file declares " +
                std::to_string(r) + " x " + std::to_string(c) + " with " +
                std::to_string(n["data"].size()) + " numbers)";
        return false;
    }
    n >> out;
    if (out.rows != r || out.cols != c) {
        error = where + ": '" + key + "' cannot be read as a matrix of " + shape;
        return false;
    }
    out.convertTo(out, CV_64F);
    for (int i = 0; i < out.rows; ++i)
        for (int j = 0; j < out.cols; ++j)
            if (!std::isfinite(out.at<double>(i, j))) {
                error = where + ": '" + key + "' holds a number that is not finite";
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

bool numbersIn(const cv::FileNode& node, int count, double lo, double hi, const char* unit,
               std::vector<double>& out, const std::string& where, std::string& error) {
    if (!numbers(node, count, out, where, error))
        return false;
    for (std::size_t i = 0; i < out.size(); ++i)
        if (out[i] < lo || out[i] > hi) {
            char text[160];
            std::snprintf(text, sizeof text, ": entry %zu is %.6g; it must be within %g to %g %s",
                          i + 1, out[i], lo, hi, unit);
            error = where + text;
            return false;
        }
    return true;
}

} // namespace sorter::yaml
