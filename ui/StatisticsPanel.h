// Statistics as in the paper's Table 5: per bin (small, medium, large) the tests, positioned,
// grasped and sorted counts, the rates, cycle times (last, mean) and fruit per minute; the fruit
// by colour as measured (tomatoes per stage, oranges' colour index); Reset.
#pragma once

#include "cell/CellTypes.h"

#include <QWidget>

class QLabel;
class QTableWidget;

namespace sorter::ui {

class StatisticsPanel : public QWidget {
    Q_OBJECT
  public:
    explicit StatisticsPanel(QWidget* parent = nullptr);
    void setStatistics(const SortStatistics& stats);
    // The rows are the cell's bins: a label for each, and which grades each takes when they
    // share bins (empty when not).
    void setBins(const QStringList& labels, const QString& legend);
    int tableValue(int row, int column) const; // for tests: the shown count
    // Tomatoes are counted by stage, oranges by colour index.
    void setFruitKind(FruitKind kind);

  signals:
    void resetRequested();

  private:
    QTableWidget* table_ = nullptr;
    QLabel *summary_ = nullptr, *legend_ = nullptr, *colour_ = nullptr;
    FruitKind kind_ = FruitKind::Tomato;
    SortStatistics last_;
};

} // namespace sorter::ui
