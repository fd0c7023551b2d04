// Log pane.
#include "LogPanel.h"

#include <algorithm>

#include <QComboBox>
#include <QDateTime>
#include <QHBoxLayout>
#include <QLabel>
#include <QPlainTextEdit>
#include <QVBoxLayout>

namespace sorter::ui {
namespace {

const char* levelName(LogLevel l) {
    switch (l) {
    case LogLevel::Debug:
        return "debug";
    case LogLevel::Info:
        return "info";
    case LogLevel::Warning:
        return "warning";
    case LogLevel::Error:
        return "error";
    }
    return "?";
}

} // namespace

LogPanel::LogPanel(QWidget* parent) : QWidget(parent) {
    setObjectName(QStringLiteral("logPanel"));
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    auto* top = new QHBoxLayout;
    top->addWidget(new QLabel(tr("Log, from level"), this));
    filter_ = new QComboBox(this);
    filter_->addItems({tr("debug"), tr("info"), tr("warning"), tr("error")});
    filter_->setCurrentIndex(1);
    top->addWidget(filter_);
    top->addStretch(1);
    layout->addLayout(top);
    view_ = new QPlainTextEdit(this);
    view_->setObjectName(QStringLiteral("logView"));
    view_->setReadOnly(true);
    view_->setMaximumBlockCount(5000);
    layout->addWidget(view_);
    connect(filter_, &QComboBox::currentIndexChanged, this, &LogPanel::refilter);
}

bool LogPanel::setLogFile(const QString& path, QString* error) {
    file_.close();
    file_.setFileName(path);
    if (!file_.open(QIODevice::Append | QIODevice::Text)) {
        if (error)
            *error = file_.errorString();
        return false;
    }
    // What was said before there was a file (at start, before the log folder is known) goes in
    // first, in order.
    for (qsizetype i = lines_.size() - std::min(unwritten_, lines_.size()); i < lines_.size(); ++i)
        file_.write(lines_[i].text.toUtf8() + '\n');
    unwritten_ = 0;
    file_.flush();
    return true;
}

void LogPanel::append(LogLevel level, const QString& text) {
    const QString line = QStringLiteral("%1 %2 %3")
                             .arg(QDateTime::currentDateTime().toString(Qt::ISODateWithMs))
                             .arg(QLatin1String(levelName(level)), -7)
                             .arg(text);
    if (file_.isOpen()) {
        file_.write(line.toUtf8() + '\n');
        file_.flush();
    } else {
        ++unwritten_;
    }
    lines_.append({level, line});
    if (lines_.size() > 5000)
        lines_.removeFirst();
    if (int(level) >= filter_->currentIndex())
        view_->appendPlainText(line);
}

void LogPanel::refilter() {
    view_->clear();
    for (const Line& l : lines_)
        if (int(l.level) >= filter_->currentIndex())
            view_->appendPlainText(l.text);
}

QString LogPanel::text() const {
    return view_->toPlainText();
}

} // namespace sorter::ui
