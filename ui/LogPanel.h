// The log pane: timestamped lines with their level, filtered by level; the same lines go to a
// log file (appended, one line per message).
#pragma once

#include "cell/CellTypes.h"

#include <QFile>
#include <QWidget>

class QComboBox;
class QPlainTextEdit;

namespace sorter::ui {

class LogPanel : public QWidget {
    Q_OBJECT
  public:
    explicit LogPanel(QWidget* parent = nullptr);
    // Opens (appends to) the log file; false with the reason when it cannot.
    bool setLogFile(const QString& path, QString* error = nullptr);
    void append(LogLevel level, const QString& text);
    QString text() const;

  private:
    QComboBox* filter_ = nullptr;
    QPlainTextEdit* view_ = nullptr;
    QFile file_;
    struct Line {
        LogLevel level;
        QString text;
    };
    QList<Line> lines_;
    qsizetype unwritten_ = 0; // the last lines, said while no file was open
    void refilter();
};

} // namespace sorter::ui
