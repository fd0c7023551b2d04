// The options and JSON of the subcommands that detect fruit in images (detect, eval-vision,
// eval-real): the detector's settings, the camera a photo is described by, one detection as JSON.
#pragma once

#include "CliSupport.h"
#include "core/CameraModel.h"
#include "core/vision/Detector.h"
#include "io/ImageFile.h"

#include <opencv2/core.hpp>

#include <optional>

namespace sorter::cli {

// --equalize, --median, --no-split and the grading options.
void addDetectorOptions(Command& cmd);
// Empty optional: reported (exitCode set).
std::optional<DetectorConfig> detectorFromOptions(Command& cmd, GradingMode defaultMode,
                                                  int& exitCode);

// The camera a photo is described by: a calibration (--calib), the paper's camera (--camera
// paper, or its --camera-height or --size), or by default the generic model of the photo itself,
// its focal length from EXIF or assumed, with a scale only from --px-per-mm.
struct PhotoCamera {
    CameraModel model;
    QString kind;        // "calibrated", "paper" or "uncalibrated"
    QString focalSource; // uncalibrated: "exif" or "assumed"
};
// --camera and --px-per-mm (with addCameraOptions' --calib, --camera-height and --size).
void addPhotoCameraOptions(Command& cmd);
std::optional<PhotoCamera> photoCameraFromOptions(Command& cmd, const cv::Size& frame,
                                                  const ImageInfo& exif, int& exitCode);
QJsonObject photoCameraJson(const PhotoCamera& camera);

QJsonObject detectionJson(const Detection& d, const Detector& detector);
// --light-kelvin K: the light of a black body of K (2000 - 10000 K); `kelvin` is left as it is
// without the option. False after a usage error has been reported.
void addLightKelvinOption(Command& cmd);
bool lightKelvinFromOptions(Command& cmd, double& kelvin);
// A fruit's colour: lab, hue_deg, chroma, share per class, stage, cci, samples (null when its
// skin could not be measured).
QJsonValue colourJson(const ColourMeasurement& c, const ColourConfig& config);
// The frame's white balance from the table: gains, table_lab, from_reference, drift_delta_e.
// `cardSet`: a grey card was set (its reading under "grey_card", else null).
QJsonObject whiteBalanceJson(const WhiteBalance& wb, bool cardSet);

} // namespace sorter::cli
