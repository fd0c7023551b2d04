// V4L2 controls: query, read and write through the device node's ioctls; the lock as a sequence
// of those, checked by reading back.
#include "CameraControls.h"

#include <linux/videodev2.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/ioctl.h>
#include <unistd.h>

namespace sorter {
namespace {

int retryIoctl(int fd, unsigned long request, void* arg) {
    int r = 0;
    do
        r = ::ioctl(fd, request, arg);
    while (r < 0 && errno == EINTR);
    return r;
}

// One of the three things locked: its automatic switch and the value it governs.
struct Group {
    const char* name;
    std::uint32_t autoId;
    int manualValue;                     // the automatic switch's value for "manual"
    std::vector<std::uint32_t> valueIds; // the first the device has is used
    const char* unit;
    std::optional<int> requested;
};

std::string withUnit(int value, const char* unit) {
    return std::to_string(value) + (*unit ? std::string(" ") + unit : std::string());
}

void lockGroup(ControlDevice& device, const Group& g, CameraControlReport& report) {
    const std::optional<ControlInfo> autoInfo = device.query(g.autoId);
    std::uint32_t valueId = 0;
    std::optional<ControlInfo> valueInfo;
    for (std::uint32_t id : g.valueIds)
        if ((valueInfo = device.query(id))) {
            valueId = id;
            break;
        }
    const std::string name = g.name;
    if (!autoInfo && !valueInfo) {
        report.warnings.push_back(name + ": the camera has no such control, so it cannot be "
                                         "locked (check that it does not follow the light)");
        return;
    }
    std::string error;
    // What the automatic mode found: read before switching it off.
    std::optional<int> found;
    if (valueInfo)
        found = device.get(valueId, error);
    if (autoInfo) {
        if (autoInfo->readOnly) {
            report.warnings.push_back("automatic " + name +
                                      ": the camera does not let it be switched off");
            return;
        }
        if (!device.set(g.autoId, g.manualValue, error)) {
            report.warnings.push_back("automatic " + name + " could not be switched off (" + error +
                                      "); the " + name + " may change with the light");
            return;
        }
        const std::optional<int> now = device.get(g.autoId, error);
        if (!now || *now != g.manualValue) {
            report.warnings.push_back("automatic " + name +
                                      " did not stay off (the camera reports " +
                                      (now ? std::to_string(*now) : error) + ")");
            return;
        }
    }
    if (!valueInfo) {
        report.locked.push_back(name + " (automatic mode off; the camera has no value for it)");
        return;
    }
    if (valueInfo->readOnly) {
        report.locked.push_back(
            name + " fixed by the camera at " +
            (found ? withUnit(*found, g.unit) : std::string("an unread value")));
        return;
    }
    int target = g.requested ? *g.requested : found.value_or(valueInfo->defaultValue);
    if (target < valueInfo->minimum || target > valueInfo->maximum) {
        const int clamped = std::clamp(target, valueInfo->minimum, valueInfo->maximum);
        report.warnings.push_back(
            name + " " + std::to_string(target) + " is outside the camera's range " +
            std::to_string(valueInfo->minimum) + " - " + std::to_string(valueInfo->maximum) + "; " +
            std::to_string(clamped) + " is used");
        target = clamped;
    }
    if (!device.set(valueId, target, error)) {
        report.warnings.push_back(name + " could not be set to " + std::to_string(target) + " (" +
                                  error + ")");
        return;
    }
    const std::optional<int> back = device.get(valueId, error);
    const int tolerance = std::max(1, valueInfo->step) - 1; // the device rounds to its step
    if (!back || std::abs(*back - target) > tolerance) {
        report.warnings.push_back(name + " set to " + std::to_string(target) +
                                  " but the camera reports " +
                                  (back ? std::to_string(*back) : error));
        return;
    }
    const char* unit = valueId == g.valueIds.front() ? g.unit : ""; // the others: device units
    report.locked.push_back(name + " " + withUnit(*back, unit) +
                            (g.requested ? "" : " (as the automatic mode found it)"));
}

} // namespace

V4l2ControlDevice::V4l2ControlDevice(std::string path) : path_(std::move(path)) {
    do
        fd_ = ::open(path_.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    while (fd_ < 0 && errno == EINTR);
    if (fd_ < 0) {
        error_ = path_ + ": " + std::strerror(errno);
        return;
    }
    v4l2_capability cap{};
    if (retryIoctl(fd_, VIDIOC_QUERYCAP, &cap) < 0) {
        error_ = path_ + " is not a V4L2 device (" + std::strerror(errno) + ")";
        ::close(fd_);
        fd_ = -1;
    }
}

V4l2ControlDevice::~V4l2ControlDevice() {
    if (fd_ >= 0)
        ::close(fd_);
}

std::optional<ControlInfo> V4l2ControlDevice::query(std::uint32_t id) {
    if (fd_ < 0)
        return std::nullopt;
    v4l2_queryctrl q{};
    q.id = id;
    if (retryIoctl(fd_, VIDIOC_QUERYCTRL, &q) < 0 || (q.flags & V4L2_CTRL_FLAG_DISABLED))
        return std::nullopt;
    ControlInfo info;
    info.minimum = q.minimum;
    info.maximum = q.maximum;
    info.step = std::max(1, int(q.step));
    info.defaultValue = q.default_value;
    info.readOnly = (q.flags & V4L2_CTRL_FLAG_READ_ONLY) != 0;
    info.inactive = (q.flags & V4L2_CTRL_FLAG_INACTIVE) != 0;
    return info;
}

std::optional<int> V4l2ControlDevice::get(std::uint32_t id, std::string& error) {
    if (fd_ < 0) {
        error = error_;
        return std::nullopt;
    }
    v4l2_control c{};
    c.id = id;
    if (retryIoctl(fd_, VIDIOC_G_CTRL, &c) < 0) {
        error = std::strerror(errno);
        return std::nullopt;
    }
    return c.value;
}

bool V4l2ControlDevice::set(std::uint32_t id, int value, std::string& error) {
    if (fd_ < 0) {
        error = error_;
        return false;
    }
    v4l2_control c{};
    c.id = id;
    c.value = value;
    if (retryIoctl(fd_, VIDIOC_S_CTRL, &c) < 0) {
        error = std::strerror(errno);
        return false;
    }
    return true;
}

std::string CameraControlReport::summary() const {
    std::string s;
    if (!locked.empty()) {
        s = "locked: ";
        for (std::size_t i = 0; i < locked.size(); ++i)
            s += (i ? ", " : "") + locked[i];
    }
    for (const std::string& w : warnings)
        s += (s.empty() ? "" : "; ") + std::string("not locked: ") + w;
    return s.empty() ? std::string("automatic exposure, gain and white balance") : s;
}

CameraControlReport applyCameraControls(ControlDevice& device,
                                        const CameraControlSettings& settings) {
    CameraControlReport report;
    if (!settings.lock)
        return report;
    const Group groups[] = {
        {"exposure",
         V4L2_CID_EXPOSURE_AUTO,
         V4L2_EXPOSURE_MANUAL,
         {V4L2_CID_EXPOSURE_ABSOLUTE, V4L2_CID_EXPOSURE},
         "x 100 us",
         settings.exposure},
        {"gain", V4L2_CID_AUTOGAIN, 0, {V4L2_CID_GAIN}, "", settings.gain},
        {"white balance",
         V4L2_CID_AUTO_WHITE_BALANCE,
         0,
         {V4L2_CID_WHITE_BALANCE_TEMPERATURE},
         "K",
         settings.whiteBalanceK},
    };
    for (const Group& g : groups)
        lockGroup(device, g, report);
    return report;
}

std::string v4l2DevicePath(const std::string& deviceOrIndex) {
    if (!deviceOrIndex.empty() && std::all_of(deviceOrIndex.begin(), deviceOrIndex.end(),
                                              [](unsigned char c) { return std::isdigit(c); }))
        return "/dev/video" + deviceOrIndex;
    return deviceOrIndex;
}

} // namespace sorter
