#include "ProfileChooser.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalBlocker>

namespace sorter::ui {

ProfileChooser::ProfileChooser(QWidget* parent) : QWidget(parent) {
    profile_ = new QComboBox(this);
    profile_->setObjectName(QStringLiteral("profile"));
    profile_->setPlaceholderText(tr("(none: the grading as set here)"));
    auto* save = new QPushButton(tr("Save as..."), this);
    save->setObjectName(QStringLiteral("saveProfile"));
    auto* row = new QHBoxLayout(this);
    row->setContentsMargins(0, 0, 0, 0);
    row->addWidget(profile_, 1);
    row->addWidget(save);
    connect(profile_, &QComboBox::activated, this,
            [this](int i) { emit profileRequested(profile_->itemData(i).toString()); });
    connect(save, &QPushButton::clicked, this, [this] {
        bool ok = false;
        const QString name =
            QInputDialog::getText(this, tr("Save profile"), tr("Profile name (e.g. tomato):"),
                                  QLineEdit::Normal, profile_->currentText(), &ok)
                .trimmed();
        if (ok && !name.isEmpty())
            emit saveRequested(name);
    });
}

void ProfileChooser::setProfiles(const std::vector<std::pair<std::string, std::string>>& profiles,
                                 const QString& current) {
    const QSignalBlocker block(profile_);
    profile_->clear();
    for (const auto& [name, path] : profiles)
        profile_->addItem(QString::fromStdString(name), QString::fromStdString(path));
    profile_->setCurrentIndex(profile_->findText(current));
}

} // namespace sorter::ui
