// Cell drawing: the joint origins from the D-H chain, projected on the table and on the arm's
// plane.
#include "CellView.h"

#include "core/Kinematics.h"

#include <QPainter>

namespace sorter::ui {
namespace {

// Origins of the base, shoulder, elbow, wrist frames and the tool point, in the base frame.
std::vector<Eigen::Vector3d> chain(const ArmModel& arm, const JointVector& q) {
    std::vector<Eigen::Vector3d> pts{Eigen::Vector3d::Zero()};
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int i = 0; i < kArmJoints; ++i) {
        T = T * dhTransform(arm.dh[i], q[i]);
        pts.push_back(T.translation());
    }
    return pts;
}

QColor shade(const Rgb& c) {
    return QColor(c.r, c.g, c.b).darker(115);
}

} // namespace

CellView::CellView(const ArmModel& arm, const CellLayout& layout, const PickPlaceConfig& pick,
                   const Eigen::AlignedBox2d& viewMm, QWidget* parent)
    : QWidget(parent), arm_(arm), layout_(layout), pick_(pick), view_(viewMm) {
    setObjectName(QStringLiteral("cellView"));
    setMinimumSize(300, 200);
    angles_.jointsRad = pick.waitPose;
}

void CellView::setCell(const CellLayout& layout, const PickPlaceConfig& pick) {
    layout_ = layout;
    pick_ = pick;
    update();
}

void CellView::setGrading(const DetectorConfig& grading) {
    // Paper mode grades by sensor area; the scene's truth is drawn by the three classes it
    // stands for.
    table_ = grading.grading.mode == GradingMode::Physical ? grading.grading.table
                                                           : GradeTable::threeClass();
    update();
}

QColor CellView::fruitColor(const SceneFruit& f) const {
    const int g = trueGrade(f, table_); // by its size, and by its skin's colour where asked
    return shade(g >= 0 ? table_.grades[std::size_t(g)].color : kUngradedColor);
}

QColor CellView::binColor(int bin) const {
    for (const Grade& g : table_.grades)
        if (g.bin == bin)
            return shade(g.color);
    return QColor(160, 160, 160); // a bin no grade goes to
}

void CellView::setSnapshot(const CellSnapshot& snapshot) {
    snapshot_ = snapshot;
    angles_ = snapshot.actual;
    update();
}

void CellView::setAngles(const ServoAngles& actual) {
    angles_ = actual;
    update();
}

void CellView::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    p.fillRect(rect(), palette().base());
    const QRectF top(4, 18, width() * 0.62 - 8, height() - 22);
    const QRectF side(width() * 0.62 + 4, 18, width() * 0.38 - 8, height() - 22);
    p.setPen(palette().text().color());
    p.drawText(QPointF(top.left(), 13), tr("Top view (table, mm)"));
    p.drawText(QPointF(side.left(), 13), tr("Side view (arm's plane)"));

    // Top view: the table region from the camera's view plus the base, fitted.
    Eigen::AlignedBox2d box = view_;
    const Eigen::Vector3d base = layout_.T_table_base.translation();
    box.extend(base.head<2>() - Eigen::Vector2d(30, 30));
    for (int b = 0; b < 3; ++b)
        box.extend((layout_.T_table_base * pick_.binsMm[std::size_t(b)]).head<2>());
    const double s = std::min(top.width() / box.sizes().x(), top.height() / box.sizes().y());
    auto toTop = [&](const Eigen::Vector3d& t) {
        return QPointF(top.center().x() + (t.x() - box.center().x()) * s,
                       top.center().y() - (t.y() - box.center().y()) * s);
    };
    p.setPen(QPen(QColor(120, 120, 120), 1, Qt::DashLine));
    p.setBrush(QColor(235, 225, 205));
    p.drawRect(QRectF(toTop({view_.min().x(), view_.max().y(), 0}),
                      toTop({view_.max().x(), view_.min().y(), 0})));
    for (int b = 0; b < 3; ++b) {
        const Eigen::Vector3d c = layout_.T_table_base * pick_.binsMm[std::size_t(b)];
        const QColor col = binColor(b);
        p.setPen(QPen(col, 2));
        p.setBrush(QColor(col.red(), col.green(), col.blue(), 40));
        p.drawEllipse(toTop(c), layout_.binRadiusMm * s, layout_.binRadiusMm * s);
        p.setPen(col.darker(140));
        p.drawText(QRectF(toTop(c) - QPointF(40, 8), QSizeF(80, 16)), Qt::AlignCenter,
                   QString::number(snapshot_.binCounts[std::size_t(b)]));
    }
    for (const SceneFruit& f : snapshot_.onTable) {
        p.setPen(Qt::black);
        p.setBrush(fruitColor(f));
        p.drawEllipse(toTop({f.xyMm.x(), f.xyMm.y(), 0}), f.radiusMm * s, f.radiusMm * s);
    }
    const std::vector<Eigen::Vector3d> pts = chain(arm_, angles_.jointsRad);
    QPolygonF arm;
    for (const Eigen::Vector3d& q : pts)
        arm << toTop(layout_.T_table_base * q);
    p.setPen(QPen(QColor(60, 60, 60), 5, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    p.drawPolyline(arm);
    p.setBrush(QColor(80, 80, 80));
    p.drawEllipse(arm.front(), 8, 8);
    if (snapshot_.held) {
        p.setPen(Qt::black);
        p.setBrush(fruitColor(*snapshot_.held));
        p.drawEllipse(arm.back(), snapshot_.held->radiusMm * s, snapshot_.held->radiusMm * s);
    }

    // Side view: radial distance from the base axis against height.
    const double reach = 320, up = 260;
    const double ss = std::min(side.width() / reach, side.height() / up);
    auto toSide = [&](const Eigen::Vector3d& b) {
        const double r = std::hypot(b.x(), b.y()) * (b.x() < 0 ? -1 : 1);
        return QPointF(side.left() + 20 + r * ss, side.bottom() - 10 - b.z() * ss);
    };
    p.setPen(QPen(QColor(150, 120, 80), 2));
    p.drawLine(QPointF(side.left(), side.bottom() - 10), QPointF(side.right(), side.bottom() - 10));
    QPolygonF sideArm;
    for (const Eigen::Vector3d& q : pts)
        sideArm << toSide(q);
    p.setPen(QPen(QColor(60, 60, 60), 4, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    p.drawPolyline(sideArm);
    p.setBrush(QColor(200, 120, 0));
    p.setPen(Qt::NoPen);
    for (const QPointF& q : sideArm)
        p.drawEllipse(q, 3.5, 3.5);
    // The claw: open or closed by the gripper angle.
    const double open = std::clamp(1.0 - angles_.gripperDeg / 90.0, 0.1, 1.0);
    p.setPen(QPen(QColor(30, 30, 30), 2));
    const QPointF tip = sideArm.back();
    p.drawLine(tip + QPointF(-8 * open, 0), tip + QPointF(-8 * open, 10));
    p.drawLine(tip + QPointF(8 * open, 0), tip + QPointF(8 * open, 10));
}

} // namespace sorter::ui
