// The Records tab: where the records go and whether they can be written, the lot now open (start
// and close one, with grower, variety and note), its live report, its last records, the lots on
// file, and the lot's CSV and printable report. It shows the cell's RecordsView and asks for
// changes by signals; the files are written in the records' thread.
#pragma once

#include "records/RecordKeeper.h"

#include <QWidget>

class QCheckBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QTableWidget;
class QTabWidget;
class QTextBrowser;

namespace sorter::ui {

class RecordsPanel : public QWidget {
    Q_OBJECT
  public:
    explicit RecordsPanel(QWidget* parent = nullptr);

    // No records are kept this session (started without a records file).
    void showNoRecords();
    void show(const RecordsView& view);
    // The answer to an export or a saved report.
    void showSaved(const QString& path, const QString& error);
    // The lot chosen for export and the report: the one selected in the lots table, else the
    // current one (0: none yet).
    qint64 chosenLot() const;
    // Whether a picture of each fruit is kept, as the cell has it (no signal).
    void setThumbnails(bool keep);
    // Export CSV... and Save report... (the buttons, and the File menu): asks where, then
    // exportRequested / reportRequested. Whether there is a lot to export.
    void askExport();
    void askReport();
    bool canExport() const;

  signals:
    void openLotRequested(const QString& name, const QString& grower, const QString& variety,
                          const QString& note);
    void closeLotRequested();
    void exportRequested(qint64 lotId, const QString& csvPath);
    void reportRequested(qint64 lotId, const QString& path);
    void thumbnailsToggled(bool keep);

  private:
    QWidget* buildLotBox();
    void fillLots(const RecordsView& view);
    void fillNewest(const RecordsView& view);

    QLabel* state_ = nullptr;
    QLineEdit *name_ = nullptr, *grower_ = nullptr, *variety_ = nullptr, *note_ = nullptr;
    QPushButton *openLot_ = nullptr, *closeLot_ = nullptr;
    QPushButton *export_ = nullptr, *report_ = nullptr;
    QLabel* current_ = nullptr;
    QTabWidget* views_ = nullptr;
    QTextBrowser* reportView_ = nullptr;
    QTableWidget* newest_ = nullptr;
    QTableWidget* lots_ = nullptr;
    QLabel* saved_ = nullptr;
    QCheckBox* thumbnails_ = nullptr;
    RecordsView view_;
};

} // namespace sorter::ui
