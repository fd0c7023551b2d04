// sorter-cli plumbing.
#include "CliSupport.h"

#include <algorithm>

#include <QJsonArray>
#include <QJsonDocument>
#include <QRegularExpression>

#include <cmath>
#include <cstdio>

namespace sorter::cli {
namespace {

void print(FILE* stream, const QString& text) {
    const QByteArray bytes = text.toUtf8();
    std::fwrite(bytes.constData(), 1, static_cast<size_t>(bytes.size()), stream);
    std::fflush(stream);
}

bool looksLikeNegativeNumber(const QString& arg) {
    static const QRegularExpression re(QStringLiteral(R"(^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$)"));
    return re.match(arg).hasMatch();
}

} // namespace

Command::Command(const QString& name, const QString& synopsis, const QStringList& args)
    : name_(name), synopsis_(synopsis), args_(args) {
    parser_.setApplicationDescription(synopsis);
    parser_.setSingleDashWordOptionMode(QCommandLineParser::ParseAsLongOptions);
}

bool Command::parse(int minPositional, int maxPositional) {
    parser_.addOption({QStringLiteral("json"), QStringLiteral("Print one JSON object.")});
    const QCommandLineOption help({QStringLiteral("h"), QStringLiteral("help")},
                                  QStringLiteral("Show this help."));
    parser_.addOption(help);

    // QCommandLineParser would read "-33" as an option. Negative numbers that are not the value of
    // an option go after "--", keeping their order among the positionals.
    QStringList options{QStringLiteral("sorter-cli ") + name_};
    QStringList positionals;
    for (int i = 0; i < args_.size(); ++i) {
        const QString& a = args_[i];
        if (a == QLatin1String("--")) {
            positionals += args_.mid(i + 1);
            break;
        }
        if (a.startsWith(QLatin1Char('-')) && !looksLikeNegativeNumber(a)) {
            options << a;
            const QString bare = a.mid(a.startsWith(QLatin1String("--")) ? 2 : 1);
            if (!bare.contains(QLatin1Char('='))) {
                for (const QCommandLineOption& o : registered_) {
                    if (!o.names().contains(bare) || o.valueName().isEmpty())
                        continue;
                    if (i + 1 >= args_.size()) {
                        json_ = args_.contains(QLatin1String("--json"));
                        usageError(QStringLiteral("missing value for option '%1'").arg(a));
                        return false;
                    }
                    options << args_[++i];
                    break;
                }
            }
        } else {
            positionals << a;
        }
    }
    QStringList all = options;
    all << QStringLiteral("--") << positionals;

    json_ = args_.contains(QLatin1String("--json"));
    if (!parser_.parse(all))
        return usageError(parser_.errorText()), false;
    json_ = parser_.isSet(QStringLiteral("json"));
    if (parser_.isSet(help)) {
        helpRequested_ = true;
        print(stdout, parser_.helpText());
        return false;
    }
    const int n = static_cast<int>(parser_.positionalArguments().size());
    if (n < minPositional || (maxPositional >= 0 && n > maxPositional)) {
        usageError(QStringLiteral("expected %1 argument(s), got %2")
                       .arg(minPositional == maxPositional
                                ? QString::number(minPositional)
                                : QStringLiteral("%1 to %2").arg(minPositional).arg(maxPositional))
                       .arg(n));
        return false;
    }
    return true;
}

std::optional<double> Command::number(const QString& text, const QString& what) {
    bool ok = false;
    const double v = text.toDouble(&ok);
    if (!ok || !std::isfinite(v)) {
        usageError(QStringLiteral("%1 must be a number, got '%2'").arg(what, text));
        return std::nullopt;
    }
    return v;
}

std::optional<double> Command::optionNumber(const QString& option, double fallback) {
    if (!parser_.isSet(option))
        return fallback;
    return number(parser_.value(option), QStringLiteral("--") + option);
}

std::optional<double> Command::number(const QString& text, const QString& what, double lo,
                                      double hi, const char* unit) {
    const auto v = number(text, what);
    if (v && (*v < lo || *v > hi)) {
        usageError(QStringLiteral("%1 is %2; it must be within %3 to %4 %5")
                       .arg(what, text)
                       .arg(lo)
                       .arg(hi)
                       .arg(QLatin1String(unit)));
        return std::nullopt;
    }
    return v;
}

std::optional<double> Command::optionNumber(const QString& option, double fallback, double lo,
                                            double hi, const char* unit) {
    if (!parser_.isSet(option))
        return fallback;
    return number(parser_.value(option), QStringLiteral("--") + option, lo, hi, unit);
}

int Command::usageError(const QString& message) {
    print(stderr, QStringLiteral("sorter-cli %1: %2\nusage: %3\n(see sorter-cli %1 --help)\n")
                      .arg(name_, message, synopsis_));
    if (json_) {
        QJsonObject o{{QStringLiteral("error"), message}, {QStringLiteral("usage"), synopsis_}};
        print(stdout, QString::fromUtf8(QJsonDocument(o).toJson(QJsonDocument::Compact)) + '\n');
    }
    return kExitUsage;
}

int Command::failure(const QString& message, QJsonObject extra) {
    if (json_) {
        extra.insert(QStringLiteral("error"), message);
        print(stdout,
              QString::fromUtf8(QJsonDocument(extra).toJson(QJsonDocument::Compact)) + '\n');
    } else {
        print(stderr, QStringLiteral("sorter-cli %1: %2\n").arg(name_, message));
    }
    return kExitFailure;
}

int Command::success(const QJsonObject& json, const QString& text) {
    if (json_)
        print(stdout, QString::fromUtf8(QJsonDocument(json).toJson(QJsonDocument::Compact)) + '\n');
    else
        print(stdout, text);
    return kExitOk;
}

QJsonArray toJson(const Eigen::Vector3d& v) {
    return {v.x(), v.y(), v.z()};
}
QJsonArray toJson(const Eigen::Vector2d& v) {
    return {v.x(), v.y()};
}

QString formatNumber(double v, int precision) {
    if (std::abs(v) < 0.5 * std::pow(10.0, -precision))
        v = 0; // no "-0.000"
    return QString::number(v, 'f', precision);
}

double medianOf(std::vector<double> v) {
    if (v.empty())
        return 0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

} // namespace sorter::cli
