// The operator's preferences in QSettings: grading (mode, G and M, the three-class boundaries),
// the camera and serial sources, the window's geometry. Read at start, written on change.
#pragma once

#include "core/vision/Detector.h"
#include "ui/ConnectionPanel.h"

#include <QSettings>

namespace sorter::app {

void saveGrading(QSettings& s, const DetectorConfig& config);
// The stored grading over `base`; `base` itself when nothing (or nothing valid) is stored.
// A damaged entry gives `base`, and the reason in `why`.
DetectorConfig loadGrading(QSettings& s, const DetectorConfig& base, QString* why = nullptr);
void saveConnection(QSettings& s, const ui::ConnectionSettings& c);
ui::ConnectionSettings loadConnection(QSettings& s);

} // namespace sorter::app
