// The detector's own region functions against OpenCV's, which they replace only because OpenCV's
// allocate on every call: same pixels, same chains, same distances, same ellipses.
#include "core/vision/Regions.h"
#include "core/vision/WorkerPool.h"
#include "tests/support/AllocationCounter.h"

#include <QtTest>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <random>

using namespace sorter;

namespace {

// Blobby masks: filled ellipses (fruit-like), some with holes, some touching each other or the
// border, one-pixel specks and thin lines; zero border of `pad` pixels unless 0.
cv::Mat randomMask(std::mt19937& rng, int pad) {
    std::uniform_int_distribution<int> w(40, 160), n(1, 6);
    cv::Mat m = cv::Mat::zeros(w(rng), w(rng), CV_8U);
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0, k = n(rng); i < k; ++i) {
        const cv::Point c(int(u(rng) * m.cols), int(u(rng) * m.rows));
        const cv::Size axes(2 + int(u(rng) * 25), 2 + int(u(rng) * 25));
        cv::ellipse(m, c, axes, u(rng) * 180, 0, 360, 255, cv::FILLED);
        if (u(rng) < 0.4)
            cv::ellipse(m, c, axes / 3, u(rng) * 180, 0, 360, 0, cv::FILLED); // a hole
        if (u(rng) < 0.3)
            cv::line(m, c, c + cv::Point(int(u(rng) * 30), int(u(rng) * 30)), 255, 1);
    }
    for (int i = 0; i < 5; ++i)
        m.at<uchar>(int(u(rng) * m.rows), int(u(rng) * m.cols)) = 255;
    if (pad > 0) {
        m.rowRange(0, pad).setTo(0);
        m.rowRange(m.rows - pad, m.rows).setTo(0);
        m.colRange(0, pad).setTo(0);
        m.colRange(m.cols - pad, m.cols).setTo(0);
    }
    return m;
}

std::vector<cv::Point> sorted(std::vector<cv::Point> v) {
    std::sort(v.begin(), v.end(), [](const cv::Point& a, const cv::Point& b) {
        return a.x < b.x || (a.x == b.x && a.y < b.y);
    });
    return v;
}

// Fitzgibbon's criterion: the sum of squared algebraic distances of the conic normalised to
// 4AC - B^2 = 1.
double algebraicCost(const std::vector<cv::Point2f>& pts, double cx, double cy, double a, double b,
                     double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    const double A = c * c / (a * a) + s * s / (b * b), B = 2 * c * s * (1 / (a * a) - 1 / (b * b)),
                 C = s * s / (a * a) + c * c / (b * b);
    const double D = -2 * A * cx - B * cy, E = -2 * C * cy - B * cx,
                 F = A * cx * cx + B * cx * cy + C * cy * cy - 1;
    const double k = 1 / std::sqrt(4 * A * C - B * B);
    double sum = 0;
    for (const cv::Point2f& p : pts) {
        const double v =
            k * (A * p.x * p.x + B * p.x * p.y + C * p.y * p.y + D * p.x + E * p.y + F);
        sum += v * v;
    }
    return sum;
}

} // namespace

class TestRegions : public QObject {
    Q_OBJECT
  private slots:
    void fillHolesIsTheFilledExternalContours();
    void componentsAreOpenCvs();
    void outerBoundaryIsFindContoursChain();
    void convexHullIsOpenCvs();
    void distanceTransformIsExact();
    void ellipseFitIsFitzgibbons();
    void viewsReuseTheirBuffer();
    void otsuAndEqualizationAreOpenCvs();
    void workerPoolRunsEveryIndexOnce();
    void medianIsOpenCvs();
    void scratchReservedByTheCallerIsEnough();
};

void TestRegions::scratchReservedByTheCallerIsEnough() {
    // The detector reserves each thread's scratch for the frame's largest blob (reserveFor), then
    // any thread may measure any blob. A function that sized its scratch beyond what was reserved
    // would allocate in whichever thread happened to get the blob: allocations would depend on the
    // scheduling (it showed as one allocation in four frames, now and then, under load). Here the
    // scratch was reserved for a smaller mask, then again for this one (within the headroom, so
    // nothing new was reserved): using it allocates nothing.
    regions::DistanceScratch dist;
    std::vector<uchar> median;
    for (const std::size_t n : {std::size_t(101), std::size_t(120)}) {
        for (std::vector<double>* v : {&dist.f, &dist.d})
            regions::reserveFor(*v, n);
        regions::reserveFor(dist.z, n + 1);
        regions::reserveFor(dist.v, n);
        regions::reserveFor(median, 3 * (n + 1)); // stride: columns + 2
    }
    QVERIFY(dist.f.capacity() < 120 + 120 / 4 + 16); // the second reserve added nothing
    cv::Mat mask(50, 119, CV_8U, cv::Scalar(0)), distBuf, d;
    cv::circle(mask, {60, 25}, 20, cv::Scalar(255), cv::FILLED);
    cv::Mat grey(50, 119, CV_8U), out(50, 119, CV_8U);
    cv::randu(grey, 0, 255);
    regions::viewOf(distBuf, d, mask.size(), CV_32F);
    const sorter::testing::AllocationScope scope;
    regions::distanceTransform(mask, distBuf, d, dist);
    regions::median3x3(grey, out, 0, grey.rows, median);
    QCOMPARE(scope.count(), std::uint64_t(0));
    // And they did their work: the centre of a disc of radius 20 lies 20 px or more from the
    // nearest pixel outside it; the median of the noise is not the noise.
    QVERIFY(d.at<float>(25, 60) >= 20.0f);
    QVERIFY(cv::norm(out, grey, cv::NORM_L1) > 0);
}

void TestRegions::fillHolesIsTheFilledExternalContours() {
    std::mt19937 rng(1);
    regions::RunScratch stack;
    for (int t = 0; t < 200; ++t) {
        const cv::Mat m = randomMask(rng, t % 2 ? 0 : 2);
        std::vector<std::vector<cv::Point>> contours;
        cv::findContours(m, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
        cv::Mat expected = cv::Mat::zeros(m.size(), CV_8U);
        cv::drawContours(expected, contours, -1, 255, cv::FILLED);
        cv::Mat mine = m.clone();
        regions::fillHoles(mine, stack);
        QCOMPARE(cv::countNonZero(mine != expected), 0);
    }
}

void TestRegions::componentsAreOpenCvs() {
    std::mt19937 rng(2);
    regions::RunScratch stack;
    std::vector<regions::Component> comps;
    cv::Mat buffer, labels;
    for (int t = 0; t < 200; ++t) {
        const cv::Mat m = randomMask(rng, 0);
        cv::Mat cvLabels, stats, centroids;
        const int cvCount = cv::connectedComponentsWithStats(m, cvLabels, stats, centroids, 8) - 1;
        const int n = regions::labelComponents(m, buffer, labels, comps, stack);
        QCOMPARE(n, cvCount);
        QCOMPARE(int(comps.size()), n);
        // The same partition: each of ours is exactly one of OpenCV's, with its area and box.
        std::vector<int> match(n + 1, -1);
        for (int y = 0; y < m.rows; ++y)
            for (int x = 0; x < m.cols; ++x) {
                const int a = labels.at<int>(y, x), b = cvLabels.at<int>(y, x);
                QCOMPARE(a == 0, b == 0);
                if (a == 0)
                    continue;
                if (match[a] < 0)
                    match[a] = b;
                QCOMPARE(match[a], b);
            }
        for (const regions::Component& c : comps) {
            const int b = match[c.label];
            QCOMPARE(c.area, stats.at<int>(b, cv::CC_STAT_AREA));
            QCOMPARE(c.box,
                     cv::Rect(stats.at<int>(b, cv::CC_STAT_LEFT), stats.at<int>(b, cv::CC_STAT_TOP),
                              stats.at<int>(b, cv::CC_STAT_WIDTH),
                              stats.at<int>(b, cv::CC_STAT_HEIGHT)));
            QCOMPARE(labels.at<int>(c.first), c.label);
        }
    }
}

void TestRegions::outerBoundaryIsFindContoursChain() {
    std::mt19937 rng(3);
    std::vector<cv::Point> chain;
    regions::RunScratch stack;
    std::vector<regions::Component> comps;
    cv::Mat buffer, labels;
    int checked = 0;
    for (int t = 0; t < 200; ++t) {
        const cv::Mat m = randomMask(rng, t % 3 ? 1 : 0);
        regions::labelComponents(m, buffer, labels, comps, stack);
        for (const regions::Component& c : comps) {
            const cv::Mat one = labels == c.label;
            std::vector<std::vector<cv::Point>> contours;
            cv::findContours(one, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
            QCOMPARE(int(contours.size()), 1);
            regions::traceOuterBoundary(labels, c.label, c.first, chain);
            QCOMPARE(chain.size(), contours[0].size());
            QCOMPARE(sorted(chain), sorted(contours[0]));
            QCOMPARE(std::abs(cv::contourArea(chain)), std::abs(cv::contourArea(contours[0])));
            ++checked;
        }
    }
    QVERIFY(checked > 500);
}

void TestRegions::convexHullIsOpenCvs() {
    std::mt19937 rng(4);
    std::uniform_int_distribution<int> coord(-50, 50), count(1, 60);
    std::vector<cv::Point> scratch, hull;
    for (int t = 0; t < 500; ++t) {
        std::vector<cv::Point> pts(count(rng));
        for (auto& p : pts)
            p = {coord(rng), coord(rng)};
        if (t % 5 == 0) // collinear runs, as on a pixel outline
            for (int i = 0; i < 10; ++i)
                pts.emplace_back(i, 2 * i);
        std::vector<cv::Point> expected;
        cv::convexHull(pts, expected);
        regions::convexHull(pts, scratch, hull);
        QCOMPARE(cv::contourArea(hull), cv::contourArea(expected));
        // Every vertex of ours is one of the input's and a vertex of OpenCV's hull or on its edge.
        for (const cv::Point& p : hull) {
            QVERIFY(std::find(pts.begin(), pts.end(), p) != pts.end());
            if (expected.size() >= 3)
                QVERIFY(cv::pointPolygonTest(expected, p, false) == 0);
        }
    }
}

void TestRegions::distanceTransformIsExact() {
    std::mt19937 rng(5);
    regions::DistanceScratch scratch;
    cv::Mat buffer, dist;
    for (int t = 0; t < 100; ++t) {
        const cv::Mat m = randomMask(rng, 1);
        cv::Mat expected;
        cv::distanceTransform(m, expected, cv::DIST_L2, cv::DIST_MASK_PRECISE);
        regions::distanceTransform(m, buffer, dist, scratch);
        double worst = 0;
        cv::minMaxLoc(cv::abs(dist - expected), nullptr, &worst);
        QVERIFY2(worst < 1e-4, qPrintable(QString::number(worst)));
    }
}

void TestRegions::ellipseFitIsFitzgibbons() {
    std::mt19937 rng(6);
    std::normal_distribution<float> noise(0, 0.3f);
    std::uniform_real_distribution<double> u(0, 1);
    for (int t = 0; t < 200; ++t) {
        const double cx = 50 + 400 * u(rng), cy = 50 + 300 * u(rng), a = 10 + 150 * u(rng),
                     b = a * (0.6 + 0.4 * u(rng)), angle = CV_PI * u(rng);
        const bool noisy = t % 2;
        std::vector<cv::Point2f> pts;
        for (int i = 0; i < 150; ++i) {
            const double s = 2 * CV_PI * i / 150;
            const double x = a * std::cos(s), y = b * std::sin(s);
            pts.emplace_back(
                float(cx + std::cos(angle) * x - std::sin(angle) * y) + (noisy ? noise(rng) : 0),
                float(cy + std::sin(angle) * x + std::cos(angle) * y) + (noisy ? noise(rng) : 0));
        }
        const regions::Ellipse e = regions::fitEllipseDirect(pts);
        QVERIFY(e.valid);
        if (!noisy) {
            // Points on an ellipse (to float rounding, 1e-5 px here): that ellipse.
            QVERIFY(std::hypot(e.cx - cx, e.cy - cy) < 1e-4);
            QVERIFY(std::abs(e.a - a) < 1e-4 && std::abs(e.b - b) < 1e-4);
            if (b / a < 0.97)
                QVERIFY(std::abs(std::remainder(e.angleRad - angle, CV_PI)) < 1e-5);
            continue;
        }
        // With noise, against OpenCV's implementation of the same criterion: ours meets it at
        // least as well (OpenCV's answer has the higher cost wherever the two differ), and the
        // two ellipses differ by hundredths of a pixel at most.
        const cv::RotatedRect r = cv::fitEllipseDirect(pts);
        const double ours = algebraicCost(pts, e.cx, e.cy, e.a, e.b, e.angleRad);
        const double theirs = algebraicCost(pts, r.center.x, r.center.y, 0.5 * r.size.width,
                                            0.5 * r.size.height, r.angle * CV_PI / 180);
        QVERIFY2(ours <= theirs * (1 + 1e-9), qPrintable(QString("%1 > %2").arg(ours).arg(theirs)));
        QVERIFY2(std::hypot(e.cx - r.center.x, e.cy - r.center.y) < 0.05,
                 qPrintable(QString("t %1: %2 %3 vs %4 %5")
                                .arg(t)
                                .arg(e.cx)
                                .arg(e.cy)
                                .arg(r.center.x)
                                .arg(r.center.y)));
        const double rMajor = 0.5 * std::max(r.size.width, r.size.height),
                     rMinor = 0.5 * std::min(r.size.width, r.size.height);
        QVERIFY2(std::abs(e.a - rMajor) < 0.05 && std::abs(e.b - rMinor) < 0.05,
                 qPrintable(QString("%1 %2 vs %3 %4").arg(e.a).arg(e.b).arg(rMajor).arg(rMinor)));
        const double cvMajor = (r.angle + (r.size.width >= r.size.height ? 0 : 90)) * CV_PI / 180;
        if (b / a < 0.97)
            QVERIFY(std::abs(std::remainder(e.angleRad - cvMajor, CV_PI)) < 5e-3);
    }
    QVERIFY(!regions::fitEllipseDirect({{0, 0}, {1, 1}, {2, 2}}).valid);
    std::vector<cv::Point2f> line;
    for (int i = 0; i < 20; ++i)
        line.emplace_back(float(i), float(2 * i));
    QVERIFY(!regions::fitEllipseDirect(line).valid);
}

void TestRegions::viewsReuseTheirBuffer() {
    cv::Mat buffer, view;
    regions::viewOf(buffer, view, {100, 80}, CV_8U);
    QCOMPARE(view.size(), cv::Size(100, 80));
    const uchar* data = buffer.data;
    regions::viewOf(buffer, view, {90, 70}, CV_8U); // smaller: the same memory
    QCOMPARE(view.size(), cv::Size(90, 70));
    QCOMPARE(buffer.data, data);
    QVERIFY(view.data == data);
    regions::viewOf(buffer, view, {120, 90}, CV_8U); // within the headroom: no growth
    QCOMPARE(buffer.data, data);
    regions::viewOf(buffer, view, {200, 90}, CV_8U); // beyond: grows, with headroom
    QVERIFY(buffer.cols >= 250 && buffer.rows >= 101);
    QCOMPARE(view.size(), cv::Size(200, 90));
    regions::viewOf(buffer, view, {40, 40}, CV_32S); // another type: a buffer of that type
    QCOMPARE(buffer.type(), CV_32S);
    QCOMPARE(view.size(), cv::Size(40, 40));
}

void TestRegions::otsuAndEqualizationAreOpenCvs() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    int sameLevel = 0, sameTable = 0;
    const int trials = 300;
    for (int t = 0; t < trials; ++t) {
        // Two or three classes of grey levels with noise, as fruit and table in the chroma.
        cv::Mat image(60 + int(u(rng) * 100), 60 + int(u(rng) * 100), CV_8U);
        const double a = 20 + 60 * u(rng), b = 120 + 100 * u(rng), spread = 3 + 20 * u(rng),
                     share = 0.05 + 0.5 * u(rng);
        std::normal_distribution<double> na(a, spread), nb(b, spread);
        for (int y = 0; y < image.rows; ++y)
            for (int x = 0; x < image.cols; ++x)
                image.at<uchar>(y, x) =
                    cv::saturate_cast<uchar>(u(rng) < share ? nb(rng) : na(rng));
        std::array<double, 256> h{};
        for (int y = 0; y < image.rows; ++y)
            for (int x = 0; x < image.cols; ++x)
                h[image.at<uchar>(y, x)] += 1;
        cv::Mat ignored;
        const double expected =
            cv::threshold(image, ignored, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
        const int level = regions::otsuLevel(h);
        // The same criterion in another order of operations: a near-tie may go to a neighbour.
        QVERIFY2(std::abs(level - expected) <= 1,
                 qPrintable(QString("%1 vs %2").arg(level).arg(expected)));
        sameLevel += level == int(expected);
        cv::Mat eq;
        cv::equalizeHist(image, eq);
        const auto table = regions::equalizationTable(h);
        bool same = true;
        for (int y = 0; y < image.rows; ++y)
            for (int x = 0; x < image.cols; ++x) {
                const int d = int(table[image.at<uchar>(y, x)]) - int(eq.at<uchar>(y, x));
                QVERIFY(std::abs(d) <= 1); // rounding at a half
                same = same && d == 0;
            }
        sameTable += same;
    }
    qInfo("Otsu's level equal to OpenCV's in %d of %d images, equalisation in %d", sameLevel,
          trials, sameTable);
    QVERIFY(sameLevel >= trials * 99 / 100);
    QVERIFY(sameTable >= trials * 9 / 10);
    // Degenerate histograms: empty and of one value.
    QCOMPARE(regions::otsuLevel({}), 0);
    std::array<double, 256> one{};
    one[77] = 100;
    QCOMPARE(regions::otsuLevel(one), 0);
    QCOMPARE(int(regions::equalizationTable(one)[77]), 77);
}

void TestRegions::workerPoolRunsEveryIndexOnce() {
    for (int threads : {1, 2, 4}) {
        WorkerPool pool(threads);
        QCOMPARE(pool.threads(), threads);
        for (int round = 0; round < 200; ++round) {
            const int count = round % 37;
            std::vector<std::atomic<int>> hits(std::size_t(count) + 1);
            std::vector<std::vector<int>> byThread(static_cast<std::size_t>(threads));
            std::atomic<bool> badThread{false};
            auto body = [&](int i, int thread) {
                if (thread < 0 || thread >= threads) {
                    badThread = true;
                    return;
                }
                hits[std::size_t(i)].fetch_add(1);
                byThread[std::size_t(thread)].push_back(i);
            };
            pool.runPerThread(count, body);
            QVERIFY(!badThread);
            for (int i = 0; i < count; ++i)
                QCOMPARE(hits[std::size_t(i)].load(), 1);
            for (const auto& seq : byThread)
                QVERIFY(std::is_sorted(seq.begin(), seq.end()));
        }
        // A body that throws: the exception reaches the caller, after which the pool still works.
        auto thrower = [](int i) {
            if (i == 5)
                throw std::runtime_error("index 5");
        };
        bool caught = false;
        try {
            pool.run(40, thrower);
        } catch (const std::runtime_error& e) {
            caught = std::string(e.what()) == "index 5";
        }
        QVERIFY(caught);
        std::atomic<int> sum{0};
        auto add = [&](int i) { sum += i; };
        pool.run(10, add);
        QCOMPARE(sum.load(), 45);
    }
}

void TestRegions::medianIsOpenCvs() {
    std::mt19937 rng(8);
    std::uniform_int_distribution<int> size(1, 90), value(0, 255);
    for (int t = 0; t < 300; ++t) {
        cv::Mat image(size(rng), size(rng), CV_8U);
        for (int y = 0; y < image.rows; ++y)
            for (int x = 0; x < image.cols; ++x)
                image.at<uchar>(y, x) = uchar(t % 3 ? value(rng) : (value(rng) > 128 ? 255 : 0));
        cv::Mat expected, mine(image.size(), CV_8U);
        cv::medianBlur(image, expected, 3);
        // In two row ranges, as the pool runs it.
        std::vector<uchar> scratch;
        regions::median3x3(image, mine, 0, image.rows / 2, scratch);
        regions::median3x3(image, mine, image.rows / 2, image.rows, scratch);
        QCOMPARE(cv::countNonZero(mine != expected), 0);
    }
}

QTEST_GUILESS_MAIN(TestRegions)
#include "tst_regions.moc"
