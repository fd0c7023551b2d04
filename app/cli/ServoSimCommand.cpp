// sorter-cli servo-sim: the simulated SSC-32 controller on a pseudo-terminal.
#include "Commands.h"

#include "CliSupport.h"
#include "Models.h"
#include "servo/ssc32/PtyServoSimulator.h"

#include <QJsonObject>

#include <csignal>
#include <cstdio>

namespace sorter::cli {
namespace {

PtyServoSimulator* gRunning = nullptr;

extern "C" void stopSimulator(int) {
    if (gRunning)
        gRunning->stop();
}

} // namespace

int runServoSim(const QStringList& args) {
    Command cmd(QStringLiteral("servo-sim"),
                QStringLiteral("sorter-cli servo-sim [--seed S] [--fault "
                               "none|drop|delay|garbage|hangup|stall] [--arm FILE] [--cell FILE] "
                               "[--json]"),
                args);
    cmd.addOption({QStringLiteral("seed"),
                   QStringLiteral("Seed of the servos' static error (default 1)."),
                   QStringLiteral("S")});
    cmd.addOption(
        {QStringLiteral("fault"),
         QStringLiteral("Fault to inject: none (default), drop (no answers), delay (answers 0.8 s "
                        "late), garbage (random bytes), hangup (closes after 3 commands), "
                        "stall (stops taking bytes after 3 commands)."),
         QStringLiteral("FAULT")});
    addArmOptions(cmd); // the servos' speeds and limits: as the cell the driver is given
    addCellOption(cmd);
    if (!cmd.parse(0, 0))
        return cmd.helpRequested() ? kExitOk : kExitUsage;
    const auto seed = cmd.optionNumber(QStringLiteral("seed"), 1);
    if (!seed)
        return kExitUsage;
    if (*seed < 0)
        return cmd.usageError(QStringLiteral("--seed must be >= 0"));
    SimFault fault = SimFault::None;
    if (cmd.isSet(QStringLiteral("fault")) &&
        !simFaultFromString(cmd.value(QStringLiteral("fault")).toStdString(), fault))
        return cmd.usageError(
            QStringLiteral("--fault must be none, drop, delay, garbage, hangup or stall"));
    int code = kExitOk;
    const auto models = armAndCellFromOptions(cmd, code);
    if (!models)
        return code;
    const CellFile& cell = models->cell;
    PtyServoSimulator sim(static_cast<std::uint64_t>(*seed), fault, cell.map);
    if (!sim.open())
        return cmd.failure(QString::fromStdString(sim.error()));
    const QString device = QString::fromStdString(sim.devicePath());
    // The path first, on a line of its own, so that scripts can read it and connect.
    cmd.success(QJsonObject{{QStringLiteral("device"), device},
                            {QStringLiteral("seed"), *seed},
                            {QStringLiteral("fault"), cmd.isSet(QStringLiteral("fault"))
                                                          ? cmd.value(QStringLiteral("fault"))
                                                          : QStringLiteral("none")}},
                device + QLatin1Char('\n'));
    gRunning = &sim;
    std::signal(SIGTERM, stopSimulator);
    std::signal(SIGINT, stopSimulator);
    const int served = sim.serve();
    gRunning = nullptr;
    return served;
}

} // namespace sorter::cli
