// Statistics panel.
#include "StatisticsPanel.h"

#include "LiveView.h"

#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

namespace sorter::ui {

StatisticsPanel::StatisticsPanel(QWidget* parent) : QWidget(parent) {
    setObjectName(QStringLiteral("statisticsPanel"));
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    table_ = new QTableWidget(5, 5, this);
    table_->setObjectName(QStringLiteral("statisticsTable"));
    table_->setHorizontalHeaderLabels(
        {tr("tests"), tr("positioned"), tr("grasped"), tr("sorted"), tr("classified")});
    table_->setVerticalHeaderLabels(
        {gradeWord("small"), gradeWord("medium"), gradeWord("large"), tr("all"), tr("rate")});
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    table_->verticalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table_->setSelectionMode(QAbstractItemView::NoSelection);
    table_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    table_->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    // As tall as its rows, no empty row below them.
    table_->setSizeAdjustPolicy(QAbstractScrollArea::AdjustToContents);
    table_->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Fixed);
    layout->addWidget(table_);
    legend_ = new QLabel(this);
    legend_->setObjectName(QStringLiteral("statisticsBins"));
    legend_->setWordWrap(true);
    legend_->hide();
    layout->addWidget(legend_);
    colour_ = new QLabel(this);
    colour_->setObjectName(QStringLiteral("statisticsColour"));
    colour_->setWordWrap(true);
    colour_->hide();
    layout->addWidget(colour_);
    summary_ = new QLabel(this);
    summary_->setObjectName(QStringLiteral("statisticsSummary"));
    summary_->setWordWrap(true);
    layout->addWidget(summary_);
    auto* reset = new QPushButton(tr("Reset statistics"), this);
    reset->setObjectName(QStringLiteral("resetStatistics"));
    connect(reset, &QPushButton::clicked, this, &StatisticsPanel::resetRequested);
    layout->addWidget(reset, 0, Qt::AlignLeft);
    setStatistics(SortStatistics{});
}

int StatisticsPanel::tableValue(int row, int column) const {
    const QTableWidgetItem* item = table_->item(row, column);
    return item ? item->text().toInt() : -1;
}

void StatisticsPanel::setBins(const QStringList& labels, const QString& legend) {
    table_->setVerticalHeaderLabels(QStringList(labels.mid(0, kBinCount))
                                    << tr("all") << tr("rate"));
    legend_->setText(legend);
    legend_->setVisible(!legend.isEmpty());
}

void StatisticsPanel::setFruitKind(FruitKind kind) {
    kind_ = kind;
    setStatistics(last_);
}

void StatisticsPanel::setStatistics(const SortStatistics& s) {
    last_ = s;
    auto put = [&](int r, int c, const QString& text) {
        auto* item = new QTableWidgetItem(text);
        item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
        table_->setItem(r, c, item);
    };
    for (int r = 0; r < kBinCount; ++r) {
        const ClassCounts& c = s.perClass[std::size_t(r)];
        const int v[5] = {c.tests, c.positioned, c.grasped, c.sorted, c.classified};
        for (int k = 0; k < 5; ++k)
            put(r, k, k == 4 && !s.simulated ? QStringLiteral("-") : QString::number(v[k]));
    }
    const ClassCounts t = s.total();
    auto rate = [&](int n) {
        return t.tests > 0 ? QStringLiteral("%1%").arg(100.0 * n / t.tests, 0, 'f', 1)
                           : QStringLiteral("-");
    };
    // All bins: the counts; then each as a share of the tests.
    const int all[5] = {t.tests, t.positioned, t.grasped, t.sorted, t.classified};
    for (int k = 0; k < 5; ++k)
        put(kBinCount, k, k == 4 && !s.simulated ? QStringLiteral("-") : QString::number(all[k]));
    put(kBinCount + 1, 0, QString());
    put(kBinCount + 1, 1, rate(t.positioned));
    put(kBinCount + 1, 2, rate(t.grasped));
    put(kBinCount + 1, 3, rate(t.sorted));
    put(kBinCount + 1, 4, s.simulated ? rate(t.classified) : QStringLiteral("-"));
    // By colour as measured: each stage's fruit and those sorted (in simulation, how many of
    // them were at that stage in truth); an orange's colour index.
    QString colour;
    if (s.colourMeasured > 0 && kind_ == FruitKind::Tomato) {
        QStringList stages;
        for (int k = 0; k < kTomatoStages; ++k) {
            const StageCounts& c = s.perStage[std::size_t(k)];
            if (c.fruit == 0)
                continue;
            stages << (s.simulated && c.stageKnown > 0
                           ? tr("%1 %2 (%3 sorted, stage right %4/%5)")
                                 .arg(LiveView::stageWord(TomatoStage(k)))
                                 .arg(c.fruit)
                                 .arg(c.sorted)
                                 .arg(c.stageRight)
                                 .arg(c.stageKnown)
                           : tr("%1 %2 (%3 sorted)")
                                 .arg(LiveView::stageWord(TomatoStage(k)))
                                 .arg(c.fruit)
                                 .arg(c.sorted));
        }
        colour = tr("By stage as measured: %1.").arg(stages.join(QStringLiteral("; ")));
    } else if (s.cciCount > 0) {
        colour = tr("Colour index as measured: mean %1, sd %2 over %3 fruit.")
                     .arg(s.meanCci(), 0, 'f', 1)
                     .arg(s.sdCci(), 0, 'f', 1)
                     .arg(s.cciCount);
    }
    colour_->setText(colour);
    colour_->setVisible(!colour.isEmpty());
    const double last = s.cycleTimesS.empty() ? 0 : s.cycleTimesS.back();
    summary_->setText(tr("Cycle time: last %1 s, mean %2 s, p95 %3 s.  %4 fruit/min.  Attempts "
                         "%5, skipped %6 (%8 outside every grade, %9 flagged), grasp height "
                         "correction %7 mm.")
                          .arg(last, 0, 'f', 2)
                          .arg(s.meanCycleS(), 0, 'f', 2)
                          .arg(s.percentileCycleS(95), 0, 'f', 2)
                          .arg(s.fruitPerMinute(), 0, 'f', 1)
                          .arg(s.attempts)
                          .arg(s.skipped)
                          .arg(s.graspHeightCorrectionMm, 0, 'f', 0)
                          .arg(s.outOfGrade)
                          .arg(s.flagged));
}

} // namespace sorter::ui
