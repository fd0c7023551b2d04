// The colour classes taught by clicking fruit.
#include "ColourTeacher.h"

#include <QComboBox>
#include <QGridLayout>
#include <QLabel>
#include <QPushButton>

#include <array>

namespace sorter::ui {

ColourTeacher::ColourTeacher(QWidget* parent) : QWidget(parent) {
    auto* g = new QGridLayout(this);
    g->setContentsMargins(0, 0, 0, 0);
    auto* title = new QLabel(tr("Colour classes, taught by example"), this);
    QFont bold = title->font();
    bold.setBold(true);
    title->setFont(bold);
    class_ = new QComboBox(this);
    class_->setObjectName(QStringLiteral("teachClass"));
    teach_ = new QPushButton(tr("Label fruit by clicking"), this);
    teach_->setObjectName(QStringLiteral("teachByClicking"));
    teach_->setCheckable(true);
    teach_->setToolTip(tr("While on, a click on a fruit in the live view labels it with the class "
                          "chosen here"));
    apply_ = new QPushButton(tr("Apply the fitted bounds"), this);
    apply_->setObjectName(QStringLiteral("applyColourBounds"));
    clear_ = new QPushButton(tr("Clear the samples"), this);
    clear_->setObjectName(QStringLiteral("clearColourSamples"));
    counts_ = new QLabel(this);
    counts_->setObjectName(QStringLiteral("colourSampleCounts"));
    bounds_ = new QLabel(this);
    bounds_->setObjectName(QStringLiteral("colourBounds"));
    bounds_->setWordWrap(true);
    last_ = new QLabel(this);
    last_->setObjectName(QStringLiteral("lastColourSample"));
    last_->setWordWrap(true);
    g->addWidget(title, 0, 0, 1, 3);
    g->addWidget(class_, 1, 0);
    g->addWidget(teach_, 1, 1, 1, 2);
    g->addWidget(counts_, 2, 0, 1, 3);
    g->addWidget(last_, 3, 0, 1, 3);
    g->addWidget(bounds_, 4, 0, 1, 3);
    g->addWidget(apply_, 5, 0, 1, 2);
    g->addWidget(clear_, 5, 2);
    connect(apply_, &QPushButton::clicked, this, [this] { emit boundsChosen(fitted()); });
    connect(clear_, &QPushButton::clicked, this, [this] {
        samples_.clear();
        last_->clear();
        showState();
    });
    setConfig(ColourConfig{});
}

void ColourTeacher::setConfig(const ColourConfig& config) {
    const int chosen = class_->currentIndex();
    config_ = config;
    class_->clear();
    for (const std::string& name : config.classNames)
        class_->addItem(QString::fromStdString(name));
    class_->setCurrentIndex(chosen >= 0 ? chosen : 0);
    showState();
}

bool ColourTeacher::teaching() const {
    return teach_->isChecked();
}

bool ColourTeacher::addSample(const Detection& d) {
    if (!d.colour.measured) {
        last_->setText(tr("That fruit's skin could not be measured: click another"));
        return false;
    }
    const int k = std::max(0, class_->currentIndex());
    samples_.push_back({d.colour.hueDeg, k});
    last_->setText(tr("Labelled %1: its skin's hue %2 deg")
                       .arg(class_->currentText())
                       .arg(d.colour.hueDeg, 0, 'f', 1));
    showState();
    return true;
}

std::array<double, kColourClasses - 1> ColourTeacher::fitted() const {
    return fitHueBounds(samples_, config_.hueBoundsDeg);
}

QString ColourTeacher::boundsText(const std::array<double, kColourClasses - 1>& b) const {
    QString t = QString::fromStdString(config_.classNames[0]);
    for (int k = 0; k + 1 < kColourClasses; ++k)
        t += QStringLiteral(" < %1\u00b0 \u2264 %2")
                 .arg(b[std::size_t(k)], 0, 'f', 1)
                 .arg(QString::fromStdString(config_.classNames[std::size_t(k + 1)]));
    return t;
}

void ColourTeacher::showState() {
    std::array<int, kColourClasses> n{};
    for (const ColourSample& s : samples_)
        ++n[std::size_t(s.colourClass)];
    QStringList parts;
    for (int k = 0; k < kColourClasses; ++k)
        parts << QStringLiteral("%1 %2")
                     .arg(QString::fromStdString(config_.classNames[std::size_t(k)]))
                     .arg(n[std::size_t(k)]);
    counts_->setText(tr("Samples: %1").arg(parts.join(QStringLiteral(", "))));
    const auto f = fitted();
    bounds_->setText(
        tr("In use: %1\nFitted: %2").arg(boundsText(config_.hueBoundsDeg), boundsText(f)));
    apply_->setEnabled(f != config_.hueBoundsDeg);
    clear_->setEnabled(!samples_.empty());
}

} // namespace sorter::ui
