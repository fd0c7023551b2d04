// The grade table editor (physical mode): each grade's name, diameter range, ripeness (any, a run
// of USDA stages or a CCI range, set in a small dialog from the row's button), bin and colour, a
// slider for the lower bound of the selected grade (moving the grade below's upper bound with it
// where they meet), Add, Remove and Open table... Every edit is a draft, reported by edited();
// the owner checks it (problemOf) and, when it is usable, makes it the table in use
// (setInUse). A bound shared in the table in use stays shared while a draft is invalid.
#pragma once

#include "core/Grading.h"

#include <QWidget>

#include <functional>

class QDialog;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSlider;
class QTableWidget;

namespace sorter::ui {

class GradeTableEditor : public QWidget {
    Q_OBJECT
  public:
    explicit GradeTableEditor(QWidget* parent = nullptr);

    // A table to edit from now on (the one in use).
    void setTable(const GradeTable& table);
    // The draft has been applied: it is the table in use now.
    void setInUse(const GradeTable& table) { inUse_ = table; }
    const GradeTable& draft() const { return draft_; }
    // Where "Open table..." starts.
    void setFolder(const QString& folder) { folder_ = folder; }
    // Why a table cannot be used, in the editor's words (From, To); empty when it can.
    static QString problemOf(const GradeTable& table);

  signals:
    void edited(const sorter::GradeTable& draft);
    void openRequested(const QString& path);

  private:
    // Rebuilt when the number of grades changes, else refreshed in place.
    void buildRows();
    void addRow(int r, int n);
    void showValues();
    void showSelected();
    void edit(const std::function<void(GradeTable&)>& change);
    void moveLowerBound(int row, double mm);
    void moveUpperBound(int row, double mm);
    bool sharedBound(int lower) const;
    int selected() const;
    // The ripeness dialog of grade `row` (open, not modal: answered by its accepted()).
    void editRipeness(int row);

    GradeTable inUse_, draft_;
    QString folder_;
    QLabel *title_ = nullptr, *boundaryLabel_ = nullptr;
    QTableWidget* grades_ = nullptr;
    QPushButton* remove_ = nullptr;
    QSlider* boundarySlider_ = nullptr;
    QDoubleSpinBox* boundarySpin_ = nullptr;
    bool updating_ = false;
};

} // namespace sorter::ui
