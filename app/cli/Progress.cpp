// Progress on a terminal's stderr.
#include "Progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sorter::cli {

Progress::Progress(const QString& what, const QString& unit, int total, bool quiet)
    : what_(what), unit_(unit), total_(std::max(total, 1)),
      enabled_(!quiet && ::isatty(STDERR_FILENO) == 1) {
    clock_.start();
}

Progress::~Progress() {
    if (drawn_) { // the line goes: what follows is the command's own output
        std::fputs("\r\033[K", stderr);
        std::fflush(stderr);
    }
}

QString Progress::line(const QString& what, const QString& unit, int done, int total,
                       double seconds) {
    QString text = QStringLiteral("%1: %2/%3 %4 (%5 %)")
                       .arg(what)
                       .arg(done)
                       .arg(total)
                       .arg(unit)
                       .arg(int(std::floor(100.0 * done / std::max(total, 1))));
    if (done > 0 && seconds > 0) {
        const double rate = done / seconds;
        text += QStringLiteral(", %1/s").arg(rate, 0, 'f', rate < 10 ? 1 : 0);
        if (done < total)
            text += QStringLiteral(", %1 s left").arg(std::lround((total - done) / rate));
    }
    return text;
}

void Progress::update(int done) {
    if (!enabled_)
        return;
    const std::lock_guard<std::mutex> lock(mutex_);
    const qint64 ms = clock_.elapsed();
    if (ms - lastMs_ < 250 && done < total_)
        return;
    lastMs_ = ms;
    draw(done);
}

void Progress::draw(int done) {
    const QString text = line(what_, unit_, done, total_, double(clock_.elapsed()) / 1000.0);
    std::fprintf(stderr, "\r\033[K%s", text.toLocal8Bit().constData());
    std::fflush(stderr);
    drawn_ = true;
}

} // namespace sorter::cli
