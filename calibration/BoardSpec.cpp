// Board geometry.
#include "BoardSpec.h"

#include <cmath>

namespace sorter {

std::string BoardSpec::validate() const {
    if (innerCorners.width < 3 || innerCorners.height < 3)
        return "the board needs at least 3 x 3 inner corners";
    if (innerCorners.width == innerCorners.height)
        return "a square board (" + std::to_string(innerCorners.width) + " x " +
               std::to_string(innerCorners.height) +
               ") is ambiguous under rotation: use one with different column and row counts";
    if (!(squareMm > 0) || !std::isfinite(squareMm))
        return "the square size must be a positive length in mm";
    return {};
}

std::vector<cv::Point3f> BoardSpec::objectPoints() const {
    std::vector<cv::Point3f> pts;
    pts.reserve(std::size_t(cornerCount()));
    for (int r = 0; r < innerCorners.height; ++r)
        for (int c = 0; c < innerCorners.width; ++c)
            pts.emplace_back(float(c * squareMm), float(r * squareMm), 0.0f);
    return pts;
}

} // namespace sorter
