// Shared plumbing of sorter-cli subcommands: argument parsing that accepts negative numbers as
// positionals, output in text or one JSON object, and the exit-code contract (0 ok, 1 failure, 2
// usage).
#pragma once

#include <QCommandLineParser>
#include <QJsonArray>
#include <QJsonObject>
#include <QString>
#include <QStringList>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace sorter::cli {

enum ExitCode { kExitOk = 0, kExitFailure = 1, kExitUsage = 2 };

class Command {
  public:
    Command(const QString& name, const QString& synopsis, const QStringList& args);

    void addOption(const QCommandLineOption& option) {
        registered_ << option;
        parser_.addOption(option);
    }
    const QCommandLineParser& parser() const { return parser_; }
    bool isSet(const QString& name) const { return parser_.isSet(name); }
    QString value(const QString& name) const { return parser_.value(name); }
    // Adds --json and --help, parses. On a usage error prints it and returns false (exit 2).
    bool parse(int minPositional, int maxPositional);
    bool json() const { return json_; }
    QStringList positional() const { return parser_.positionalArguments(); }

    // Number parsing with a usage error that names the argument.
    std::optional<double> number(const QString& text, const QString& what);
    std::optional<double> optionNumber(const QString& option, double fallback);
    // The same within a physical range [lo, hi] (`unit` for the message); outside, a usage
    // error that states the range.
    std::optional<double> number(const QString& text, const QString& what, double lo, double hi,
                                 const char* unit);
    std::optional<double> optionNumber(const QString& option, double fallback, double lo, double hi,
                                       const char* unit);

    int usageError(const QString& message);
    // A reported failure: exit 1, with "error" (and any extra keys) in the JSON.
    int failure(const QString& message, QJsonObject extra = {});
    int success(const QJsonObject& json, const QString& text);

    bool helpRequested() const { return helpRequested_; }
    // A long command: --quiet, no progress on stderr (see Progress.h). Before parse().
    void addQuiet() {
        addOption({QStringLiteral("quiet"), QStringLiteral("No progress on stderr.")});
    }
    bool quiet() const { return parser_.isSet(QStringLiteral("quiet")); }

  private:
    QString name_;
    QString synopsis_;
    QStringList args_;
    QCommandLineParser parser_;
    QList<QCommandLineOption> registered_;
    bool json_ = false;
    bool helpRequested_ = false;
};

QJsonArray toJson(const Eigen::Vector3d& v);
QJsonArray toJson(const Eigen::Vector2d& v);
QString formatNumber(double v, int precision = 6);
// The median (0 for none).
double medianOf(std::vector<double> v);

} // namespace sorter::cli
