// The live camera view: the latest frame with every detection outlined and labelled in its
// grade's colour, the next target marked, fps and latency; zoom with the wheel, pan by dragging,
// double-click to fit. The GUI thread only paints: frames arrive ready from the loop's thread.
#pragma once

#include "cell/CellTypes.h"

#include <QImage>
#include <QWidget>

#include <optional>

class QPainter;
class QTransform;

namespace sorter::ui {

class LiveView : public QWidget {
    Q_OBJECT
  public:
    explicit LiveView(QWidget* parent = nullptr);

    void setFrame(const LiveFrame& frame);
    // Names of the grades for the labels (index = Detection::grade).
    void setGradeNames(const QStringList& names) { gradeNames_ = names; }
    // The profile's fruit: tomatoes are labelled with their USDA colour stage, oranges with
    // their colour index CCI.
    void setFruitKind(FruitKind kind) { kind_ = kind; }
    // A detection's label: grade, size, place, colour.
    QString labelText(const Detection& d) const;
    // A USDA stage in the operator's words.
    static QString stageWord(TomatoStage stage);
    const LiveFrame& frame() const { return frame_; }
    int framesShown() const { return shown_; }
    // The camera stopped delivering ("no frames for 12 s"): said instead of the frame rate,
    // over the last frame, until the next one comes. Empty: frames are coming.
    void setStale(const QString& notice);
    const QString& staleNotice() const { return stale_; }

    QSize sizeHint() const override { return {640, 480}; }
    // The detection of the shown frame under a widget point (the nearest whose disc holds it), or
    // -1.
    int detectionAt(const QPointF& widgetPoint) const;
    // A widget point in full-resolution frame pixels (nullopt before the first frame).
    std::optional<QPointF> toFramePixels(const QPointF& widgetPoint) const;

    // Choosing a rectangle of the frame (the grey card): the next drag draws it, and its
    // release emits regionChosen (in frame pixels); a right click or cancelChoosing() ends it
    // unchosen (Esc stays the E-STOP).
    void chooseRegion(const QString& prompt);
    void cancelChoosing();
    bool choosing() const { return choosing_; }
    // The grey card's rectangle, drawn dashed and labelled (empty: none).
    void setGreyCard(const QRect& framePx);

  signals:
    // A click (not a drag) on a fruit of the shown frame.
    void fruitClicked(const sorter::Detection& detection);
    void regionChosen(const QRect& framePx);
    void choosingCancelled();

  protected:
    void paintEvent(QPaintEvent*) override;
    void wheelEvent(QWheelEvent* e) override;
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseDoubleClickEvent(QMouseEvent*) override;
    void mouseReleaseEvent(QMouseEvent* e) override;

  private:
    // The paint in layers: outlines and the target (in frame pixels, through T), the labels and
    // the HUD (in screen pixels).
    void drawOutlines(QPainter& p, const QTransform& T) const;
    void drawLabels(QPainter& p, const QTransform& T) const;
    void drawHud(QPainter& p) const;
    void drawChoosing(QPainter& p, const QTransform& T) const; // the grey card, the drag
    // Under the arm's outline in this frame: drawn faintly, not labelled (not trusted).
    bool underArm(int index) const;
    QTransform imageToWidget() const;

    LiveFrame frame_;
    QImage image_;
    QStringList gradeNames_;
    FruitKind kind_ = FruitKind::Tomato;
    double zoom_ = 1.0;
    QPointF pan_;
    QPoint lastMouse_, pressedAt_;
    int shown_ = 0;
    QString stale_;
    bool choosing_ = false;
    QString prompt_;
    std::optional<QPointF> dragFrom_, dragTo_; // frame pixels, while choosing
    QRect greyCard_;
};

} // namespace sorter::ui
