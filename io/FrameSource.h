// Where frames come from: a camera or video file (OpenCV videoio), a folder of images, or the
// synthetic camera. One interface; a failing source reports a state and a message, and can reopen.
#pragma once

#include "core/CameraModel.h"
#include "core/vision/SceneRenderer.h"
#include "io/CameraControls.h"

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sorter {

struct Frame {
    cv::Mat bgr;                // 8-bit BGR
    std::int64_t sequence = -1; // 0, 1, 2, ... per opening of the source
    double timestampMs = 0;     // since the source opened (video files: the file's own clock)
};

enum class SourceState { Closed, Open, EndOfStream, Failed };
const char* toString(SourceState state);

class FrameSource {
  public:
    virtual ~FrameSource() = default;
    FrameSource() = default;
    FrameSource(const FrameSource&) = delete;
    FrameSource& operator=(const FrameSource&) = delete;

    // Opens (or reopens) the source. False when it cannot: state() is Failed and message() says
    // why.
    virtual bool open() = 0;
    virtual void close() = 0;
    // The next frame. False at the end of a stream or on a failure (see state() and message()).
    virtual bool read(Frame& frame) = 0;
    virtual std::string describe() const = 0;
    // The camera model the frames are made through, when the source itself knows it (the
    // synthetic camera renders through one); a real device must be calibrated instead.
    virtual std::optional<CameraModel> knownModel() const { return std::nullopt; }

    SourceState state() const { return state_; }
    const std::string& message() const { return message_; }
    // After a successful open: what the operator should know (a camera whose exposure could not
    // be locked), empty if nothing; and what was set, for the log.
    const std::string& warning() const { return warning_; }
    const std::string& note() const { return note_; }

  protected:
    void setState(SourceState state, std::string message = {});
    void setNotes(std::string warning, std::string note) {
        warning_ = std::move(warning);
        note_ = std::move(note);
    }
    void stamp(Frame& frame, double timestampMs = -1);
    void restartClock();

  private:
    SourceState state_ = SourceState::Closed;
    std::string message_, warning_, note_;
    std::int64_t sequence_ = 0;
    std::chrono::steady_clock::time_point opened_;
};

// A V4L2 camera ("0", "/dev/video0") or a video file, through cv::VideoCapture. A camera's
// exposure, gain and white balance are locked at open as the settings say (see CameraControls.h);
// what could not be locked is warning().
class VideoCaptureSource final : public FrameSource {
  public:
    explicit VideoCaptureSource(std::string deviceOrFile, CameraControlSettings controls = {});
    const CameraControlSettings& controls() const { return controls_; }
    const CameraControlReport& controlReport() const { return controlReport_; }
    bool open() override;
    void close() override;
    bool read(Frame& frame) override;
    std::string describe() const override;
    bool isDevice() const { return deviceIndex_ >= 0 || path_.rfind("/dev/", 0) == 0; }

  private:
    std::string path_;
    int deviceIndex_ = -1;
    CameraControlSettings controls_;
    CameraControlReport controlReport_;
    cv::VideoCapture capture_;
    cv::Mat raw_;
};

// The images of a folder in name order (PNG, JPEG, BMP, TIFF), played again from the first.
class ImageFolderSource final : public FrameSource {
  public:
    explicit ImageFolderSource(std::filesystem::path folder, bool loop = true);
    bool open() override;
    void close() override;
    bool read(Frame& frame) override;
    std::string describe() const override;
    const std::vector<std::filesystem::path>& files() const { return files_; }
    // The last file that could not be read and was skipped, with the reason (empty if none).
    const std::string& lastSkipped() const { return lastSkipped_; }

  private:
    std::filesystem::path folder_;
    bool loop_;
    std::vector<std::filesystem::path> files_;
    std::size_t next_ = 0;
    std::string lastSkipped_;
};

// The synthetic camera: renders its scene through the camera model at every read. The scene can be
// changed between reads (the cell simulation takes fruit away and drops new ones).
class SyntheticCameraSource final : public FrameSource {
  public:
    SyntheticCameraSource(const CameraModel& camera, Scene scene);
    bool open() override;
    void close() override;
    bool read(Frame& frame) override;
    std::string describe() const override;
    std::optional<CameraModel> knownModel() const override { return renderer_.camera(); }

    Scene& scene() { return scene_; }
    const Scene& scene() const { return scene_; }
    const CameraModel& camera() const { return renderer_.camera(); }
    // Ground truth of the last frame read.
    const std::vector<FruitTruth>& truth() const { return truth_; }

  private:
    SceneRenderer renderer_;
    Scene scene_;
    std::vector<FruitTruth> truth_;
};

} // namespace sorter
