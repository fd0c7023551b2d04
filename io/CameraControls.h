// A camera that keeps still: exposure, gain and white balance locked through V4L2's controls.
// Auto exposure makes an outline grow and shrink with the light, and so the grade; automatic white
// balance shifts the colours the detector compares. Locking takes what the automatic modes found
// (or the values given), switches the automatic modes off, and checks by reading back.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sorter {

struct CameraControlSettings {
    bool lock = true; // false: leave the camera's automatic modes as they are
    // Values in the device's own units (V4L2 exposure_time_absolute is in 100 us); unset: keep
    // what the automatic mode found when the lock was taken.
    std::optional<int> exposure, gain, whiteBalanceK;
    bool operator==(const CameraControlSettings&) const = default;
};

// One control as the device describes it.
struct ControlInfo {
    int minimum = 0, maximum = 0, step = 1, defaultValue = 0;
    bool readOnly = false, inactive = false;
};

// The device's controls by V4L2 id: a real device node (V4l2ControlDevice) or, in tests, a model
// of a camera's behaviour.
class ControlDevice {
  public:
    virtual ~ControlDevice() = default;
    virtual std::optional<ControlInfo> query(std::uint32_t id) = 0; // nullopt: no such control
    virtual std::optional<int> get(std::uint32_t id, std::string& error) = 0;
    virtual bool set(std::uint32_t id, int value, std::string& error) = 0;
};

// A V4L2 device node, opened for its controls alone (V4L2 allows that beside the capture).
class V4l2ControlDevice final : public ControlDevice {
  public:
    explicit V4l2ControlDevice(std::string path);
    ~V4l2ControlDevice() override;
    V4l2ControlDevice(const V4l2ControlDevice&) = delete;
    V4l2ControlDevice& operator=(const V4l2ControlDevice&) = delete;
    // Empty when the node is open and answers as a V4L2 device; else why not.
    const std::string& error() const { return error_; }
    std::optional<ControlInfo> query(std::uint32_t id) override;
    std::optional<int> get(std::uint32_t id, std::string& error) override;
    bool set(std::uint32_t id, int value, std::string& error) override;

  private:
    std::string path_, error_;
    int fd_ = -1;
};

// What locking did, control by control, for the log and the Connection tab.
struct CameraControlReport {
    std::vector<std::string> locked;   // "exposure 156 (x 100 us)", ...
    std::vector<std::string> warnings; // what could not be locked and why
    std::string summary() const;       // one line for a person
};

// Takes the lock (or leaves everything automatic when settings.lock is false).
CameraControlReport applyCameraControls(ControlDevice& device,
                                        const CameraControlSettings& settings);

// The device node of an OpenCV camera index or path ("0" -> /dev/video0).
std::string v4l2DevicePath(const std::string& deviceOrIndex);

} // namespace sorter
