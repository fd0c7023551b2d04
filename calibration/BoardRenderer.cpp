// Chessboard rendering by ray casting each pixel's line of sight onto the board plane.
#include "BoardRenderer.h"

#include "core/Angles.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <optional>
#include <random>

namespace sorter {

cv::Mat renderBoard(const CameraModel& camera, const BoardSpec& board, const BoardView& view,
                    std::vector<cv::Point2f>* corners) {
    const int W = camera.imageWidth, H = camera.imageHeight;
    cv::Mat image(H, W, CV_8U);
    const Eigen::Matrix3d R = view.T_cam_board.linear();
    const Eigen::Vector3d t = view.T_cam_board.translation();
    const Eigen::Vector3d n = R.col(2); // board normal in the camera frame
    const double nt = n.dot(t);
    const double sq = board.squareMm;
    // Squares span [-sq, cols * sq] x [-sq, rows * sq]; a white margin of half a square around
    // them.
    const double x0 = -1.5 * sq, x1 = (board.innerCorners.width + 0.5) * sq;
    const double y0 = -1.5 * sq, y1 = (board.innerCorners.height + 0.5) * sq;
    constexpr int kSub = 4;
    cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& rows) {
        for (int v = rows.start; v < rows.end; ++v) {
            uchar* out = image.ptr<uchar>(v);
            for (int u = 0; u < W; ++u) {
                const auto m = camera.pixelToNormalized({double(u), double(v)});
                if (!m) {
                    out[u] = 110;
                    continue;
                }
                // Sub-pixel offsets through the local inverse Jacobian of the lens model.
                const Eigen::Matrix2d Jinv = camera.normalizedToPixelJacobian(*m).inverse();
                double sum = 0;
                for (int sy = 0; sy < kSub; ++sy)
                    for (int sx = 0; sx < kSub; ++sx) {
                        const Eigen::Vector2d d((sx + 0.5) / kSub - 0.5, (sy + 0.5) / kSub - 0.5);
                        const Eigen::Vector2d q = *m + Jinv * d;
                        const Eigen::Vector3d ray(q.x(), q.y(), 1.0);
                        const double denom = n.dot(ray);
                        double value = 110; // background
                        if (std::abs(denom) > 1e-12 && nt / denom > 0) {
                            const Eigen::Vector3d b = R.transpose() * (ray * (nt / denom) - t);
                            if (b.x() >= x0 && b.x() <= x1 && b.y() >= y0 && b.y() <= y1) {
                                const int cx = int(std::floor(b.x() / sq)),
                                          cy = int(std::floor(b.y() / sq));
                                const bool inSquares =
                                    b.x() >= -sq && b.x() < board.innerCorners.width * sq &&
                                    b.y() >= -sq && b.y() < board.innerCorners.height * sq;
                                value = inSquares && ((cx + cy) & 1) == 0 ? 30 : 220;
                            }
                        }
                        sum += value;
                    }
                out[u] = static_cast<uchar>(std::lround(sum / (kSub * kSub)));
            }
        }
    });
    if (view.blurSigmaPx > 0)
        cv::GaussianBlur(image, image, cv::Size(), view.blurSigmaPx);
    if (view.noiseSigma > 0) {
        cv::Mat noise(H, W, CV_16S);
        cv::RNG rng(view.seed * 0x9E3779B97F4A7C15ull + 7);
        rng.fill(noise, cv::RNG::NORMAL, 0, view.noiseSigma);
        cv::add(image, noise, image, cv::noArray(), CV_8U);
    }
    if (corners) {
        corners->clear();
        for (const cv::Point3f& p : board.objectPoints()) {
            const Eigen::Vector3d pc = view.T_cam_board * Eigen::Vector3d(p.x, p.y, p.z);
            const Eigen::Vector2d px = camera.normalizedToPixel({pc.x() / pc.z(), pc.y() / pc.z()});
            corners->emplace_back(float(px.x()), float(px.y()));
        }
    }
    return image;
}

namespace {

// The board's distances at which it fills between a third and two thirds of the image width.
struct BoardDepths {
    double zNear, zFar;
};

BoardDepths depthsFor(const CameraModel& camera, const BoardSpec& board) {
    const double bw = (board.innerCorners.width + 2) * board.squareMm;
    return {camera.fx * bw / (0.66 * camera.imageWidth),
            camera.fx * bw / (0.33 * camera.imageWidth)};
}

// The board tilted (rad) and spun about its centre, its centre on the line of sight of pixel
// (px, py) at depth z; empty unless the whole board, margin included, is in view with 2 % to
// spare.
std::optional<BoardView> viewAt(const CameraModel& camera, const BoardSpec& board, double px,
                                double py, double z, double tiltX, double tiltY, double spin) {
    const double sq = board.squareMm;
    const double bw = (board.innerCorners.width + 2) * sq,
                 bh = (board.innerCorners.height + 2) * sq;
    BoardView v;
    v.T_cam_board.linear() = (Eigen::AngleAxisd(tiltX, Eigen::Vector3d::UnitX()) *
                              Eigen::AngleAxisd(tiltY, Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ()))
                                 .toRotationMatrix();
    const Eigen::Vector3d centreCam(z * (px - camera.cx) / camera.fx,
                                    z * (py - camera.cy) / camera.fy, z);
    const Eigen::Vector3d centreBoard(0.5 * (board.innerCorners.width - 1) * sq,
                                      0.5 * (board.innerCorners.height - 1) * sq, 0);
    v.T_cam_board.translation() = centreCam - v.T_cam_board.linear() * centreBoard;
    for (double bx : {-1.5 * sq, bw - 1.5 * sq})
        for (double by : {-1.5 * sq, bh - 1.5 * sq}) {
            const Eigen::Vector3d pc = v.T_cam_board * Eigen::Vector3d(bx, by, 0);
            if (pc.z() <= 0)
                return std::nullopt;
            const Eigen::Vector2d p = camera.normalizedToPixel({pc.x() / pc.z(), pc.y() / pc.z()});
            if (!(p.x() > 0.02 * camera.imageWidth && p.x() < 0.98 * camera.imageWidth &&
                  p.y() > 0.02 * camera.imageHeight && p.y() < 0.98 * camera.imageHeight))
                return std::nullopt;
        }
    return v;
}

} // namespace

std::vector<BoardView> randomBoardViews(const CameraModel& camera, const BoardSpec& board,
                                        int count, std::uint64_t seed, double maxTiltDeg) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u01(0, 1);
    const BoardDepths d = depthsFor(camera, board);
    std::vector<BoardView> views;
    for (int attempt = 0; attempt < 100000 && int(views.size()) < count; ++attempt) {
        const double tiltX = degToRad(maxTiltDeg) * (2 * u01(rng) - 1);
        const double tiltY = degToRad(maxTiltDeg) * (2 * u01(rng) - 1);
        const double spin = degToRad(20.0) * (2 * u01(rng) - 1);
        const double z = d.zNear + (d.zFar - d.zNear) * u01(rng);
        const double px = (0.1 + 0.8 * u01(rng)) * camera.imageWidth,
                     py = (0.1 + 0.8 * u01(rng)) * camera.imageHeight;
        if (std::optional<BoardView> v = viewAt(camera, board, px, py, z, tiltX, tiltY, spin)) {
            v->seed = seed * 1000 + std::uint64_t(views.size());
            views.push_back(*v);
        }
    }
    return views;
}

std::vector<BoardView> touringBoardViews(const CameraModel& camera, const BoardSpec& board,
                                         int count, std::uint64_t seed) {
    struct Stop {
        double u, v;         // where in the image (fractions of its size)
        bool near;           // at the near distance, else the far one
        double tiltX, tiltY; // deg
    };
    const std::vector<Stop> tour = {
        // Far and nearly flat, corners first: the corners carry the distortion.
        {0.1, 0.1, false, 8, -8},
        {0.9, 0.1, false, 8, 8},
        {0.1, 0.9, false, -8, -8},
        {0.9, 0.9, false, -8, 8},
        {0.5, 0.1, false, 10, 0},
        {0.5, 0.9, false, -10, 0},
        {0.1, 0.5, false, 0, -10},
        {0.9, 0.5, false, 0, 10},
        {0.5, 0.5, false, 0, 0},
        // Near, tilted towards each edge.
        {0.3, 0.5, true, 0, 30},
        {0.7, 0.5, true, 0, -30},
        {0.5, 0.3, true, 30, 0},
        {0.5, 0.7, true, -30, 0},
        {0.5, 0.5, true, 0, 0},
    };
    const BoardDepths d = depthsFor(camera, board);
    std::vector<BoardView> views;
    for (const Stop& s : tour) {
        if (int(views.size()) >= count)
            break;
        const double z = s.near ? d.zNear * 1.1 : d.zFar;
        // Pulled towards the centre in tenths until the whole board is in view.
        for (int k = 0; k <= 8; ++k) {
            const double t = 0.1 * k;
            const double u = s.u + t * (0.5 - s.u), v = s.v + t * (0.5 - s.v);
            if (std::optional<BoardView> view =
                    viewAt(camera, board, u * camera.imageWidth, v * camera.imageHeight, z,
                           degToRad(s.tiltX), degToRad(s.tiltY), 0.0)) {
                view->seed = seed * 1000 + std::uint64_t(views.size());
                views.push_back(*view);
                break;
            }
        }
    }
    if (int(views.size()) < count) {
        const std::vector<BoardView> more =
            randomBoardViews(camera, board, count - int(views.size()), seed);
        for (BoardView v : more) {
            v.seed = seed * 1000 + std::uint64_t(views.size());
            views.push_back(v);
        }
    }
    return views;
}

Eigen::Isometry3d boardOnTable(const Eigen::Vector2d& firstCornerMm) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
    T.translation() = Eigen::Vector3d(firstCornerMm.x(), firstCornerMm.y(), 0);
    return T;
}

BoardView boardLyingOnTable(const CameraModel& camera, const Eigen::Vector2d& firstCornerMm) {
    BoardView v;
    v.T_cam_board = camera.T_cam_table * boardOnTable(firstCornerMm);
    return v;
}

} // namespace sorter
