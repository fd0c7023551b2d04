// Frame sources: image folders in order and looped, video files to their end and reopened, cameras
// that are not there, and the synthetic camera with a scene that changes.
#include "io/CameraControls.h"
#include "io/CameraService.h"
#include "io/FrameSource.h"
#include "io/ImageFile.h"
#include "io/InputFile.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <linux/videodev2.h>

#include <map>
#include <sys/stat.h>

#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

using namespace sorter;

namespace {

// A frame whose top-left pixel encodes its index: which file a frame came from is then visible.
cv::Mat numbered(int index) {
    cv::Mat m(120, 160, CV_8UC3, cv::Scalar(40, 80, 120));
    m.at<cv::Vec3b>(0, 0) = cv::Vec3b(uchar(index), uchar(index), uchar(index));
    return m;
}

// What a UVC webcam does with its controls, as far as the lock is concerned: while an automatic
// mode is on it moves its value by itself and refuses writes to it (EBUSY); values are clamped
// to range by refusal (ERANGE). No camera is attached in CI, so the device's side is modelled
// here; the real node's ioctls are checked against /dev/null below.
class ModelCamera final : public ControlDevice {
  public:
    struct Control {
        ControlInfo info;
        int value = 0;
    };
    std::map<std::uint32_t, Control> controls;
    std::uint32_t refuseWrites = 0; // a control whose writes fail (EACCES)
    int reads = 0;

    ModelCamera(bool exposure = true, bool gain = true, bool whiteBalance = true) {
        if (exposure) {
            controls[V4L2_CID_EXPOSURE_AUTO] = {{0, 3, 1, 3}, 3}; // aperture priority
            controls[V4L2_CID_EXPOSURE_ABSOLUTE] = {{3, 2047, 1, 250}, 156};
        }
        if (gain) {
            controls[V4L2_CID_AUTOGAIN] = {{0, 1, 1, 1}, 1};
            controls[V4L2_CID_GAIN] = {{0, 255, 1, 64}, 90};
        }
        if (whiteBalance) {
            controls[V4L2_CID_AUTO_WHITE_BALANCE] = {{0, 1, 1, 1}, 1};
            controls[V4L2_CID_WHITE_BALANCE_TEMPERATURE] = {{2800, 6500, 10, 4600}, 5120};
        }
    }
    bool automatic(std::uint32_t valueId) const {
        auto on = [&](std::uint32_t id, int manual) {
            auto it = controls.find(id);
            return it != controls.end() && it->second.value != manual;
        };
        return (valueId == V4L2_CID_EXPOSURE_ABSOLUTE && on(V4L2_CID_EXPOSURE_AUTO, 1)) ||
               (valueId == V4L2_CID_GAIN && on(V4L2_CID_AUTOGAIN, 0)) ||
               (valueId == V4L2_CID_WHITE_BALANCE_TEMPERATURE &&
                on(V4L2_CID_AUTO_WHITE_BALANCE, 0));
    }
    std::optional<ControlInfo> query(std::uint32_t id) override {
        auto it = controls.find(id);
        return it == controls.end() ? std::nullopt : std::optional(it->second.info);
    }
    std::optional<int> get(std::uint32_t id, std::string& error) override {
        auto it = controls.find(id);
        if (it == controls.end()) {
            error = "Invalid argument";
            return std::nullopt;
        }
        ++reads;
        if (automatic(id)) // the automatic mode keeps adjusting
            it->second.value = std::min(it->second.info.maximum, it->second.value + 1);
        return it->second.value;
    }
    bool set(std::uint32_t id, int value, std::string& error) override {
        auto it = controls.find(id);
        if (it == controls.end() || id == refuseWrites) {
            error = it == controls.end() ? "Invalid argument" : "Permission denied";
            return false;
        }
        if (automatic(id)) {
            error = "Device or resource busy";
            return false;
        }
        if (value < it->second.info.minimum || value > it->second.info.maximum) {
            error = "Numerical result out of range";
            return false;
        }
        it->second.value = value - (value - it->second.info.minimum) % it->second.info.step;
        return true;
    }
    int value(std::uint32_t id) const { return controls.at(id).value; }
};

bool mentions(const std::vector<std::string>& lines, const std::string& word) {
    for (const std::string& l : lines)
        if (l.find(word) != std::string::npos)
            return true;
    return false;
}

} // namespace

class TestFrameSources : public QObject {
    Q_OBJECT
  private slots:
    void imageFolderPlaysInNameOrderAndLoops();
    void imageFolderSkipsUnreadableFilesAndSaysWhich();
    void imageFolderThatIsEmptyOrMissingFails();
    void videoFilePlaysToItsEndAndReopens();
    void missingVideoAndCameraFailWithAMessage();
    void syntheticCameraFollowsItsScene();
    void lockKeepsWhatTheAutomaticModesFound();
    void lockSetsGivenValuesAndSaysWhenOutOfRange();
    void lockWarnsForWhatTheCameraCannotLock();
    void noLockLeavesTheCameraAutomatic();
    void aNodeThatIsNotV4l2IsReportedNotLocked();
    void imagesAreReadOnlyFromRegularCompleteFilesOfSaneSize();
    void aVideoThatIsNoFileIsRefusedWithoutProbingCameras();
    void cameraServiceSharesOneDeviceAndSortingHasItAlone();
};

void TestFrameSources::imageFolderPlaysInNameOrderAndLoops() {
    QTemporaryDir dir;
    for (int i : {2, 0, 1}) // written out of order
        QCOMPARE(writeImageAtomically(dir.filePath(QStringLiteral("f%1.png").arg(i)).toStdString(),
                                      numbered(i)),
                 std::string());
    QFile(dir.filePath("notes.txt")).open(QIODevice::WriteOnly);
    ImageFolderSource src(dir.path().toStdString());
    QVERIFY(src.open());
    QCOMPARE(src.files().size(), size_t(3));
    Frame f;
    for (int k = 0; k < 7; ++k) {
        QVERIFY(src.read(f));
        QCOMPARE(int(f.bgr.at<cv::Vec3b>(0, 0)[0]), k % 3);
        QCOMPARE(f.sequence, std::int64_t(k));
    }
    ImageFolderSource once(dir.path().toStdString(), false);
    QVERIFY(once.open());
    for (int k = 0; k < 3; ++k)
        QVERIFY(once.read(f));
    QVERIFY(!once.read(f));
    QCOMPARE(once.state(), SourceState::EndOfStream);
}

void TestFrameSources::imageFolderSkipsUnreadableFilesAndSaysWhich() {
    QTemporaryDir dir;
    QCOMPARE(writeImageAtomically(dir.filePath("a.png").toStdString(), numbered(7)), std::string());
    QFile bad(dir.filePath("b.png"));
    QVERIFY(bad.open(QIODevice::WriteOnly));
    bad.write("this is not a PNG");
    bad.close();
    ImageFolderSource src(dir.path().toStdString());
    QVERIFY(src.open());
    Frame f;
    QVERIFY(src.read(f)); // a.png
    QVERIFY(src.read(f)); // b.png is skipped: a.png again
    QCOMPARE(int(f.bgr.at<cv::Vec3b>(0, 0)[0]), 7);
    QVERIFY(QString::fromStdString(src.lastSkipped()).contains(QLatin1String("b.png")));
    // Only unreadable files left: a failure that names the last one.
    QVERIFY(QFile::remove(dir.filePath("a.png")));
    QVERIFY(src.open());
    QVERIFY(!src.read(f));
    QCOMPARE(src.state(), SourceState::Failed);
    QVERIFY(QString::fromStdString(src.message()).contains(QLatin1String("b.png")));
}

void TestFrameSources::imageFolderThatIsEmptyOrMissingFails() {
    QTemporaryDir dir;
    ImageFolderSource empty(dir.path().toStdString());
    QVERIFY(!empty.open());
    QCOMPARE(empty.state(), SourceState::Failed);
    QVERIFY(QString::fromStdString(empty.message()).contains(QLatin1String("no images")));
    ImageFolderSource missing("/nonexistent/folder");
    QVERIFY(!missing.open());
    QVERIFY(QString::fromStdString(missing.message()).contains(QLatin1String("not a folder")));
}

void TestFrameSources::videoFilePlaysToItsEndAndReopens() {
    QTemporaryDir dir;
    const std::string path = dir.filePath("clip.avi").toStdString();
    {
        // OpenCV's own Motion-JPEG writer: no codec library needed.
        cv::VideoWriter writer(path, cv::CAP_OPENCV_MJPEG,
                               cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0,
                               cv::Size(160, 120));
        QVERIFY(writer.isOpened());
        for (int i = 0; i < 5; ++i) {
            cv::Mat m = numbered(0);
            cv::circle(m, cv::Point(20 + 25 * i, 60), 10, cv::Scalar(0, 0, 255), cv::FILLED);
            writer.write(m);
        }
    }
    VideoCaptureSource src(path);
    QVERIFY2(src.open(), src.message().c_str());
    Frame f;
    int n = 0;
    double last = -1;
    while (src.read(f)) {
        QCOMPARE(f.bgr.size(), cv::Size(160, 120));
        QCOMPARE(f.bgr.type(), CV_8UC3);
        QVERIFY(f.timestampMs >= last);
        last = f.timestampMs;
        ++n;
    }
    QCOMPARE(n, 5);
    QCOMPARE(src.state(), SourceState::EndOfStream);
    QVERIFY(src.open()); // reopening starts again
    QVERIFY(src.read(f));
    QCOMPARE(f.sequence, std::int64_t(0));
}

void TestFrameSources::missingVideoAndCameraFailWithAMessage() {
    VideoCaptureSource video("/nonexistent/clip.avi");
    QVERIFY(!video.open());
    QCOMPARE(video.state(), SourceState::Failed);
    QVERIFY(
        QString::fromStdString(video.message()).contains(QLatin1String("cannot open the video")));
    VideoCaptureSource camera("/dev/video97");
    QVERIFY(camera.isDevice());
    QVERIFY(!camera.open());
    QVERIFY(
        QString::fromStdString(camera.message()).contains(QLatin1String("cannot open the camera")));
    Frame f;
    QVERIFY(!camera.read(f));
}

void TestFrameSources::syntheticCameraFollowsItsScene() {
    const CameraModel cam = CameraModel::paper().scaledTo(640, 480);
    SceneSpec spec;
    spec.seed = 3;
    spec.fruits = 4;
    SyntheticCameraSource src(cam, generateScene(spec, cam));
    QVERIFY(src.open());
    Frame a, b;
    QVERIFY(src.read(a));
    QCOMPARE(a.bgr.size(), cv::Size(640, 480));
    QCOMPARE(src.truth().size(), size_t(4));
    // The cell takes a fruit away: the next frame shows one fruit fewer.
    QVERIFY(src.scene().remove(src.scene().fruits.front().id));
    QVERIFY(src.read(b));
    QCOMPARE(src.truth().size(), size_t(3));
    QCOMPARE(b.sequence, std::int64_t(1));
    QVERIFY(b.timestampMs >= a.timestampMs);
    // A new batch arrives where there is room.
    QCOMPARE(addRandomFruit(src.scene(), spec, cam, 2), 2);
    QVERIFY(src.read(b));
    QCOMPARE(src.truth().size(), size_t(5));
}

void TestFrameSources::lockKeepsWhatTheAutomaticModesFound() {
    ModelCamera cam;
    const int exposureBefore = cam.value(V4L2_CID_EXPOSURE_ABSOLUTE);
    const CameraControlReport r = applyCameraControls(cam, CameraControlSettings{});
    QVERIFY2(r.warnings.empty(), r.summary().c_str());
    QCOMPARE(r.locked.size(), std::size_t(3));
    QCOMPARE(cam.value(V4L2_CID_EXPOSURE_AUTO), int(V4L2_EXPOSURE_MANUAL));
    QCOMPARE(cam.value(V4L2_CID_AUTOGAIN), 0);
    QCOMPARE(cam.value(V4L2_CID_AUTO_WHITE_BALANCE), 0);
    // The value the automatic mode had reached when the lock was taken (it moves by one a read
    // while automatic), and it no longer moves.
    const int locked = cam.value(V4L2_CID_EXPOSURE_ABSOLUTE);
    QCOMPARE(locked, exposureBefore + 1);
    std::string error;
    QCOMPARE(cam.get(V4L2_CID_EXPOSURE_ABSOLUTE, error).value(), locked);
    QCOMPARE(cam.get(V4L2_CID_EXPOSURE_ABSOLUTE, error).value(), locked);
    QVERIFY(mentions(r.locked, "exposure " + std::to_string(locked) + " x 100 us"));
    QVERIFY(mentions(r.locked, "as the automatic mode found it"));
    QVERIFY(r.summary().rfind("locked: ", 0) == 0);
}

void TestFrameSources::lockSetsGivenValuesAndSaysWhenOutOfRange() {
    ModelCamera cam;
    CameraControlSettings s;
    s.exposure = 99999; // beyond 2047
    s.gain = 40;
    s.whiteBalanceK = 4005; // the camera's step is 10 K
    const CameraControlReport r = applyCameraControls(cam, s);
    QCOMPARE(cam.value(V4L2_CID_EXPOSURE_ABSOLUTE), 2047);
    QCOMPARE(cam.value(V4L2_CID_GAIN), 40);
    QCOMPARE(cam.value(V4L2_CID_WHITE_BALANCE_TEMPERATURE), 4000);
    QCOMPARE(r.warnings.size(), std::size_t(1));
    QVERIFY2(mentions(r.warnings, "outside the camera's range 3 - 2047; 2047 is used"),
             r.summary().c_str());
    QVERIFY(mentions(r.locked, "gain 40"));
    QVERIFY(mentions(r.locked, "white balance 4000 K"));
}

void TestFrameSources::lockWarnsForWhatTheCameraCannotLock() {
    // A camera without gain or white balance controls, whose automatic exposure cannot be
    // switched off.
    ModelCamera cam(true, false, false);
    cam.refuseWrites = V4L2_CID_EXPOSURE_AUTO;
    const CameraControlReport r = applyCameraControls(cam, CameraControlSettings{});
    QVERIFY(r.locked.empty());
    QCOMPARE(r.warnings.size(), std::size_t(3));
    QVERIFY2(mentions(r.warnings, "automatic exposure could not be switched off (Permission "
                                  "denied)"),
             r.summary().c_str());
    QVERIFY(mentions(r.warnings, "gain: the camera has no such control"));
    QVERIFY(mentions(r.warnings, "white balance: the camera has no such control"));
    QVERIFY(r.summary().find("not locked: ") != std::string::npos);
    QCOMPARE(cam.value(V4L2_CID_EXPOSURE_AUTO), 3); // untouched
}

void TestFrameSources::noLockLeavesTheCameraAutomatic() {
    ModelCamera cam;
    CameraControlSettings s;
    s.lock = false;
    const CameraControlReport r = applyCameraControls(cam, s);
    QVERIFY(r.locked.empty() && r.warnings.empty());
    QCOMPARE(cam.reads, 0);
    QCOMPARE(cam.value(V4L2_CID_EXPOSURE_AUTO), 3);
    QCOMPARE(cam.value(V4L2_CID_AUTOGAIN), 1);
    QCOMPARE(r.summary(), std::string("automatic exposure, gain and white balance"));
}

void TestFrameSources::aNodeThatIsNotV4l2IsReportedNotLocked() {
    QCOMPARE(v4l2DevicePath("2"), std::string("/dev/video2"));
    QCOMPARE(v4l2DevicePath("/dev/video1"), std::string("/dev/video1"));
    // The real ioctls on a node that answers as no V4L2 device does.
    V4l2ControlDevice null("/dev/null");
    QVERIFY2(null.error().find("/dev/null is not a V4L2 device") != std::string::npos,
             null.error().c_str());
    QVERIFY(!null.query(V4L2_CID_EXPOSURE_AUTO));
    const CameraControlReport r = applyCameraControls(null, CameraControlSettings{});
    QCOMPARE(r.warnings.size(), std::size_t(3));
    V4l2ControlDevice missing("/dev/video-none-here");
    QVERIFY2(missing.error().find("No such file") != std::string::npos, missing.error().c_str());
    std::string error;
    QVERIFY(!missing.set(V4L2_CID_GAIN, 1, error));
    QVERIFY(!error.empty());
}

void TestFrameSources::imagesAreReadOnlyFromRegularCompleteFilesOfSaneSize() {
    QTemporaryDir dir;
    auto path = [&](const char* name) {
        return dir.filePath(QString::fromLatin1(name)).toStdString();
    };
    auto refused = [](const std::string& p, const std::string& says) {
        const Result<cv::Mat> r = readColorImage(p);
        if (r.ok())
            return std::string("read: ") + p;
        return r.error().find(says) != std::string::npos ? std::string() : r.error();
    };
    // Not regular files: before, a directory threw out of the reader, /dev/zero grew past 1 GB
    // and a FIFO blocked for ever.
    QCOMPARE(::mkfifo(path("pipe.jpg").c_str(), 0600), 0);
    QCOMPARE(refused(dir.path().toStdString(), "is a directory, not an image"), std::string());
    QCOMPARE(refused("/dev/zero", "is a character device"), std::string());
    QCOMPARE(refused(path("pipe.jpg"), "is a FIFO"), std::string());
    // Truncated: a JPEG cut short decoded to a grey-bottomed frame and "0 fruit"; a PNG too.
    cv::Mat photo(480, 640, CV_8UC3);
    cv::randu(photo, cv::Scalar::all(0), cv::Scalar::all(255));
    for (const char* ext : {".jpg", ".png"}) {
        std::vector<uchar> bytes;
        QVERIFY(cv::imencode(ext, photo, bytes));
        const std::string whole = path("whole") + ext, cut = path("cut") + ext;
        QVERIFY(cv::imwrite(whole, photo));
        QFile f(QString::fromStdString(cut));
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(reinterpret_cast<const char*>(bytes.data()), qint64(bytes.size() * 6 / 10));
        f.close();
        QVERIFY2(readColorImage(whole).ok(), whole.c_str());
        QCOMPARE(refused(cut, "file is truncated (its data stops before the image's end)"),
                 std::string());
    }
    // Huge: the header says 20000 x 20000, refused before any decoding (it took 1.2-1.7 GB and
    // 15 s to be decoded first).
    {
        std::vector<uchar> png;
        QVERIFY(cv::imencode(".png", cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3)), png));
        auto put32 = [&](std::size_t at, std::uint32_t v) {
            for (int k = 0; k < 4; ++k)
                png[at + std::size_t(k)] = uchar(v >> (24 - 8 * k));
        };
        put32(16, 20000); // IHDR width and height (the CRC no longer matches: no decoder reads it)
        put32(20, 20000);
        QFile f(QString::fromStdString(path("huge.png")));
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(reinterpret_cast<const char*>(png.data()), qint64(png.size()));
        f.close();
        QCOMPARE(refused(path("huge.png"), "the image is 20000 x 20000; at most 120 megapixels"),
                 std::string());
        const ImageHeader h = readImageHeader(png);
        QCOMPARE(h.format, std::string("png"));
        QCOMPARE(h.width, 20000);
        QVERIFY(h.complete);
    }
    // Found by fuzzing: a BMP whose width is INT32_MIN read as a negative width. Either side at
    // INT32_MIN counts as the largest, and the image is refused before decoding.
    for (const std::size_t at : {std::size_t(18), std::size_t(22)}) {
        std::vector<uchar> bmp;
        QVERIFY(cv::imencode(".bmp", cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3)), bmp));
        bmp[at] = bmp[at + 1] = bmp[at + 2] = 0;
        bmp[at + 3] = 0x80;
        const ImageHeader h = readImageHeader(bmp);
        QVERIFY(h.width > 0 && h.height > 0);
        QVERIFY(std::max(h.width, h.height) == INT32_MAX);
        QVERIFY(!checkImageHeader(h, "x.bmp").empty());
    }
    // The header reader agrees with the encoder on every format it reads.
    for (const char* ext : {".jpg", ".png", ".bmp"}) {
        std::vector<uchar> bytes;
        QVERIFY(cv::imencode(ext, photo, bytes));
        const ImageHeader h = readImageHeader(bytes);
        QVERIFY2(h.width == 640 && h.height == 480 && h.complete, ext);
    }
}

void TestFrameSources::aVideoThatIsNoFileIsRefusedWithoutProbingCameras() {
    QTemporaryDir dir;
    VideoCaptureSource folder(dir.path().toStdString());
    QVERIFY(!folder.open());
    QVERIFY2(folder.message().find("is a directory, not a video") != std::string::npos,
             folder.message().c_str());
    VideoCaptureSource zero("/dev/zero"); // a device path: V4L2, not a file
    QVERIFY(!zero.open());
    VideoCaptureSource missing(dir.filePath(QStringLiteral("clip.avi")).toStdString());
    QVERIFY(!missing.open());
    QVERIFY2(missing.message().find("No such file or directory") != std::string::npos,
             missing.message().c_str());
}

void TestFrameSources::cameraServiceSharesOneDeviceAndSortingHasItAlone() {
    // One source, read by its owner and by a client in turn (the frames come from the same
    // sequence, so nobody opened a second device); sorting and a client exclude each other.
    QTemporaryDir dir;
    for (int i = 0; i < 4; ++i)
        QCOMPARE(writeImageAtomically(dir.filePath(QStringLiteral("f%1.png").arg(i)).toStdString(),
                                      numbered(i)),
                 std::string());
    std::shared_ptr<CameraService> camera =
        CameraService::create(std::make_unique<ImageFolderSource>(dir.path().toStdString()));
    QVERIFY(camera->open());
    Frame f;
    QVERIFY(camera->read(f));
    QCOMPARE(int(f.bgr.at<cv::Vec3b>(0, 0)[0]), 0);

    std::unique_ptr<FrameSource> client = camera->share();
    QCOMPARE(camera->clients(), 1);
    QVERIFY(client->describe() == camera->describe());
    QVERIFY(client->open());
    QVERIFY(client->read(f));
    QCOMPARE(int(f.bgr.at<cv::Vec3b>(0, 0)[0]), 1); // the next frame of the same source
    client->close();
    QCOMPARE(camera->state(), SourceState::Open); // a client's close leaves it to the owner
    QVERIFY(camera->read(f));
    QCOMPARE(int(f.bgr.at<cv::Vec3b>(0, 0)[0]), 2);

    // While a client is attached, sorting is refused with the reason.
    std::string why;
    QVERIFY(!camera->beginExclusive(&why));
    QVERIFY2(why.find("calibration wizard") != std::string::npos, why.c_str());
    QVERIFY(!camera->exclusive());
    client.reset();
    QCOMPARE(camera->clients(), 0);
    QVERIFY(camera->beginExclusive(&why));

    // While sorting, a client is refused, saying so, and reads nothing.
    client = camera->share();
    QVERIFY(!client->open());
    QCOMPARE(client->state(), SourceState::Failed);
    QVERIFY2(client->message().find("stop it to calibrate") != std::string::npos,
             client->message().c_str());
    QVERIFY(!client->read(f));
    QVERIFY(camera->read(f)); // the owner still reads
    QCOMPARE(int(f.bgr.at<cv::Vec3b>(0, 0)[0]), 3);
    camera->endExclusive();
    QVERIFY(client->open());
    QVERIFY(client->read(f));

    // Another camera: the old clients are refused (made for the old one); new ones read it.
    QTemporaryDir other;
    QCOMPARE(
        writeImageAtomically(other.filePath(QStringLiteral("g.png")).toStdString(), numbered(9)),
        std::string());
    camera->replace(std::make_unique<ImageFolderSource>(other.path().toStdString()));
    QVERIFY(!client->read(f));
    QVERIFY2(client->message().find("camera was changed") != std::string::npos,
             client->message().c_str());
    std::unique_ptr<FrameSource> fresh = camera->share();
    QVERIFY(fresh->open());
    QVERIFY(fresh->read(f));
    QCOMPARE(int(f.bgr.at<cv::Vec3b>(0, 0)[0]), 9);
    // A client outlives nothing it needs: the service stays until the last one goes.
    std::weak_ptr<CameraService> weak = camera;
    camera.reset();
    QVERIFY(fresh->read(f));
    client.reset();
    fresh.reset();
    QVERIFY(weak.expired());
}

QTEST_GUILESS_MAIN(TestFrameSources)
#include "tst_framesources.moc"
