#include "Regions.h"

#include <opencv2/core/hal/intrin.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace sorter::regions {

cv::Mat& viewOf(cv::Mat& buffer, cv::Mat& view, cv::Size size, int type) {
    if (buffer.empty() || buffer.type() != type || buffer.rows < size.height ||
        buffer.cols < size.width) {
        // A quarter more than asked in each direction than the largest so far: a stream of
        // frames settles after a few.
        const int rows = std::max(buffer.type() == type ? buffer.rows : 0, size.height * 5 / 4 + 1);
        const int cols = std::max(buffer.type() == type ? buffer.cols : 0, size.width * 5 / 4 + 1);
        buffer.create(rows, cols, type);
    }
    view = buffer(cv::Rect(0, 0, size.width, size.height));
    return view;
}

namespace {

// Runs of pixels equal to `value` != 0 (foreground) or == 0 (background) row by row, joined into
// components by union-find: `runs` in raster order, `parent` their union-find forest.
void findRuns(const cv::Mat& mask, bool foreground, bool eightConnected, RunScratch& s) {
    s.runs.clear();
    s.parent.clear();
    std::size_t previousStart = 0, previousEnd = 0;
    auto find = [&](int r) {
        while (s.parent[std::size_t(r)] != r) {
            s.parent[std::size_t(r)] = s.parent[std::size_t(s.parent[std::size_t(r)])];
            r = s.parent[std::size_t(r)];
        }
        return r;
    };
    const int reach = eightConnected ? 1 : 0; // diagonal neighbours join runs a pixel apart
    for (int y = 0; y < mask.rows; ++y) {
        const uchar* m = mask.ptr<uchar>(y);
        const std::size_t rowStart = s.runs.size();
        int x = 0;
        // Eight pixels at a time across stretches that are all 0 (or, inside a run of a 0/255
        // mask, all 255).
        const std::uint64_t skipValue = foreground ? 0 : ~std::uint64_t(0);
        auto skip = [&](int at, std::uint64_t value) {
            while (at + 8 <= mask.cols) {
                std::uint64_t word;
                std::memcpy(&word, m + at, 8);
                if (word != value)
                    break;
                at += 8;
            }
            return at;
        };
        while (x < mask.cols) {
            x = skip(x, skipValue);
            while (x < mask.cols && (m[x] != 0) != foreground)
                ++x;
            if (x == mask.cols)
                break;
            const int x0 = x;
            x = skip(x, ~skipValue);
            while (x < mask.cols && (m[x] != 0) == foreground)
                ++x;
            const int index = int(s.runs.size());
            s.runs.push_back({y, x0, x});
            s.parent.push_back(index);
            // Join with the previous row's runs it touches (they are sorted by x).
            // The previous row's runs that end left of this run end left of the row's later runs
            // too: the cursor only moves right, so a row costs its runs plus the row above's.
            while (previousStart < previousEnd && s.runs[previousStart].x1 + reach <= x0)
                ++previousStart;
            for (std::size_t p = previousStart; p < previousEnd; ++p) {
                const Run& above = s.runs[p];
                if (above.x1 + reach <= x0)
                    continue;
                if (above.x0 >= x + reach)
                    break;
                const int a = find(int(p)), b = find(index);
                if (a != b)
                    s.parent[std::size_t(std::max(a, b))] = std::min(a, b);
            }
        }
        previousStart = rowStart;
        previousEnd = s.runs.size();
    }
    for (std::size_t r = 0; r < s.runs.size(); ++r)
        s.parent[r] = find(int(r));
}

} // namespace

void fillHoles(cv::Mat& mask, RunScratch& s) {
    CV_Assert(mask.type() == CV_8U);
    // Background runs, 4-connected (the complement of 8-connected regions); those joined to a run
    // on the border are outside, the others are holes.
    findRuns(mask, false, false, s);
    reserveFor(s.flag, s.runs.size());
    s.flag.assign(s.runs.size(), 0);
    for (std::size_t r = 0; r < s.runs.size(); ++r) {
        const Run& run = s.runs[r];
        if (run.y == 0 || run.y == mask.rows - 1 || run.x0 == 0 || run.x1 == mask.cols)
            s.flag[std::size_t(s.parent[r])] = 1;
    }
    for (int y = 0; y < mask.rows; ++y) {
        uchar* m = mask.ptr<uchar>(y);
        for (int x = 0; x < mask.cols; ++x)
            m[x] = m[x] ? 255 : 0;
    }
    for (std::size_t r = 0; r < s.runs.size(); ++r)
        if (!s.flag[std::size_t(s.parent[r])]) {
            const Run& run = s.runs[r];
            std::fill(mask.ptr<uchar>(run.y) + run.x0, mask.ptr<uchar>(run.y) + run.x1, uchar(255));
        }
}

int findComponents(const cv::Mat& mask, std::vector<Component>& out, RunScratch& s) {
    CV_Assert(mask.type() == CV_8U);
    findRuns(mask, true, true, s);
    // Components numbered in raster order of their first run (roots are their first runs).
    reserveFor(s.flag, s.runs.size());
    s.flag.assign(s.runs.size(), 0);
    out.clear();
    for (std::size_t r = 0; r < s.runs.size(); ++r) {
        const Run& run = s.runs[r];
        const std::size_t root = std::size_t(s.parent[r]);
        if (root == r) {
            Component c;
            c.label = int(out.size()) + 1;
            c.first = {run.x0, run.y};
            c.box = cv::Rect(run.x0, run.y, 0, 0);
            out.push_back(c);
            s.flag[r] = c.label;
        }
        Component& c = out[std::size_t(s.flag[root]) - 1];
        c.area += run.x1 - run.x0;
        const int x0 = std::min(c.box.x, run.x0), x1 = std::max(c.box.x + c.box.width, run.x1);
        const int y1 = std::max(c.box.y + c.box.height, run.y + 1);
        c.box = cv::Rect(x0, c.box.y, x1 - x0, y1 - c.box.y);
    }
    for (std::size_t r = 0; r < s.runs.size(); ++r)
        s.flag[r] = s.flag[std::size_t(s.parent[r])]; // every run's own label
    return int(out.size());
}

int labelComponents(const cv::Mat& mask, cv::Mat& labelsBuffer, cv::Mat& labels,
                    std::vector<Component>& out, RunScratch& s) {
    findComponents(mask, out, s);
    viewOf(labelsBuffer, labels, mask.size(), CV_32S);
    for (int y = 0; y < labels.rows; ++y)
        std::fill_n(labels.ptr<int>(y), labels.cols, 0);
    for (std::size_t r = 0; r < s.runs.size(); ++r) {
        const Run& run = s.runs[r];
        std::fill(labels.ptr<int>(run.y) + run.x0, labels.ptr<int>(run.y) + run.x1, s.flag[r]);
    }
    return int(out.size());
}

namespace {

// The 8 neighbours clockwise on screen (y down), from east.
constexpr int kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDy[8] = {0, 1, 1, 1, 0, -1, -1, -1};
// Direction index of an offset (dx, dy) in [-1, 1]^2, at (dy + 1) * 3 + dx + 1.
constexpr int kDirOf[9] = {5, 6, 7, 4, -1, 0, 3, 2, 1};

} // namespace

namespace {

template <class Inside>
void traceWith(const cv::Mat& image, Inside inside, cv::Point first, std::vector<cv::Point>& out) {
    out.clear();
    cv::Point c = first;
    int back = 4; // west of the first pixel is outside: it is the leftmost of the topmost row
    int firstMove = -1;
    // Each pixel of the chain is entered at most from 8 directions; the bound only guards
    // against a label image changed under the trace.
    const std::size_t limit = 8 * std::size_t(image.rows) * std::size_t(image.cols) + 8;
    while (out.size() < limit) {
        int d = -1;
        for (int k = 1; k <= 8; ++k) {
            const int dd = (back + k) & 7;
            if (inside(c.x + kDx[dd], c.y + kDy[dd])) {
                d = dd;
                break;
            }
        }
        if (d < 0) { // a single pixel
            out.push_back(c);
            return;
        }
        if (firstMove < 0)
            firstMove = d;
        else if (c == first && d == firstMove)
            return;
        out.push_back(c);
        // The outside neighbour looked at just before the move becomes the new backtrack.
        const int bx = c.x + kDx[(d + 7) & 7], by = c.y + kDy[(d + 7) & 7];
        c = {c.x + kDx[d], c.y + kDy[d]};
        back = kDirOf[(by - c.y + 1) * 3 + (bx - c.x + 1)];
    }
}

} // namespace

void traceOuterBoundary(const cv::Mat& image, int label, cv::Point first,
                        std::vector<cv::Point>& out) {
    CV_Assert(image.type() == CV_32S || image.type() == CV_8U);
    if (image.type() == CV_32S)
        traceWith(
            image,
            [&](int x, int y) {
                return x >= 0 && y >= 0 && x < image.cols && y < image.rows &&
                       image.ptr<int>(y)[x] == label;
            },
            first, out);
    else
        traceWith(
            image,
            [&](int x, int y) {
                return x >= 0 && y >= 0 && x < image.cols && y < image.rows &&
                       image.ptr<uchar>(y)[x] != 0;
            },
            first, out);
}

void convexHull(const std::vector<cv::Point>& points, std::vector<cv::Point>& scratch,
                std::vector<cv::Point>& hull) {
    reserveFor(scratch, points.size());
    scratch.assign(points.begin(), points.end());
    std::sort(scratch.begin(), scratch.end(), [](const cv::Point& a, const cv::Point& b) {
        return a.x < b.x || (a.x == b.x && a.y < b.y);
    });
    scratch.erase(std::unique(scratch.begin(), scratch.end()), scratch.end());
    hull.clear();
    const std::size_t n = scratch.size();
    if (n < 3) {
        hull.assign(scratch.begin(), scratch.end());
        return;
    }
    auto cross = [](const cv::Point& o, const cv::Point& a, const cv::Point& b) {
        return std::int64_t(a.x - o.x) * (b.y - o.y) - std::int64_t(a.y - o.y) * (b.x - o.x);
    };
    reserveFor(hull, 2 * n);
    hull.resize(2 * n);
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], scratch[i]) <= 0)
            --k;
        hull[k++] = scratch[i];
    }
    for (std::size_t i = n - 1, lower = k + 1; i-- > 0;) {
        while (k >= lower && cross(hull[k - 2], hull[k - 1], scratch[i]) <= 0)
            --k;
        hull[k++] = scratch[i];
    }
    hull.resize(k - 1); // the last point is the first again
}

namespace {

// Far enough that no real squared distance comes near it, finite so that the envelope's
// intersections stay ordinary numbers.
constexpr double kFar = 1e20;

// Squared distance transform of one line: d[q] = min_p (q - p)^2 + f[p]; v and z hold the lower
// envelope's parabolas and their boundaries.
void distance1d(const double* f, int n, double* d, int* v, double* z) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    int k = 0;
    v[0] = 0;
    z[0] = -kInf;
    z[1] = kInf;
    for (int q = 1; q < n; ++q) {
        auto meet = [&](int p) {
            return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
        };
        double s = meet(v[k]);
        while (s <= z[k]) // z[0] is -infinity: ends at k = 0 at the latest
            s = meet(v[--k]);
        ++k;
        v[k] = q;
        z[k] = s;
        z[k + 1] = kInf;
    }
    k = 0;
    for (int q = 0; q < n; ++q) {
        while (z[k + 1] < q)
            ++k;
        const double dq = double(q - v[k]);
        d[q] = dq * dq + f[v[k]];
    }
}

} // namespace

void distanceTransform(const cv::Mat& mask, cv::Mat& distBuffer, cv::Mat& dist,
                       DistanceScratch& s) {
    CV_Assert(mask.type() == CV_8U);
    const int rows = mask.rows, cols = mask.cols;
    viewOf(distBuffer, dist, mask.size(), CV_32F);
    // Sized to this mask within the capacity a caller reserved (reserveFor): growth, when it
    // comes, depends on the mask alone and not on what this scratch measured before.
    const std::size_t n = std::size_t(std::max(rows, cols)) + 1;
    for (std::vector<double>* v : {&s.f, &s.d}) {
        reserveFor(*v, n);
        v->resize(n);
    }
    reserveFor(s.z, n + 1);
    s.z.resize(n + 1);
    reserveFor(s.v, n);
    s.v.resize(n);
    // Columns: distance to the nearest zero in the same column, by a pass down and a pass up,
    // row by row (Meijster's first phase), squared.
    const float far = float(rows + cols) * 2.0f;
    for (int y = 0; y < rows; ++y) {
        const uchar* m = mask.ptr<uchar>(y);
        float* g = dist.ptr<float>(y);
        const float* above = y > 0 ? dist.ptr<float>(y - 1) : nullptr;
        for (int x = 0; x < cols; ++x)
            g[x] = m[x] == 0 ? 0.0f : above ? above[x] + 1.0f : far;
    }
    for (int y = rows - 2; y >= 0; --y) {
        float* g = dist.ptr<float>(y);
        const float* below = dist.ptr<float>(y + 1);
        for (int x = 0; x < cols; ++x)
            g[x] = std::min(g[x], below[x] + 1.0f);
    }
    for (int y = 0; y < rows; ++y) {
        float* g = dist.ptr<float>(y);
        for (int x = 0; x < cols; ++x)
            g[x] = g[x] >= far ? float(kFar) : g[x] * g[x];
    }
    // Rows: the least over the row of column distance plus the squared step along the row.
    for (int y = 0; y < rows; ++y) {
        float* out = dist.ptr<float>(y);
        for (int x = 0; x < cols; ++x)
            s.f[x] = double(out[x]);
        distance1d(s.f.data(), cols, s.d.data(), s.v.data(), s.z.data());
        for (int x = 0; x < cols; ++x)
            out[x] = float(std::sqrt(s.d[x]));
    }
}

void median3x3(const cv::Mat& in, cv::Mat& out, int rowBegin, int rowEnd,
               std::vector<uchar>& scratch) {
    CV_Assert(in.type() == CV_8U && out.type() == CV_8U && in.size() == out.size() &&
              in.data != out.data);
    const int cols = in.cols, rows = in.rows;
    if (cols == 0)
        return;
    // Per row: the sorted triple of each column, with one replicated column at each end.
    const std::size_t stride = std::size_t(cols) + 2;
    reserveFor(scratch, 3 * stride); // as distanceTransform's: within what the caller reserved
    scratch.resize(3 * stride);
    uchar* const lo = scratch.data();
    uchar* const mid = lo + stride;
    uchar* const hi = mid + stride;
    for (int y = rowBegin; y < rowEnd; ++y) {
        const uchar* a = in.ptr<uchar>(std::max(y - 1, 0));
        const uchar* b = in.ptr<uchar>(y);
        const uchar* c = in.ptr<uchar>(std::min(y + 1, rows - 1));
        int x = 0;
#if CV_SIMD
        // OpenCV's universal intrinsics: the same min/max network, a vector of pixels at a time.
        const int lanes = cv::v_uint8::nlanes;
        for (; x + lanes <= cols; x += lanes) {
            const cv::v_uint8 p = cv::vx_load(a + x), q = cv::vx_load(b + x),
                              r = cv::vx_load(c + x);
            const cv::v_uint8 pq = cv::v_min(p, q), PQ = cv::v_max(p, q);
            cv::v_store(lo + x + 1, cv::v_min(pq, r));
            cv::v_store(hi + x + 1, cv::v_max(PQ, r));
            cv::v_store(mid + x + 1, cv::v_max(pq, cv::v_min(PQ, r)));
        }
#endif
        for (; x < cols; ++x) {
            const uchar p = a[x], q = b[x], r = c[x];
            const uchar pq = std::min(p, q), PQ = std::max(p, q);
            lo[x + 1] = std::min(pq, r);
            hi[x + 1] = std::max(PQ, r);
            mid[x + 1] = std::max(pq, std::min(PQ, r));
        }
        lo[0] = lo[1];
        mid[0] = mid[1];
        hi[0] = hi[1];
        lo[cols + 1] = lo[cols];
        mid[cols + 1] = mid[cols];
        hi[cols + 1] = hi[cols];
        uchar* o = out.ptr<uchar>(y);
        x = 0;
#if CV_SIMD
        for (; x + lanes <= cols; x += lanes) {
            const cv::v_uint8 maxLo = cv::v_max(
                cv::v_max(cv::vx_load(lo + x), cv::vx_load(lo + x + 1)), cv::vx_load(lo + x + 2));
            const cv::v_uint8 minHi = cv::v_min(
                cv::v_min(cv::vx_load(hi + x), cv::vx_load(hi + x + 1)), cv::vx_load(hi + x + 2));
            const cv::v_uint8 m0 = cv::vx_load(mid + x), m1 = cv::vx_load(mid + x + 1),
                              m2 = cv::vx_load(mid + x + 2);
            const cv::v_uint8 m01 = cv::v_min(m0, m1), M01 = cv::v_max(m0, m1);
            const cv::v_uint8 medMid = cv::v_max(m01, cv::v_min(M01, m2));
            const cv::v_uint8 u = cv::v_min(maxLo, medMid), U = cv::v_max(maxLo, medMid);
            cv::v_store(o + x, cv::v_max(u, cv::v_min(U, minHi)));
        }
#endif
        for (; x < cols; ++x) {
            const uchar maxLo = std::max(std::max(lo[x], lo[x + 1]), lo[x + 2]);
            const uchar minHi = std::min(std::min(hi[x], hi[x + 1]), hi[x + 2]);
            const uchar m0 = mid[x], m1 = mid[x + 1], m2 = mid[x + 2];
            const uchar m01 = std::min(m0, m1), M01 = std::max(m0, m1);
            const uchar medMid = std::max(m01, std::min(M01, m2));
            // The median of maxLo, medMid and minHi.
            const uchar u = std::min(maxLo, medMid), U = std::max(maxLo, medMid);
            o[x] = std::max(u, std::min(U, minHi));
        }
    }
}

int otsuLevel(const std::array<double, 256>& h) {
    double total = 0, sum = 0;
    for (int v = 0; v < 256; ++v) {
        total += h[v];
        sum += v * h[v];
    }
    if (!(total > 0))
        return 0;
    double below = 0, belowSum = 0, best = 0;
    int level = 0;
    for (int t = 0; t < 256; ++t) {
        below += h[t];
        belowSum += t * h[t];
        const double q1 = below / total, q2 = 1.0 - q1;
        if (std::min(q1, q2) < std::numeric_limits<float>::epsilon() ||
            std::max(q1, q2) > 1.0 - std::numeric_limits<float>::epsilon())
            continue;
        const double mean1 = belowSum / below, mean2 = (sum - belowSum) / (total - below);
        const double between = q1 * q2 * (mean1 - mean2) * (mean1 - mean2);
        if (between > best) {
            best = between;
            level = t;
        }
    }
    return level;
}

std::array<uchar, 256> equalizationTable(const std::array<double, 256>& h) {
    std::array<uchar, 256> table{};
    double total = 0;
    for (double c : h)
        total += c;
    int first = 0;
    while (first < 256 && h[first] == 0)
        ++first;
    if (first == 256 || h[first] == total) {
        for (int v = 0; v < 256; ++v)
            table[v] = uchar(v);
        return table;
    }
    const double scale = 255.0 / (total - h[first]);
    double cdf = 0;
    for (int v = 0; v < 256; ++v) {
        if (v > first)
            cdf += h[v];
        table[v] = v < first ? 0 : uchar(std::clamp(std::lround(cdf * scale), 0L, 255L));
    }
    return table;
}

Ellipse fitEllipseDirect(const std::vector<cv::Point2f>& points) {
    Ellipse e;
    const std::size_t n = points.size();
    if (n < 6)
        return e;
    double mx = 0, my = 0;
    for (const cv::Point2f& p : points) {
        mx += p.x;
        my += p.y;
    }
    mx /= double(n);
    my /= double(n);
    double spread = 0;
    for (const cv::Point2f& p : points)
        spread += (p.x - mx) * (p.x - mx) + (p.y - my) * (p.y - my);
    const double scale = std::sqrt(spread / double(n));
    if (!(scale > 0))
        return e;
    Eigen::Matrix3d S1 = Eigen::Matrix3d::Zero(), S2 = Eigen::Matrix3d::Zero(),
                    S3 = Eigen::Matrix3d::Zero();
    for (const cv::Point2f& p : points) {
        const double x = (p.x - mx) / scale, y = (p.y - my) / scale;
        const Eigen::Vector3d d1(x * x, x * y, y * y), d2(x, y, 1.0);
        S1 += d1 * d1.transpose();
        S2 += d1 * d2.transpose();
        S3 += d2 * d2.transpose();
    }
    Eigen::FullPivLU<Eigen::Matrix3d> lu(S3);
    if (!lu.isInvertible())
        return e;
    const Eigen::Matrix3d T = -lu.inverse() * S2.transpose();
    const Eigen::Matrix3d M = S1 + S2 * T;
    Eigen::Matrix3d reduced; // C1^-1 M, C1 the constraint 4AC - B^2
    reduced.row(0) = M.row(2) / 2.0;
    reduced.row(1) = -M.row(1);
    reduced.row(2) = M.row(0) / 2.0;
    Eigen::EigenSolver<Eigen::Matrix3d> solver(reduced);
    if (solver.info() != Eigen::Success)
        return e;
    Eigen::Vector3d a1 = Eigen::Vector3d::Zero();
    bool found = false;
    for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3d v = solver.eigenvectors().col(i).real();
        const bool real = std::abs(solver.eigenvalues()[i].imag()) <=
                          1e-12 * (1.0 + std::abs(solver.eigenvalues()[i].real()));
        if (real && 4 * v[0] * v[2] - v[1] * v[1] > 0) {
            a1 = v;
            found = true;
            break;
        }
    }
    if (!found)
        return e;
    const Eigen::Vector3d a2 = T * a1;
    const double A = a1[0], B = a1[1], C = a1[2], D = a2[0], E = a2[1], F = a2[2];
    const double den = B * B - 4 * A * C;
    if (!(den < 0))
        return e;
    const double x0 = (2 * C * D - B * E) / den, y0 = (2 * A * E - B * D) / den;
    const double f0 = A * x0 * x0 + B * x0 * y0 + C * y0 * y0 + D * x0 + E * y0 + F;
    Eigen::Matrix2d Q;
    Q << A, B / 2, B / 2, C;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> q(Q);
    const Eigen::Vector2d lambda = q.eigenvalues(); // ascending: the first is the major axis's
    if (!(-f0 / lambda[0] > 0 && -f0 / lambda[1] > 0))
        return e;
    e.cx = mx + scale * x0;
    e.cy = my + scale * y0;
    e.a = scale * std::sqrt(-f0 / lambda[0]);
    e.b = scale * std::sqrt(-f0 / lambda[1]);
    if (e.a < e.b) // same sign convention either way: the first axis is the longer
        std::swap(e.a, e.b);
    const Eigen::Vector2d major =
        q.eigenvectors().col(std::abs(lambda[0]) <= std::abs(lambda[1]) ? 0 : 1);
    e.angleRad = std::atan2(major.y(), major.x());
    e.valid = std::isfinite(e.cx) && std::isfinite(e.cy) && std::isfinite(e.a) &&
              std::isfinite(e.b) && e.b > 0;
    return e;
}

} // namespace sorter::regions
