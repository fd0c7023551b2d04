// The connection panel: the camera source (synthetic, device, video file, image folder) and the
// servo controller (simulated, or a serial port from QSerialPortInfo with its baud rate);
// connect, disconnect, enable; each side's state and last error.
#pragma once

#include "cell/CellTypes.h"
#include "servo/ServoController.h"

#include <QWidget>

class QCheckBox;
class QComboBox;
class QLabel;
class QSpinBox;
class QLineEdit;
class QPushButton;

namespace sorter::ui {

// The sources the panel edits: the cell's own value.
using ConnectionSettings = SourceSettings;

class ConnectionPanel : public QWidget {
    Q_OBJECT
  public:
    explicit ConnectionPanel(QWidget* parent = nullptr);
    ConnectionSettings settings() const;
    void setSettings(const ConnectionSettings& s);
    void setServoState(ServoState state, const QString& message);
    void setCameraState(const QString& text);
    // What opening the camera set, and what it could not lock (shown in red; empty: none).
    void setCameraControls(const QString& note, const QString& warning);

  signals:
    void applyRequested(const sorter::SourceSettings& settings);
    void connectRequested();
    void disconnectRequested();
    void enableRequested();

  private:
    void refreshPorts();

    QComboBox *camera_ = nullptr, *port_ = nullptr, *baud_ = nullptr;
    QLineEdit* path_ = nullptr;
    QCheckBox* lock_ = nullptr;
    QSpinBox *exposure_ = nullptr, *gain_ = nullptr, *whiteBalance_ = nullptr;
    QLabel *servoState_ = nullptr, *servoMessage_ = nullptr, *cameraState_ = nullptr;
    QLabel* cameraControls_ = nullptr;
};

} // namespace sorter::ui
