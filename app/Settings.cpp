// Settings keys are grouped: grading/..., sources/....
#include "Settings.h"

#include "io/GradeTableFile.h"

namespace sorter::app {

void saveGrading(QSettings& s, const DetectorConfig& c) {
    s.beginGroup(QStringLiteral("grading"));
    s.setValue(QStringLiteral("mode"), QString::fromLatin1(toString(c.grading.mode)));
    s.setValue(QStringLiteral("g_mm2"), c.grading.paper.gMm2);
    s.setValue(QStringLiteral("m_mm2"), c.grading.paper.mMm2);
    // The whole grade table, as its file would hold it.
    s.setValue(QStringLiteral("grade_table"),
               QString::fromStdString(gradeTableToYaml(c.grading.table)));
    // The table's colour at calibration (linear sRGB), for the white balance.
    if (c.colour.tableWhite)
        s.setValue(QStringLiteral("table_white"), QStringLiteral("%1 %2 %3")
                                                      .arg(c.colour.tableWhite->x(), 0, 'g', 9)
                                                      .arg(c.colour.tableWhite->y(), 0, 'g', 9)
                                                      .arg(c.colour.tableWhite->z(), 0, 'g', 9));
    else
        s.remove(QStringLiteral("table_white"));
    // The grey card's rectangle (frame pixels: x y w h).
    if (const auto& card = c.colour.greyCardPx)
        s.setValue(QStringLiteral("grey_card"), QStringLiteral("%1 %2 %3 %4")
                                                    .arg(card->x)
                                                    .arg(card->y)
                                                    .arg(card->width)
                                                    .arg(card->height));
    else
        s.remove(QStringLiteral("grey_card"));
    s.remove(QStringLiteral("small_below_mm")); // the three-class keys of earlier versions
    s.remove(QStringLiteral("large_from_mm"));
    s.endGroup();
}

DetectorConfig loadGrading(QSettings& s, const DetectorConfig& base, QString* why) {
    DetectorConfig c = base;
    s.beginGroup(QStringLiteral("grading"));
    const QString mode = s.value(QStringLiteral("mode")).toString();
    if (mode == QLatin1String("paper"))
        c.grading.mode = GradingMode::Paper;
    else if (mode == QLatin1String("physical"))
        c.grading.mode = GradingMode::Physical;
    bool okG = false, okM = false, okS = false, okL = false;
    const double g = s.value(QStringLiteral("g_mm2")).toDouble(&okG);
    const double m = s.value(QStringLiteral("m_mm2")).toDouble(&okM);
    if (okG && okM) {
        c.grading.paper.gMm2 = g;
        c.grading.paper.mMm2 = m;
    }
    const double small = s.value(QStringLiteral("small_below_mm")).toDouble(&okS);
    const double large = s.value(QStringLiteral("large_from_mm")).toDouble(&okL);
    const QString table = s.value(QStringLiteral("grade_table")).toString();
    const QStringList white = s.value(QStringLiteral("table_white"))
                                  .toString()
                                  .split(QLatin1Char(' '), Qt::SkipEmptyParts);
    const QStringList card =
        s.value(QStringLiteral("grey_card")).toString().split(QLatin1Char(' '), Qt::SkipEmptyParts);
    s.endGroup();
    if (card.size() == 4) {
        std::array<int, 4> v{};
        bool ok = true;
        for (int i = 0; ok && i < 4; ++i)
            v[std::size_t(i)] = card[i].toInt(&ok);
        if (ok)
            c.colour.greyCardPx = cv::Rect(v[0], v[1], v[2], v[3]);
    }
    if (white.size() == 3) {
        bool ok[3] = {false, false, false};
        const Eigen::Vector3d w(white[0].toDouble(&ok[0]), white[1].toDouble(&ok[1]),
                                white[2].toDouble(&ok[2]));
        if (ok[0] && ok[1] && ok[2])
            c.colour.tableWhite = w;
    }
    if (!table.isEmpty()) {
        const Result<GradeTable> t = gradeTableFromYaml(table.toStdString(), "grade table setting");
        if (!t) { // damaged: the defaults, not half of it
            if (why)
                *why = QString::fromStdString(t.error());
            return base;
        }
        c.grading.table = t.value();
    } else if (okS && okL && small < large) {
        c.grading.table = GradeTable::threeClass(small, large);
    }
    // A damaged entry never half-applies.
    if (const std::string bad = c.validate(); !bad.empty()) {
        if (why)
            *why = QString::fromStdString(bad);
        return base;
    }
    return c;
}

void saveConnection(QSettings& s, const ui::ConnectionSettings& c) {
    s.beginGroup(QStringLiteral("sources"));
    s.setValue(QStringLiteral("camera"), int(c.camera));
    s.setValue(QStringLiteral("camera_path"), c.cameraPath);
    s.setValue(QStringLiteral("controller"), c.controllerKind());
    s.setValue(QStringLiteral("serial_port"), c.serialPort);
    s.setValue(QStringLiteral("baud"), c.baudRate);
    s.setValue(QStringLiteral("lock_camera"), c.controls.lock);
    auto put = [&s](const QString& key, const std::optional<int>& v) {
        if (v)
            s.setValue(key, *v);
        else
            s.remove(key);
    };
    put(QStringLiteral("exposure"), c.controls.exposure);
    put(QStringLiteral("gain"), c.controls.gain);
    put(QStringLiteral("white_balance_k"), c.controls.whiteBalanceK);
    s.endGroup();
}

ui::ConnectionSettings loadConnection(QSettings& s) {
    ui::ConnectionSettings c;
    s.beginGroup(QStringLiteral("sources"));
    const int camera = s.value(QStringLiteral("camera"), 0).toInt();
    if (camera >= 0 && camera <= 3)
        c.camera = ui::ConnectionSettings::Camera(camera);
    c.cameraPath = s.value(QStringLiteral("camera_path")).toString();
    c.controller = s.value(QStringLiteral("controller")).toString(); // empty: from the port
    c.serialPort = s.value(QStringLiteral("serial_port")).toString();
    c.baudRate = s.value(QStringLiteral("baud"), 115200).toInt();
    c.controls.lock = s.value(QStringLiteral("lock_camera"), true).toBool();
    // A stored value that is not a whole number >= 0 is dropped: "as found".
    auto get = [&s](const QString& key) -> std::optional<int> {
        bool ok = false;
        const int v = s.value(key).toInt(&ok);
        return ok && v >= 0 ? std::optional<int>(v) : std::nullopt;
    };
    c.controls.exposure = get(QStringLiteral("exposure"));
    c.controls.gain = get(QStringLiteral("gain"));
    c.controls.whiteBalanceK = get(QStringLiteral("white_balance_k"));
    s.endGroup();
    return c;
}

} // namespace sorter::app
