// The camera calibration reader (OpenCV matrices among the keys).
#include "FuzzInput.h"
#include "io/CalibrationFile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto record =
        sorter::loadCalibration(sorter::fuzz::asFile(data, size, "calibration.yaml"));
    if (!record && record.error().empty())
        __builtin_trap();
    return 0;
}
