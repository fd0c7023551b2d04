// Progress of long work at the command line: "eval-vision: 120/300 scenes (40 %), 8.1/s, 22 s
// left" on one line of stderr, redrawn at most four times a second, and cleared at the end. Only
// when stderr is a terminal and the command was not given --quiet: never in a pipe or a log, and
// never on stdout, where the text or the JSON goes.
#pragma once

#include <QElapsedTimer>
#include <QString>

#include <mutex>

namespace sorter::cli {

class Progress {
  public:
    // `what`: the command; `unit`: what it counts ("scenes", "fruit"); `total` > 0.
    Progress(const QString& what, const QString& unit, int total, bool quiet);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    // From any thread (calls are serialised).
    void update(int done);
    bool shown() const { return enabled_; }
    // The line for `done` after `seconds` (for tests: the words, without the terminal's codes).
    static QString line(const QString& what, const QString& unit, int done, int total,
                        double seconds);

  private:
    void draw(int done);

    QString what_, unit_;
    int total_ = 0;
    bool enabled_ = false, drawn_ = false;
    QElapsedTimer clock_;
    qint64 lastMs_ = -1000;
    std::mutex mutex_;
};

} // namespace sorter::cli
