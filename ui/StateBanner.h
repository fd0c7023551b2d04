// The cell's state in words, always in view above the panels: what it is doing (Running, Paused,
// E-STOPPED, FAULTED, Idle), why, and what to do next ("Press Re-arm (Ctrl+R) when the arm is
// clear"), in a colour of its own for each. The words come from one function of the loop's and
// the arm's states and the last reason given, so that a test can read them for every state.
#pragma once

#include "cell/Cell.h"

#include <QFrame>
#include <QString>

class QLabel;

namespace sorter::ui {

struct BannerText {
    enum class Tone { Idle, Running, Paused, Stopped, Faulted };
    Tone tone = Tone::Idle;
    QString title;  // "E-STOPPED"
    QString reason; // why, as the cell said it; may be empty
    QString next;   // what the operator does now
};

class StateBanner : public QFrame {
    Q_OBJECT
  public:
    explicit StateBanner(QWidget* parent = nullptr);

    // The words for a state. `reason`: the last message of the loop or the arm.
    static BannerText textFor(LoopState loop, ServoState arm, const QString& reason);
    // The states in the window's language ("picking", "enabled").
    static QString loopWord(LoopState state);
    static QString armWord(ServoState state);

    void showState(LoopState loop, ServoState arm, const QString& reason);
    const BannerText& text() const { return text_; }

  protected:
    void resizeEvent(QResizeEvent* event) override;

  private:
    void layoutText(); // the reason elided to the width there is (whole in the tooltip)

    BannerText text_;
    QLabel *title_ = nullptr, *detail_ = nullptr;
};

} // namespace sorter::ui
