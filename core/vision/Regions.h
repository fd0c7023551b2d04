// Binary-image regions for the detector, written to reuse their buffers: nothing here allocates
// once its vectors and images have grown to the sizes a kind of frame needs. Each is checked
// against OpenCV's own function (tst_regions): fillHoles against drawing the external contours
// filled, labelComponents against connectedComponentsWithStats, traceOuterBoundary against
// findContours (RETR_EXTERNAL, CHAIN_APPROX_NONE), convexHull against cv::convexHull,
// distanceTransform against cv::distanceTransform (DIST_L2, DIST_MASK_PRECISE) and
// fitEllipseDirect against cv::fitEllipseDirect.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <vector>

namespace sorter::regions {

// A view of `size` at the top left of `buffer`, which grows (never shrinks, with headroom) to
// hold it: frame-to-frame scratch of varying size without reallocating.
cv::Mat& viewOf(cv::Mat& buffer, cv::Mat& view, cv::Size size, int type);

// Room for `n` elements in `v`, with a quarter more when it has to grow (as viewOf).
template <class T> void reserveFor(std::vector<T>& v, std::size_t n) {
    if (v.capacity() < n)
        v.reserve(n + n / 4 + 16);
}

// Scratch of the run-based region functions: runs of equal pixels row by row, joined by
// union-find.
struct Run {
    int y = 0, x0 = 0, x1 = 0; // pixels [x0, x1) of row y
};
struct RunScratch {
    std::vector<Run> runs;
    std::vector<int> parent, flag;
};

// Fills the holes of a binary mask (0 / non-zero) in place: background pixels not 4-connected to
// the image border become 255, the rest of the mask 0 or 255. A region and its holes are then one
// region, as the area inside an external contour is.
void fillHoles(cv::Mat& mask, RunScratch& scratch);

struct Component {
    int label = 0; // 1, 2, ... in raster order of their first pixel
    int area = 0;  // pixels
    cv::Rect box;
    cv::Point first; // topmost pixel, leftmost of those: where its outer boundary starts
};

// 8-connected components of the non-zero pixels: scratch.runs are their runs and
// scratch.flag[r] the label of run r. Returns the number of components.
int findComponents(const cv::Mat& mask, std::vector<Component>& out, RunScratch& scratch);

// The same, and a label image: `labels` (CV_32S, a view of `labelsBuffer`) gets 0 for background
// and the component's label elsewhere.
int labelComponents(const cv::Mat& mask, cv::Mat& labelsBuffer, cv::Mat& labels,
                    std::vector<Component>& out, RunScratch& scratch);

// The outer boundary of component `label` of `labels`, traced from its first pixel (Moore
// neighbours, Jacob's stopping rule): the 8-connected pixel chain findContours gives with
// CHAIN_APPROX_NONE. A one-pixel component gives that pixel. `image` is a label image (CV_32S: the
// pixels equal to `label`) or a mask (CV_8U: the non-zero pixels, `label` unused).
void traceOuterBoundary(const cv::Mat& image, int label, cv::Point first,
                        std::vector<cv::Point>& out);

// Convex hull (Andrew's monotone chain), collinear points left out.
void convexHull(const std::vector<cv::Point>& points, std::vector<cv::Point>& scratch,
                std::vector<cv::Point>& hull);

// Exact Euclidean distance of every non-zero pixel to the nearest zero pixel (Felzenszwalb and
// Huttenlocher's lower envelope of parabolas, by columns then rows), into `dist` (CV_32F).
// A mask without zero pixels gives about 1e10 everywhere.
struct DistanceScratch {
    std::vector<double> f, d, z;
    std::vector<int> v;
};
void distanceTransform(const cv::Mat& mask, cv::Mat& distBuffer, cv::Mat& dist,
                       DistanceScratch& scratch);

// The 3 x 3 median of an 8-bit image, rows [rowBegin, rowEnd) of `out` (same size, already
// allocated, not `in`), edges replicated: cv::medianBlur with aperture 3, to the pixel. Each
// column's three pixels are sorted, and the median of nine is the median of the largest of the
// minima, the median of the middles and the smallest of the maxima.
void median3x3(const cv::Mat& in, cv::Mat& out, int rowBegin, int rowEnd,
               std::vector<uchar>& scratch);

// Otsu's threshold of an 8-bit histogram: the level t that maximises the between-class variance of
// {v <= t} and {v > t} (the first such level; 0 for a histogram of one value), as cv::threshold
// with THRESH_OTSU finds it.
int otsuLevel(const std::array<double, 256>& histogram);

// Global histogram equalisation as a table: v -> 255 (cdf(v) - cdf(min)) / (N - cdf(min)),
// rounded; the identity for an image of one value.
std::array<uchar, 256> equalizationTable(const std::array<double, 256>& histogram);

// The direct least-squares ellipse (Fitzgibbon's constraint 4AC - B^2 = 1, solved in Halir and
// Flusser's stable form on centred, scaled points). Semi-axes a along `angleRad`, b across it.
struct Ellipse {
    double cx = 0, cy = 0, a = 0, b = 0, angleRad = 0;
    bool valid = false;
};
Ellipse fitEllipseDirect(const std::vector<cv::Point2f>& points);

} // namespace sorter::regions
