// Jog panel: slider units are 0.1 deg.
#include "JogPanel.h"

#include "core/Angles.h"

#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QVBoxLayout>

#include <cmath>

namespace sorter::ui {

JogPanel::JogPanel(const ServoMap& map, const PickPlaceConfig& pick, QWidget* parent)
    : QWidget(parent), map_(map), pick_(pick) {
    setObjectName(QStringLiteral("jogPanel"));
    auto* layout = new QVBoxLayout(this);
    layout->addWidget(jointsBox());
    layout->addWidget(cartesianBox());
    pose_ = new QLabel(this);
    pose_->setObjectName(QStringLiteral("armPose"));
    pose_->setWordWrap(true);
    layout->addWidget(pose_);
    disabled_ = new QLabel(this);
    disabled_->setObjectName(QStringLiteral("jogDisabledReason"));
    disabled_->setWordWrap(true);
    layout->addWidget(disabled_);
    layout->addStretch(1);
    showLimits();
}

// A slider and a spin box per servo, kept in step; a change is a jog (a drag on release).
QGroupBox* JogPanel::jointsBox() {
    auto* box = new QGroupBox(tr("Joints (deg)"), this);
    auto* grid = new QGridLayout(box);
    const QString names[kServoCount] = {tr("Base"), tr("Shoulder"), tr("Elbow"), tr("Wrist"),
                                        tr("Gripper")};
    for (int i = 0; i < kServoCount; ++i) {
        auto* slider = new QSlider(Qt::Horizontal, box);
        slider->setObjectName(QStringLiteral("jogSlider%1").arg(i));
        auto* spin = new QDoubleSpinBox(box);
        spin->setObjectName(QStringLiteral("jogSpin%1").arg(i));
        spin->setDecimals(1);
        spin->setKeyboardTracking(false);
        auto* lo = new QLabel(box);
        auto* hi = new QLabel(box);
        grid->addWidget(new QLabel(names[i], box), i, 0);
        grid->addWidget(lo, i, 1);
        grid->addWidget(slider, i, 2);
        grid->addWidget(hi, i, 3);
        grid->addWidget(spin, i, 4);
        sliders_[std::size_t(i)] = slider;
        spins_[std::size_t(i)] = spin;
        minLabels_[std::size_t(i)] = lo;
        maxLabels_[std::size_t(i)] = hi;
        connect(slider, &QSlider::valueChanged, this, [this, i](int v) {
            if (updating_)
                return;
            updating_ = true;
            spins_[std::size_t(i)]->setValue(v / 10.0);
            updating_ = false;
            if (!sliders_[std::size_t(i)]->isSliderDown())
                requestFromSliders(); // keyboard and clicks; a drag moves on release
        });
        connect(slider, &QSlider::sliderReleased, this, &JogPanel::requestFromSliders);
        connect(spin, &QDoubleSpinBox::valueChanged, this, [this, i](double v) {
            if (updating_)
                return;
            updating_ = true;
            sliders_[std::size_t(i)]->setValue(int(std::lround(v * 10)));
            updating_ = false;
            requestFromSliders();
        });
    }
    grid->setColumnStretch(2, 1);
    return box;
}

// A target in the base frame, Go (through the IK) and Home.
QGroupBox* JogPanel::cartesianBox() {
    auto* box = new QGroupBox(tr("Cartesian (base frame)"), this);
    auto* cl = new QGridLayout(box);
    const QString cnames[4] = {tr("X (mm)"), tr("Y (mm)"), tr("Z (mm)"), tr("Pitch (deg)")};
    const double defaults[4] = {150, 0, 40, -90};
    for (int k = 0; k < 4; ++k) {
        auto* spin = new QDoubleSpinBox(box);
        spin->setObjectName(QStringLiteral("cartesian%1").arg(k));
        spin->setDecimals(1);
        spin->setRange(k < 3 ? -600 : -180, k < 3 ? 600 : 180);
        spin->setValue(defaults[k]);
        cartesian_[std::size_t(k)] = spin;
        cl->addWidget(new QLabel(cnames[k], box), k / 2, (k % 2) * 2);
        cl->addWidget(spin, k / 2, (k % 2) * 2 + 1);
    }
    go_ = new QPushButton(tr("Go (IK)"), box);
    go_->setObjectName(QStringLiteral("cartesianGo"));
    home_ = new QPushButton(tr("Home"), box);
    home_->setObjectName(QStringLiteral("homeButton"));
    cl->addWidget(go_, 2, 0, 1, 2);
    cl->addWidget(home_, 2, 2, 1, 2);
    reason_ = new QLabel(box);
    reason_->setObjectName(QStringLiteral("jogReason"));
    reason_->setWordWrap(true);
    reason_->setStyleSheet(QStringLiteral("color: #b00000"));
    cl->addWidget(reason_, 3, 0, 1, 4);
    connect(go_, &QPushButton::clicked, this, &JogPanel::goCartesian);
    connect(home_, &QPushButton::clicked, this, [this] {
        ServoAngles home;
        home.jointsRad = pick_.waitPose;
        home.gripperDeg = pick_.gripperOpenDeg;
        reason_->clear();
        emit jogRequested(home);
    });
    return box;
}

void JogPanel::showLimits() {
    updating_ = true; // a range that clamps a value is not a jog
    for (int i = 0; i < kServoCount; ++i) {
        const ServoChannel& s = map_.servos[std::size_t(i)];
        sliders_[std::size_t(i)]->setRange(int(std::lround(s.minAngleDeg * 10)),
                                           int(std::lround(s.maxAngleDeg * 10)));
        spins_[std::size_t(i)]->setRange(s.minAngleDeg, s.maxAngleDeg);
        minLabels_[std::size_t(i)]->setText(QString::number(s.minAngleDeg, 'f', 0));
        maxLabels_[std::size_t(i)]->setText(QString::number(s.maxAngleDeg, 'f', 0));
    }
    updating_ = false;
}

void JogPanel::setCell(const ServoMap& map, const PickPlaceConfig& pick) {
    map_ = map;
    pick_ = pick;
    showLimits();
}

ServoAngles JogPanel::sliderAngles() const {
    ServoAngles a;
    for (int i = 0; i < kArmJoints; ++i)
        a.jointsRad[i] = degToRad(spins_[std::size_t(i)]->value());
    a.gripperDeg = spins_[kGripperServo]->value();
    return a;
}

void JogPanel::requestFromSliders() {
    reason_->clear();
    emit jogRequested(sliderAngles());
}

void JogPanel::goCartesian() {
    CartesianJog jog;
    jog.id = ++cartesianId_;
    jog.positionMm = {cartesian_[0]->value(), cartesian_[1]->value(), cartesian_[2]->value()};
    jog.pitchDeg = cartesian_[3]->value();
    jog.from = sliderAngles();
    reason_->setText(tr("Solving..."));
    emit cartesianJogRequested(jog);
}

void JogPanel::showCartesianAnswer(const CartesianJogAnswer& answer) {
    if (answer.id != cartesianId_)
        return; // an answer to a request the operator has since replaced
    reason_->setText(answer.message);
    // Red only for a refusal; a target reached at another pitch is a note.
    reason_->setStyleSheet(answer.ok ? QStringLiteral("color: #795548")
                                     : QStringLiteral("color: #b00000"));
    if (answer.ok)
        emit jogRequested(answer.target);
}

QString JogPanel::reason() const {
    return reason_->text();
}

void JogPanel::setJogEnabled(bool enabled, const QString& why) {
    for (QSlider* s : sliders_)
        s->setEnabled(enabled);
    for (QDoubleSpinBox* s : spins_)
        s->setEnabled(enabled);
    go_->setEnabled(enabled);
    home_->setEnabled(enabled);
    disabled_->setText(enabled ? QString() : why);
}

void JogPanel::setPose(const ArmPose& pose) {
    if (!pose.known) {
        pose_->setText(tr("Pose unknown: %1").arg(pose.why));
        return;
    }
    const ServoAngles& a = pose.angles;
    pose_->setText(tr("Pose: q = (%1, %2, %3, %4) deg, gripper %5 deg\nTool at (%6, %7, %8) mm, "
                      "pitch %9 deg")
                       .arg(radToDeg(a.jointsRad[0]), 0, 'f', 1)
                       .arg(radToDeg(a.jointsRad[1]), 0, 'f', 1)
                       .arg(radToDeg(a.jointsRad[2]), 0, 'f', 1)
                       .arg(radToDeg(a.jointsRad[3]), 0, 'f', 1)
                       .arg(a.gripperDeg, 0, 'f', 1)
                       .arg(pose.toolMm.x(), 0, 'f', 1)
                       .arg(pose.toolMm.y(), 0, 'f', 1)
                       .arg(pose.toolMm.z(), 0, 'f', 1)
                       .arg(pose.toolPitchDeg, 0, 'f', 1));
    bool dragging = false;
    for (QSlider* s : sliders_)
        dragging |= s->isSliderDown();
    for (QDoubleSpinBox* s : spins_)
        dragging |= s->hasFocus();
    if (dragging)
        return;
    updating_ = true;
    for (int i = 0; i < kServoCount; ++i) {
        const double deg = i < kArmJoints ? radToDeg(a.jointsRad[i]) : a.gripperDeg;
        spins_[std::size_t(i)]->setValue(deg);
        sliders_[std::size_t(i)]->setValue(int(std::lround(deg * 10)));
    }
    updating_ = false;
}

} // namespace sorter::ui
