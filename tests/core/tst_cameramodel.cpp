// Camera model: agreement with OpenCV's projection, round trips over the whole image, the geometry
// of eq. (13)-(18), eq. (17), scaling, and the cases where a ray has no answer.
#include "core/Angles.h"
#include "core/CameraModel.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <QtTest>

#include <random>

using namespace sorter;

namespace {

CameraModel tiltedCamera() {
    CameraModel c = CameraModel::paper(650);
    // Tilted 12 deg about x and 7 deg about y, looking at a point off the table origin.
    const Eigen::Matrix3d tilt = (Eigen::AngleAxisd(degToRad(12), Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(degToRad(-7), Eigen::Vector3d::UnitY()))
                                     .toRotationMatrix();
    Eigen::Isometry3d T = c.T_cam_table;
    T.linear() = tilt * T.linear();
    T.translation() = Eigen::Vector3d(25, -40, 660);
    c.T_cam_table = T;
    return c;
}

double roundTripMaxErrorMm(const CameraModel& cam, double heightMm, int& points) {
    double worst = 0;
    points = 0;
    // Every 20 px over the whole image, edges included.
    for (int v = 0; v <= cam.imageHeight; v += cam.imageHeight / 150) {
        for (int u = 0; u <= cam.imageWidth; u += cam.imageWidth / 200) {
            const double uu = std::min<double>(u, cam.imageWidth - 1),
                         vv = std::min<double>(v, cam.imageHeight - 1);
            const auto p = cam.pixelToTable(uu, vv, heightMm);
            if (!p)
                return INFINITY;
            // The acceptance direction: table point -> pixel -> table point.
            const auto px = cam.tableToPixel(*p);
            if (!px)
                return INFINITY;
            const auto back = cam.pixelToTable(px->x(), px->y(), heightMm);
            if (!back)
                return INFINITY;
            worst = std::max(worst, (*back - *p).norm());
            ++points;
        }
    }
    return worst;
}

} // namespace

class TestCameraModel : public QObject {
    Q_OBJECT
  private slots:
    void projectionMatchesOpenCv();
    void roundTripOverWholeImage();
    void undistortionInvertsDistortion();
    void principalPointLooksAtTableOrigin();
    void pinholeGeometryOfEquation18();
    void imageAxesFollowTheTable();
    void sensorCoordinatesOfEquation17();
    void scaledCameraSeesTheSameScene();
    void raysThatMissThePlaneHaveNoAnswer();
    void validationRejectsBrokenModels();
};

void TestCameraModel::projectionMatchesOpenCv() {
    for (const CameraModel& cam : {CameraModel::paper(), tiltedCamera()}) {
        std::mt19937_64 rng(5);
        std::uniform_real_distribution<double> xy(-420, 420), z(0, 80);
        std::vector<cv::Point3d> pts;
        for (int i = 0; i < 2000; ++i)
            pts.emplace_back(xy(rng), xy(rng), z(rng));
        cv::Mat K(3, 3, CV_64F), dist(1, 5, CV_64F), R(3, 3, CV_64F), rvec, tvec(3, 1, CV_64F);
        const Eigen::Matrix3d Ke = cam.cameraMatrix();
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) {
                K.at<double>(r, c) = Ke(r, c);
                R.at<double>(r, c) = cam.T_cam_table.linear()(r, c);
            }
            tvec.at<double>(r) = cam.T_cam_table.translation()[r];
        }
        for (int i = 0; i < 5; ++i)
            dist.at<double>(i) = cam.distortion[i];
        cv::Rodrigues(R, rvec);
        std::vector<cv::Point2d> expected;
        cv::projectPoints(pts, rvec, tvec, K, dist, expected);
        double worst = 0;
        for (size_t i = 0; i < pts.size(); ++i) {
            const auto px = cam.tableToPixel({pts[i].x, pts[i].y, pts[i].z});
            QVERIFY(px);
            worst = std::max(worst, std::hypot(px->x() - expected[i].x, px->y() - expected[i].y));
        }
        // Rodrigues' round trip of R costs ~1e-15 rad, i.e. ~1e-11 px at f = 3100 px.
        QVERIFY2(worst < 1e-8, qPrintable(QString::number(worst)));
    }
}

void TestCameraModel::roundTripOverWholeImage() {
    for (const CameraModel& cam :
         {CameraModel::paper(), tiltedCamera(), CameraModel::paper().scaledTo(1000, 750)}) {
        for (double h : {0.0, 35.0}) {
            int n = 0;
            const double worst = roundTripMaxErrorMm(cam, h, n);
            qInfo("%d x %d, height %.0f mm: %d points, max error %.3g mm", cam.imageWidth,
                  cam.imageHeight, h, n, worst);
            QVERIFY(n > 30000);
            QVERIFY2(worst < 1e-6, qPrintable(QString::number(worst)));
        }
    }
}

void TestCameraModel::undistortionInvertsDistortion() {
    CameraModel cam = CameraModel::paper();
    cam.skew = 2.5; // the model carries skew even though the paper's alpha is 0
    cam.distortion = {-0.05, 0.02, 0.003, -0.002, 0.001};
    double worst = 0;
    for (int v = 0; v < cam.imageHeight; v += 25)
        for (int u = 0; u < cam.imageWidth; u += 25) {
            const auto n = cam.pixelToNormalized({double(u), double(v)});
            QVERIFY(n);
            worst = std::max(worst, (cam.normalizedToPixel(*n) - Eigen::Vector2d(u, v)).norm());
        }
    // Newton converges to rounding: pixels ~4000 carry ~1e-12 px.
    QVERIFY2(worst < 1e-9, qPrintable(QString::number(worst)));
}

void TestCameraModel::principalPointLooksAtTableOrigin() {
    const CameraModel cam = CameraModel::paper();
    const auto p = cam.pixelToTable(cam.cx, cam.cy, 0);
    QVERIFY(p);
    QVERIFY(p->norm() < 1e-12);
    const auto q = cam.pixelToTable(cam.cx, cam.cy, 40);
    QVERIFY(q && (*q - Eigen::Vector3d(0, 0, 40)).norm() < 1e-12);
    QCOMPARE(cam.heightAboveTableMm(), CameraModel::kDefaultHeightMm);
}

void TestCameraModel::pinholeGeometryOfEquation18() {
    CameraModel cam = CameraModel::paper(700);
    cam.distortion = {};
    // A pixel 0.1 focal lengths right of the principal point sees x = 0.1 * (depth to the plane):
    // lambda = f / (f + Z) of eq. (18) in the paper's terms.
    for (double h : {0.0, 20.0, 55.0}) {
        const auto p = cam.pixelToTable(cam.cx + 0.1 * cam.fx, cam.cy, h);
        QVERIFY(p);
        QVERIFY(std::abs(p->x() - 0.1 * (700 - h)) < 1e-10);
        QVERIFY(std::abs(p->y()) < 1e-10);
    }
}

void TestCameraModel::imageAxesFollowTheTable() {
    // Right in the image is +x on the table, up in the image is +y (z up, as the robot base).
    const CameraModel cam = CameraModel::paper();
    const auto right = cam.pixelToTable(cam.cx + 500, cam.cy, 0);
    const auto down = cam.pixelToTable(cam.cx, cam.cy + 500, 0);
    QVERIFY(right && down);
    QVERIFY(right->x() > 100 && std::abs(right->y()) < 1);
    QVERIFY(down->y() < -100 && std::abs(down->x()) < 1);
}

void TestCameraModel::sensorCoordinatesOfEquation17() {
    const CameraModel cam = CameraModel::paper();
    const Eigen::Vector2d s = cam.pixelToSensorMm(cam.cx + 100, cam.cy - 50);
    QVERIFY(std::abs(s.x() - 0.112) < 1e-12);
    QVERIFY(std::abs(s.y() + 0.056) < 1e-12);
}

void TestCameraModel::scaledCameraSeesTheSameScene() {
    const CameraModel full = CameraModel::paper();
    const CameraModel small = full.scaledTo(1000, 750);
    QCOMPARE(small.imageWidth, 1000);
    QVERIFY(std::abs(small.pixelPitchXMm - 4 * full.pixelPitchXMm) < 1e-15);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> xy(-400, 400);
    for (int i = 0; i < 1000; ++i) {
        const Eigen::Vector3d p(xy(rng), 0.7 * xy(rng), 30);
        const auto a = full.tableToPixel(p), b = small.tableToPixel(p);
        QVERIFY(a && b);
        QVERIFY(((a->array() + 0.5) / 4 - 0.5 - b->array()).abs().maxCoeff() < 1e-9);
    }
    // The convention is OpenCV's: a dot drawn at full resolution and reduced with cv::resize lands
    // where the scaled model says. The dot is a disc sampled 8 x 8 per pixel; its reduced centroid
    // is compared with the scaled position.
    cv::Mat big(3000, 4000, CV_32F, cv::Scalar(0));
    const Eigen::Vector2d dot(1234.37, 987.81);
    for (int v = int(dot.y()) - 20; v <= int(dot.y()) + 20; ++v)
        for (int u = int(dot.x()) - 20; u <= int(dot.x()) + 20; ++u) {
            int inside = 0;
            for (int sy = 0; sy < 8; ++sy)
                for (int sx = 0; sx < 8; ++sx)
                    inside += std::hypot(u - 0.5 + (sx + 0.5) / 8 - dot.x(),
                                         v - 0.5 + (sy + 0.5) / 8 - dot.y()) < 15;
            big.at<float>(v, u) = inside / 64.0f;
        }
    cv::Mat reduced;
    cv::resize(big, reduced, cv::Size(1000, 750), 0, 0, cv::INTER_AREA);
    const cv::Moments m = cv::moments(reduced);
    const Eigen::Vector2d measured(m.m10 / m.m00, m.m01 / m.m00),
        expected = (dot.array() + 0.5) / 4 - 0.5;
    QVERIFY2((measured - expected).norm() < 0.01,
             qPrintable(QString::number((measured - expected).norm())));
}

void TestCameraModel::raysThatMissThePlaneHaveNoAnswer() {
    const CameraModel cam = CameraModel::paper(700);
    QVERIFY(!cam.pixelToTable(100, 100, 800)); // plane above the camera
    QVERIFY(!cam.pixelToTable(100, 100, 700)); // plane through the optical centre
    QVERIFY(!cam.pixelToTable(std::numeric_limits<double>::quiet_NaN(), 0, 0));
    QVERIFY(!cam.tableToPixel({0, 0, 900})); // behind the camera
    CameraModel sideways = cam;
    sideways.T_cam_table.linear() =
        Eigen::AngleAxisd(degToRad(90), Eigen::Vector3d::UnitX()).toRotationMatrix() *
        cam.T_cam_table.linear();
    QVERIFY(
        !sideways.pixelToTable(sideways.cx, sideways.cy, 0)); // optical axis parallel to the table
    CameraModel folding = cam;
    folding.distortion = {-0.9, 0, 0, 0, 0}; // strong barrel: folds over inside the image
    QVERIFY(!folding.pixelToNormalized({0, 0}));
}

void TestCameraModel::validationRejectsBrokenModels() {
    QVERIFY(CameraModel::paper().validate().empty());
    CameraModel c = CameraModel::paper();
    c.fx = -1;
    QVERIFY(!c.validate().empty());
    c = CameraModel::paper();
    c.T_cam_table.translation().z() = -100; // table above the camera
    QVERIFY(!c.validate().empty());
    c = CameraModel::paper();
    c.distortion[1] = std::numeric_limits<double>::quiet_NaN();
    QVERIFY(!c.validate().empty());
}

QTEST_GUILESS_MAIN(TestCameraModel)
#include "tst_cameramodel.moc"
