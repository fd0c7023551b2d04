// Live view painting: the image scaled to fit (times the zoom), overlays in image coordinates.
#include "LiveView.h"

#include "LabelLayout.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace sorter::ui {

LiveView::LiveView(QWidget* parent) : QWidget(parent) {
    setObjectName(QStringLiteral("liveView"));
    setMinimumSize(320, 240);
    setMouseTracking(false);
    setAttribute(Qt::WA_OpaquePaintEvent);
}

void LiveView::setFrame(const LiveFrame& frame) {
    stale_.clear();
    frame_ = frame;
    if (!frame.bgr.empty() && frame.bgr.type() == CV_8UC3) {
        // The frame is this thread's own copy: wrap it, then convert once for painting.
        const QImage wrapped(frame.bgr.data, frame.bgr.cols, frame.bgr.rows, int(frame.bgr.step),
                             QImage::Format_BGR888);
        image_ = wrapped.convertToFormat(QImage::Format_RGB32);
    }
    ++shown_;
    update();
}

QTransform LiveView::imageToWidget() const {
    if (image_.isNull())
        return {};
    const double fit =
        std::min(width() / double(image_.width()), height() / double(image_.height()));
    const double s = fit * zoom_;
    const double ox = (width() - image_.width() * s) / 2 + pan_.x();
    const double oy = (height() - image_.height() * s) / 2 + pan_.y();
    return QTransform(s, 0, 0, s, ox, oy);
}

void LiveView::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.fillRect(rect(), QColor(24, 24, 24));
    if (image_.isNull()) {
        p.setPen(Qt::lightGray);
        p.drawText(rect(), Qt::AlignCenter, tr("No frame yet: connect a camera"));
        return;
    }
    // The image is the reduced display copy; overlays are in frame pixels.
    const QTransform D = imageToWidget();
    const double k = frame_.displayScale > 0 ? frame_.displayScale : 1.0;
    const QTransform T = QTransform::fromScale(k, k) * D; // frame pixels to widget
    p.setRenderHint(QPainter::SmoothPixmapTransform, zoom_ < 2.0);
    p.setTransform(D);
    p.drawImage(0, 0, image_);
    p.setTransform(T);
    p.setRenderHint(QPainter::Antialiasing);
    drawOutlines(p, T);
    // Labels in screen space, so that they stay readable at any zoom.
    p.resetTransform();
    QFont font = p.font();
    font.setPointSizeF(9.0);
    p.setFont(font);
    drawLabels(p, T);
    drawHud(p);
    drawChoosing(p, T);
}

void LiveView::drawChoosing(QPainter& p, const QTransform& T) const {
    // The grey card where it is set; while choosing, the rectangle dragged and what to do.
    if (!greyCard_.isEmpty()) {
        const QRectF r = T.mapRect(QRectF(greyCard_));
        p.setPen(QPen(QColor(255, 255, 255), 1.5, Qt::DashLine));
        p.setBrush(Qt::NoBrush);
        p.drawRect(r);
        const QString label = tr("grey card");
        const QFontMetrics fm(p.font());
        const QRectF box(r.left(), r.top() - fm.height() - 4, fm.horizontalAdvance(label) + 8,
                         fm.height() + 2);
        p.fillRect(box, QColor(0, 0, 0, 150));
        p.setPen(Qt::white);
        p.drawText(box, Qt::AlignCenter, label);
    }
    if (!choosing_)
        return;
    if (dragFrom_ && dragTo_) {
        p.setPen(QPen(QColor(255, 220, 0), 2, Qt::DashLine));
        p.setBrush(QColor(255, 220, 0, 40));
        p.drawRect(T.mapRect(QRectF(*dragFrom_, *dragTo_).normalized()));
    }
    const QFontMetrics fm(p.font());
    // Under the HUD, clear of the table's corners where a card is likely to lie.
    const double w = fm.horizontalAdvance(prompt_) + 16;
    const QRectF box((width() - w) / 2, fm.height() + 18, w, fm.height() + 8);
    p.fillRect(box, QColor(120, 90, 0, 220));
    p.setPen(Qt::white);
    p.drawText(box, Qt::AlignCenter, prompt_);
}

void LiveView::drawOutlines(QPainter& p, const QTransform& T) const {
    const double px = 1.0 / T.m11(); // one screen pixel in image units
    for (int i = 0; i < int(frame_.detections.size()); ++i) {
        const Detection& d = frame_.detections[std::size_t(i)];
        const QColor c(d.color.r, d.color.g, d.color.b);
        QPolygonF outline;
        for (const cv::Point& q : d.outline)
            outline << QPointF(q.x + 0.5, q.y + 0.5);
        if (underArm(i)) { // not trusted until a clear frame shows it: no grade, no size
            p.setPen(QPen(QColor(200, 200, 200), 1.5 * px, Qt::DotLine));
            p.setBrush(Qt::NoBrush);
            p.drawPolygon(outline);
            continue;
        }
        p.setPen(QPen(c, 2.5 * px));
        p.setBrush(Qt::NoBrush);
        p.drawPolygon(outline);
        if (i == frame_.targetIndex) {
            p.setPen(QPen(Qt::white, 2 * px, Qt::DashLine));
            const QPointF m(d.centroidPx.x(), d.centroidPx.y());
            const double r = 14 * px;
            p.drawLine(m - QPointF(r, 0), m + QPointF(r, 0));
            p.drawLine(m - QPointF(0, r), m + QPointF(0, r));
            p.drawEllipse(m, r * 0.6, r * 0.6);
        }
    }
}

bool LiveView::underArm(int index) const {
    return std::find(frame_.underArm.begin(), frame_.underArm.end(), index) !=
           frame_.underArm.end();
}

QString LiveView::labelText(const Detection& d) const {
    const QString grade = d.grade >= 0 && d.grade < gradeNames_.size()
                              ? gradeNames_[d.grade]
                              : (d.flags ? tr("flagged") : tr("ungraded"));
    // Its colour: a tomato's stage, an orange's colour index.
    QString colour;
    if (d.colour.measured)
        colour = kind_ == FruitKind::Tomato
                     ? QStringLiteral(", ") + stageWord(d.colour.stage)
                     : QStringLiteral(", CCI %1").arg(d.colour.cci, 0, 'f', 1);
    // Without a scale (an uncalibrated camera) the size is in pixels and there is no place.
    return d.located
               ? QStringLiteral("%1 %2 mm (%3, %4) mm%5")
                     .arg(grade)
                     .arg(d.diameterMm, 0, 'f', 1)
                     .arg(d.tableMm.x(), 0, 'f', 0)
                     .arg(d.tableMm.y(), 0, 'f', 0)
                     .arg(colour)
               : QStringLiteral("%1 %2 px%3").arg(grade).arg(d.diameterPx, 0, 'f', 0).arg(colour);
}

QString LiveView::stageWord(TomatoStage stage) {
    switch (stage) {
    case TomatoStage::Green:
        return tr("green");
    case TomatoStage::Breakers:
        return tr("breakers");
    case TomatoStage::Turning:
        return tr("turning");
    case TomatoStage::Pink:
        return tr("pink");
    case TomatoStage::LightRed:
        return tr("light red");
    case TomatoStage::Red:
        return tr("red");
    }
    return {};
}

void LiveView::drawLabels(QPainter& p, const QTransform& T) const {
    const QFontMetrics fm(p.font());
    // The fruit in view, the target first (its label gets the best place).
    const QRectF bounds = QRectF(rect()).adjusted(2, fm.height() + 14, -2, -2); // below the HUD
    std::vector<int> shown;
    std::vector<QRectF> fruitBoxes;
    std::vector<QSizeF> sizes;
    QStringList texts;
    for (int i = 0; i < int(frame_.detections.size()); ++i) {
        if (underArm(i))
            continue;
        const Detection& d = frame_.detections[std::size_t(i)];
        QRectF box(QPointF(d.centroidPx.x(), d.centroidPx.y()) - QPointF(0.5, 0.5), QSizeF(1, 1));
        for (const cv::Point& q : d.outline)
            box |= QRectF(q.x, q.y, 1, 1);
        box = T.mapRect(box);
        if (!box.intersects(bounds))
            continue; // zoomed or panned out of view: no label pinned to the edge for it
        const QString text = labelText(d);
        const QSizeF size(fm.horizontalAdvance(text) + 6, fm.height() + 2);
        const bool first = i == frame_.targetIndex;
        shown.insert(first ? shown.begin() : shown.end(), i);
        fruitBoxes.insert(first ? fruitBoxes.begin() : fruitBoxes.end(), box);
        sizes.insert(first ? sizes.begin() : sizes.end(), size);
        texts.insert(first ? 0 : texts.size(), text);
    }
    // Labels clear of each other, next to their fruit, inside the view.
    const std::vector<QRectF> boxes = placeLabels(fruitBoxes, sizes, bounds);
    for (std::size_t n = 0; n < boxes.size(); ++n) {
        const Detection& d = frame_.detections[std::size_t(shown[n])];
        const QRectF& box = boxes[n];
        const QRectF& fruit = fruitBoxes[n];
        if (!box.adjusted(-4, -4, 4, 4).intersects(fruit)) { // set apart: a line to its fruit
            const QPointF from(std::clamp(fruit.center().x(), box.left(), box.right()),
                               std::clamp(fruit.center().y(), box.top(), box.bottom()));
            const QPointF to(std::clamp(from.x(), fruit.left(), fruit.right()),
                             std::clamp(from.y(), fruit.top(), fruit.bottom()));
            p.setPen(QPen(QColor(d.color.r, d.color.g, d.color.b).lighter(130), 1));
            p.drawLine(from, to);
        }
        p.fillRect(box, QColor(0, 0, 0, 150));
        p.setPen(QColor(d.color.r, d.color.g, d.color.b).lighter(130));
        p.drawText(box, Qt::AlignCenter, texts[int(n)]);
    }
}

void LiveView::setStale(const QString& notice) {
    if (notice == stale_)
        return;
    stale_ = notice;
    update();
}

void LiveView::drawHud(QPainter& p) const {
    const QFontMetrics fm(p.font());
    const QString hud = stale_.isEmpty()
                            ? tr("%1 fps   detect %2 ms   frame %3   %4 fruit   zoom %5x")
                                  .arg(frame_.fps, 0, 'f', 1)
                                  .arg(frame_.detectMs, 0, 'f', 1)
                                  .arg(frame_.sequence)
                                  .arg(frame_.detections.size() -
                                       std::min(frame_.underArm.size(), frame_.detections.size()))
                                  .arg(zoom_, 0, 'f', 1)
                            : tr("%1   last frame %2").arg(stale_).arg(frame_.sequence);
    const QRectF hudBox(6, 6, fm.horizontalAdvance(hud) + 12, fm.height() + 6);
    p.fillRect(hudBox, stale_.isEmpty() ? QColor(0, 0, 0, 160) : QColor(176, 0, 32, 220));
    p.setPen(Qt::white);
    p.drawText(hudBox, Qt::AlignCenter, hud);
}

void LiveView::wheelEvent(QWheelEvent* e) {
    const double factor = e->angleDelta().y() > 0 ? 1.25 : 0.8;
    const double z = std::clamp(zoom_ * factor, 1.0, 16.0);
    // Zoom about the cursor.
    const QPointF c = e->position() - QPointF(width() / 2.0, height() / 2.0) - pan_;
    pan_ -= c * (z / zoom_ - 1.0);
    zoom_ = z;
    if (zoom_ == 1.0)
        pan_ = {};
    update();
}

void LiveView::chooseRegion(const QString& prompt) {
    choosing_ = true;
    prompt_ = prompt;
    dragFrom_.reset();
    dragTo_.reset();
    setCursor(Qt::CrossCursor);
    update();
}

void LiveView::cancelChoosing() {
    if (!choosing_)
        return;
    choosing_ = false;
    dragFrom_.reset();
    dragTo_.reset();
    unsetCursor();
    update();
    emit choosingCancelled();
}

void LiveView::setGreyCard(const QRect& framePx) {
    greyCard_ = framePx;
    update();
}

std::optional<QPointF> LiveView::toFramePixels(const QPointF& widgetPoint) const {
    if (image_.isNull())
        return std::nullopt;
    const double k = frame_.displayScale > 0 ? frame_.displayScale : 1.0;
    bool invertible = false;
    const QTransform toFrame =
        (QTransform::fromScale(k, k) * imageToWidget()).inverted(&invertible);
    if (!invertible)
        return std::nullopt;
    return toFrame.map(widgetPoint);
}

void LiveView::mousePressEvent(QMouseEvent* e) {
    lastMouse_ = e->position().toPoint();
    pressedAt_ = lastMouse_;
    if (choosing_ && e->button() == Qt::RightButton) {
        cancelChoosing();
        return;
    }
    if (choosing_ && e->button() == Qt::LeftButton) {
        dragFrom_ = toFramePixels(e->position());
        dragTo_ = dragFrom_;
        update();
    }
}

void LiveView::mouseReleaseEvent(QMouseEvent* e) {
    if (choosing_ && e->button() == Qt::LeftButton && dragFrom_) {
        dragTo_ = toFramePixels(e->position());
        // Within the frame, whole pixels inside the dragged corners.
        const cv::Size full = frame_.frameSize.empty() ? frame_.bgr.size() : frame_.frameSize;
        const QRect frame(0, 0, full.width, full.height);
        const QRectF dragged = QRectF(*dragFrom_, *dragTo_).normalized();
        const QRect r = QRect(QPoint(int(std::ceil(dragged.left())), int(std::ceil(dragged.top()))),
                              QPoint(int(std::floor(dragged.right())) - 1,
                                     int(std::floor(dragged.bottom())) - 1)) &
                        frame;
        dragFrom_.reset();
        dragTo_.reset();
        update();
        if (r.width() < 4 || r.height() < 4)
            return; // a click or a sliver: still choosing
        choosing_ = false;
        unsetCursor();
        emit regionChosen(r);
        return;
    }
    if (e->button() != Qt::LeftButton ||
        (e->position().toPoint() - pressedAt_).manhattanLength() > 4)
        return; // a pan
    if (const int i = detectionAt(e->position()); i >= 0)
        emit fruitClicked(frame_.detections[std::size_t(i)]);
}

int LiveView::detectionAt(const QPointF& widgetPoint) const {
    const std::optional<QPointF> at = toFramePixels(widgetPoint);
    if (!at)
        return -1;
    const QPointF q = *at;
    int best = -1;
    double bestD = 0;
    for (int i = 0; i < int(frame_.detections.size()); ++i) {
        if (underArm(i))
            continue;
        const Detection& d = frame_.detections[std::size_t(i)];
        const double dist = std::hypot(q.x() - d.centroidPx.x(), q.y() - d.centroidPx.y());
        if (dist <= d.diameterPx / 2 && (best < 0 || dist < bestD)) {
            best = i;
            bestD = dist;
        }
    }
    return best;
}

void LiveView::mouseMoveEvent(QMouseEvent* e) {
    if (choosing_ && (e->buttons() & Qt::LeftButton) && dragFrom_) {
        dragTo_ = toFramePixels(e->position());
        update();
        return;
    }
    if (e->buttons() & Qt::LeftButton && zoom_ > 1.0) {
        pan_ += e->position() - QPointF(lastMouse_);
        lastMouse_ = e->position().toPoint();
        update();
    }
}

void LiveView::mouseDoubleClickEvent(QMouseEvent*) {
    zoom_ = 1.0;
    pan_ = {};
    update();
}

} // namespace sorter::ui
