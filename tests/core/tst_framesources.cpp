// Frame sources: image folders in order and looped, video files to their end and reopened, cameras
// that are not there, and the synthetic camera with a scene that changes.
#include "core/io/FrameSource.h"
#include "core/io/ImageFile.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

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

QTEST_GUILESS_MAIN(TestFrameSources)
#include "tst_framesources.moc"
