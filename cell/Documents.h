// The files the operator opens and saves while the cell runs (fruit profiles, grade tables,
// calibrations, the cell file), read and written off the GUI thread: a read may wait on a slow or
// odd file up to the input gate's limit, and the window must not. Requests return at once; each
// answer comes as a signal in the thread that owns this object, in the order the requests were made
// (one thread does them). The Cell owns it; the window asks it by requests only.
#pragma once

#include "core/Grading.h"
#include "io/CalibrationFile.h"
#include "io/CellFile.h"
#include "io/GradeTableFile.h"
#include "io/ProfileFile.h"

#include <QObject>
#include <QStringList>
#include <QThreadPool>

#include <string>
#include <utility>
#include <vector>

namespace sorter {

using ProfileList = std::vector<std::pair<std::string, std::string>>; // (name, path)

class Documents : public QObject {
    Q_OBJECT
  public:
    explicit Documents(QObject* parent = nullptr);
    ~Documents() override; // after the request in progress (bounded by the input gate)

    void readProfile(const QString& path);
    // Into `folder` (made if missing) as `fileName`, atomically.
    void writeProfile(const Profile& profile, const QString& folder, const QString& fileName);
    // `tag` comes back with the answer (the window's "at start").
    void listProfiles(const QStringList& folders, int tag = 0);
    void readCalibration(const QString& path);
    void readGradeTable(const QString& path);
    // A cell file, atomically (what the arm's calibration measured, say).
    void writeCellFile(const CellFile& cell, const QString& path);

  signals:
    // `error` is empty on success, else what went wrong and what to do.
    void profileRead(const QString& path, const sorter::Profile& profile, const QString& error);
    void profileWritten(const QString& path, const sorter::Profile& profile, const QString& error);
    void profilesListed(const sorter::ProfileList& profiles, const QStringList& skipped, int tag);
    void calibrationRead(const QString& path, const sorter::CalibrationRecord& record,
                         const QString& error);
    void gradeTableRead(const QString& path, const sorter::GradeTable& table, const QString& error);
    void cellFileWritten(const QString& path, const QString& error);

  private:
    template <class Work> void later(Work work);
    QThreadPool pool_;
};

} // namespace sorter
