// The fruit profiles to choose from, and Save as... for the grading in use.
#pragma once

#include <QWidget>

#include <string>
#include <utility>
#include <vector>

class QComboBox;

namespace sorter::ui {

class ProfileChooser : public QWidget {
    Q_OBJECT
  public:
    explicit ProfileChooser(QWidget* parent = nullptr);
    // The profiles to offer, (name, path); `current` is selected (none if it is not there).
    void setProfiles(const std::vector<std::pair<std::string, std::string>>& profiles,
                     const QString& current);

  signals:
    void profileRequested(const QString& path);
    void saveRequested(const QString& name);

  private:
    QComboBox* profile_ = nullptr;
};

} // namespace sorter::ui
