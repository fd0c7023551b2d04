// Statistics panel.
#include "StatisticsPanel.h"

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
    table_ = new QTableWidget(4, 5, this);
    table_->setObjectName(QStringLiteral("statisticsTable"));
    table_->setHorizontalHeaderLabels(
        {tr("tests"), tr("positioned"), tr("grasped"), tr("sorted"), tr("classified")});
    table_->setVerticalHeaderLabels({tr("small"), tr("medium"), tr("large"), tr("rate")});
    table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    table_->verticalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table_->setSelectionMode(QAbstractItemView::NoSelection);
    table_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    table_->setFixedHeight(table_->horizontalHeader()->sizeHint().height() +
                           4 * table_->fontMetrics().height() * 3 / 2 + 8);
    layout->addWidget(table_);
    legend_ = new QLabel(this);
    legend_->setObjectName(QStringLiteral("statisticsBins"));
    legend_->setWordWrap(true);
    legend_->hide();
    layout->addWidget(legend_);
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
    table_->setVerticalHeaderLabels(QStringList(labels.mid(0, kBinCount)) << tr("rate"));
    legend_->setText(legend);
    legend_->setVisible(!legend.isEmpty());
}

void StatisticsPanel::setStatistics(const SortStatistics& s) {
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
    put(3, 0, QString::number(t.tests));
    put(3, 1, rate(t.positioned));
    put(3, 2, rate(t.grasped));
    put(3, 3, rate(t.sorted));
    put(3, 4, s.simulated ? rate(t.classified) : QStringLiteral("-"));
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
