// Documents: each request a task on one pool thread; its answer posted back to this object.
#include "cell/Documents.h"

#include <QDir>
#include <QMetaObject>

namespace sorter {

Documents::Documents(QObject* parent) : QObject(parent) {
    pool_.setMaxThreadCount(1); // in the order asked
    pool_.setObjectName(QStringLiteral("files"));
}

Documents::~Documents() {
    pool_.waitForDone();
}

template <class Work> void Documents::later(Work work) {
    // The answer is queued to this object: dropped by Qt if it has gone meanwhile (it waits for
    // the task, so that cannot happen before the task ends).
    pool_.start([this, work = std::move(work)]() mutable {
        auto answer = work();
        QMetaObject::invokeMethod(this, std::move(answer), Qt::QueuedConnection);
    });
}

void Documents::readProfile(const QString& path) {
    later([this, path] {
        const Result<Profile> p = loadProfile(path.toStdString());
        const Profile profile = p ? p.value() : Profile{};
        const QString error = p ? QString() : QString::fromStdString(p.error());
        return [this, path, profile, error] { emit profileRead(path, profile, error); };
    });
}

void Documents::writeProfile(const Profile& profile, const QString& folder,
                             const QString& fileName) {
    later([this, profile, folder, fileName] {
        const QString path = QDir(folder).filePath(fileName);
        QString error;
        if (!QDir().mkpath(folder))
            error = tr("the folder %1 cannot be made; check its permissions").arg(folder);
        else if (const std::string e = saveProfile(profile, path.toStdString()); !e.empty())
            error = QString::fromStdString(e);
        return [this, path, profile, error] { emit profileWritten(path, profile, error); };
    });
}

void Documents::listProfiles(const QStringList& folders, int tag) {
    later([this, folders, tag] {
        std::vector<std::string> dirs;
        for (const QString& f : folders)
            dirs.push_back(f.toStdString());
        std::vector<std::string> why;
        const ProfileList found = findProfiles(dirs, &why);
        QStringList skipped;
        for (const std::string& w : why)
            skipped << QString::fromStdString(w);
        return [this, found, skipped, tag] { emit profilesListed(found, skipped, tag); };
    });
}

void Documents::readCalibration(const QString& path) {
    later([this, path] {
        const Result<CalibrationRecord> r = loadCalibration(path.toStdString());
        const CalibrationRecord record = r ? r.value() : CalibrationRecord{};
        const QString error = r ? QString() : QString::fromStdString(r.error());
        return [this, path, record, error] { emit calibrationRead(path, record, error); };
    });
}

void Documents::readGradeTable(const QString& path) {
    later([this, path] {
        const Result<GradeTable> t = loadGradeTable(path.toStdString());
        const GradeTable table = t ? t.value() : GradeTable{};
        const QString error = t ? QString() : QString::fromStdString(t.error());
        return [this, path, table, error] { emit gradeTableRead(path, table, error); };
    });
}

} // namespace sorter
