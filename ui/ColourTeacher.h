// Teaching the colour classes by example: the operator picks a class and clicks fruit in the live
// view; each fruit's skin hue is a sample of that class, the hue bounds between the classes are
// fitted from the samples (fitHueBounds) and shown beside those in use, and applied on request.
#pragma once

#include "core/vision/Colour.h"
#include "core/vision/Detector.h"

#include <QWidget>

#include <vector>

class QComboBox;
class QLabel;
class QPushButton;

namespace sorter::ui {

class ColourTeacher : public QWidget {
    Q_OBJECT
  public:
    explicit ColourTeacher(QWidget* parent = nullptr);

    // The classes' names and the bounds in use.
    void setConfig(const ColourConfig& config);
    // Whether clicks on fruit label them now.
    bool teaching() const;
    // A clicked fruit, labelled with the chosen class (a fruit whose skin was not measured is
    // refused, and said so). Returns whether it was taken.
    bool addSample(const Detection& detection);
    const std::vector<ColourSample>& samples() const { return samples_; }
    // The bounds the samples give (the bounds in use where they give none).
    std::array<double, kColourClasses - 1> fitted() const;

  signals:
    // "Apply" pressed: these bounds from now on.
    void boundsChosen(const std::array<double, kColourClasses - 1>& bounds);

  private:
    void showState();
    QString boundsText(const std::array<double, kColourClasses - 1>& b) const;

    ColourConfig config_;
    std::vector<ColourSample> samples_;
    QComboBox* class_ = nullptr;
    QPushButton* teach_ = nullptr;
    QPushButton* apply_ = nullptr;
    QPushButton* clear_ = nullptr;
    QLabel* counts_ = nullptr;
    QLabel* bounds_ = nullptr;
    QLabel* last_ = nullptr;
};

} // namespace sorter::ui
