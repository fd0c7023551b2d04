// Connection panel.
#include "ConnectionPanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSerialPortInfo>
#include <QSpinBox>
#include <QVBoxLayout>

namespace sorter::ui {

ConnectionPanel::ConnectionPanel(QWidget* parent) : QWidget(parent) {
    setObjectName(QStringLiteral("connectionPanel"));
    auto* layout = new QVBoxLayout(this);
    auto* cam = new QGroupBox(tr("Camera"), this);
    auto* cf = new QFormLayout(cam);
    camera_ = new QComboBox(cam);
    camera_->addItems(
        {tr("Synthetic (simulation)"), tr("Camera device"), tr("Video file"), tr("Image folder")});
    path_ = new QLineEdit(cam);
    path_->setPlaceholderText(tr("0, /dev/video0, a file or a folder"));
    cameraState_ = new QLabel(cam);
    cameraState_->setWordWrap(true);
    cf->addRow(tr("Source"), camera_);
    cf->addRow(tr("Device / path"), path_);
    cf->addRow(tr("State"), cameraState_);
    // A camera device's automatic modes: locked by default, since auto exposure changes an
    // outline's size and so the grade. A value left at "as found" keeps what the automatic
    // mode had settled on when the camera opened.
    lock_ = new QCheckBox(tr("Lock exposure, gain and white balance"), cam);
    lock_->setObjectName(QStringLiteral("lockCamera"));
    lock_->setChecked(true);
    lock_->setToolTip(tr("Automatic exposure makes a fruit's outline grow and shrink with the "
                         "light, and so its grade. Applies to camera devices (V4L2)."));
    auto spin = [cam](const QString& name, int maximum, const QString& suffix) {
        auto* b = new QSpinBox(cam);
        b->setObjectName(name);
        b->setRange(-1, maximum);
        b->setSpecialValueText(tr("as found"));
        b->setValue(-1);
        b->setSuffix(suffix);
        return b;
    };
    exposure_ = spin(QStringLiteral("exposure"), 100000, tr(" x 100 us"));
    gain_ = spin(QStringLiteral("gain"), 10000, QString());
    whiteBalance_ = spin(QStringLiteral("whiteBalance"), 15000, tr(" K"));
    cameraControls_ = new QLabel(cam);
    cameraControls_->setObjectName(QStringLiteral("cameraControls"));
    cameraControls_->setWordWrap(true);
    cf->addRow(QString(), lock_);
    cf->addRow(tr("Exposure"), exposure_);
    cf->addRow(tr("Gain"), gain_);
    cf->addRow(tr("White balance"), whiteBalance_);
    cf->addRow(tr("Controls"), cameraControls_);
    auto enableValues = [this] {
        const bool device = camera_->currentIndex() == int(ConnectionSettings::Camera::Device);
        lock_->setEnabled(device);
        for (QSpinBox* b : {exposure_, gain_, whiteBalance_})
            b->setEnabled(device && lock_->isChecked());
    };
    connect(lock_, &QCheckBox::toggled, this, enableValues);
    connect(camera_, &QComboBox::currentIndexChanged, this, enableValues);
    enableValues();
    layout->addWidget(cam);

    auto* servo = new QGroupBox(tr("Servo controller"), this);
    auto* sf = new QFormLayout(servo);
    port_ = new QComboBox(servo);
    port_->setObjectName(QStringLiteral("serialPort"));
    auto* refresh = new QPushButton(tr("Refresh"), servo);
    auto* portRow = new QHBoxLayout;
    portRow->addWidget(port_, 1);
    portRow->addWidget(refresh);
    baud_ = new QComboBox(servo);
    for (int b : {9600, 38400, 57600, 115200, 230400})
        baud_->addItem(QString::number(b), b);
    baud_->setCurrentText(QStringLiteral("115200"));
    servoState_ = new QLabel(servo);
    servoState_->setObjectName(QStringLiteral("servoState"));
    servoMessage_ = new QLabel(servo);
    servoMessage_->setObjectName(QStringLiteral("servoMessage"));
    servoMessage_->setWordWrap(true);
    sf->addRow(tr("Port"), portRow);
    sf->addRow(tr("Baud rate"), baud_);
    sf->addRow(tr("State"), servoState_);
    sf->addRow(tr("Last message"), servoMessage_);
    layout->addWidget(servo);

    auto* buttons = new QHBoxLayout;
    auto* apply = new QPushButton(tr("Apply sources"), this);
    apply->setObjectName(QStringLiteral("applySources"));
    auto* connectB = new QPushButton(tr("Connect"), this);
    connectB->setObjectName(QStringLiteral("connectServos"));
    auto* disconnectB = new QPushButton(tr("Disconnect"), this);
    auto* enable = new QPushButton(tr("Enable"), this);
    enable->setObjectName(QStringLiteral("enableServos"));
    for (QPushButton* b : {apply, connectB, disconnectB, enable})
        buttons->addWidget(b);
    layout->addLayout(buttons);
    layout->addStretch(1);

    connect(refresh, &QPushButton::clicked, this, &ConnectionPanel::refreshPorts);
    connect(apply, &QPushButton::clicked, this, [this] { emit applyRequested(settings()); });
    connect(connectB, &QPushButton::clicked, this, &ConnectionPanel::connectRequested);
    connect(disconnectB, &QPushButton::clicked, this, &ConnectionPanel::disconnectRequested);
    connect(enable, &QPushButton::clicked, this, &ConnectionPanel::enableRequested);
    refreshPorts();
}

void ConnectionPanel::refreshPorts() {
    const QString current = port_->currentData().toString();
    port_->clear();
    port_->addItem(tr("Simulated controller"), QString());
    for (const QSerialPortInfo& info : QSerialPortInfo::availablePorts())
        port_->addItem(QStringLiteral("%1 %2").arg(info.systemLocation(), info.description()),
                       info.systemLocation());
    const int i = port_->findData(current);
    port_->setCurrentIndex(i >= 0 ? i : 0);
}

ConnectionSettings ConnectionPanel::settings() const {
    ConnectionSettings s;
    s.camera = ConnectionSettings::Camera(camera_->currentIndex());
    s.cameraPath = path_->text().trimmed();
    s.controls.lock = lock_->isChecked();
    auto value = [](const QSpinBox* b) {
        return b->value() < 0 ? std::nullopt : std::optional<int>(b->value());
    };
    s.controls.exposure = value(exposure_);
    s.controls.gain = value(gain_);
    s.controls.whiteBalanceK = value(whiteBalance_);
    s.serialPort = port_->currentData().toString();
    s.baudRate = baud_->currentData().toInt();
    return s;
}

void ConnectionPanel::setSettings(const ConnectionSettings& s) {
    camera_->setCurrentIndex(int(s.camera));
    path_->setText(s.cameraPath);
    lock_->setChecked(s.controls.lock);
    exposure_->setValue(s.controls.exposure.value_or(-1));
    gain_->setValue(s.controls.gain.value_or(-1));
    whiteBalance_->setValue(s.controls.whiteBalanceK.value_or(-1));
    int i = port_->findData(s.serialPort);
    if (i < 0 && !s.serialPort.isEmpty()) {
        port_->addItem(s.serialPort, s.serialPort); // a port not present now (e.g. a pty)
        i = port_->count() - 1;
    }
    port_->setCurrentIndex(std::max(0, i));
    const int b = baud_->findData(s.baudRate);
    if (b >= 0)
        baud_->setCurrentIndex(b);
}

void ConnectionPanel::setServoState(ServoState state, const QString& message) {
    servoState_->setText(QString::fromLatin1(servoStateName(state)));
    const bool bad = state == ServoState::Faulted || state == ServoState::EStopped;
    servoState_->setStyleSheet(bad ? QStringLiteral("color: #b00000; font-weight: bold")
                                   : QString());
    if (!message.isEmpty())
        servoMessage_->setText(message);
}

void ConnectionPanel::setCameraState(const QString& text) {
    cameraState_->setText(text);
}

void ConnectionPanel::setCameraControls(const QString& note, const QString& warning) {
    cameraControls_->setText(warning.isEmpty() ? note : tr("%1\nWarning: %2").arg(note, warning));
    cameraControls_->setStyleSheet(warning.isEmpty() ? QString()
                                                     : QStringLiteral("color: #b00000"));
}

} // namespace sorter::ui
