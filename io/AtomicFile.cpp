// Atomic file writes through QSaveFile.
#include "AtomicFile.h"

#include <QSaveFile>
#include <QString>

namespace sorter {

std::string writeFileAtomically(const std::string& path, const std::string& contents) {
    QSaveFile file(QString::fromStdString(path));
    if (!file.open(QIODevice::WriteOnly))
        return "cannot write " + path + ": " + file.errorString().toStdString();
    const qint64 n = file.write(contents.data(), static_cast<qint64>(contents.size()));
    if (n != static_cast<qint64>(contents.size())) {
        file.cancelWriting();
        return "cannot write " + path + ": " + file.errorString().toStdString();
    }
    if (!file.commit())
        return "cannot write " + path + ": " + file.errorString().toStdString();
    return {};
}

} // namespace sorter
