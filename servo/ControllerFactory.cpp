// The table of controller kinds and the factory over it.
#include "servo/ControllerFactory.h"

#include "servo/ssc32/SimulatedServoController.h"
#include "servo/ssc32/Ssc32Controller.h"

#include <QMutex>
#include <QMutexLocker>
#include <QStringList>

namespace sorter {
namespace {

std::unique_ptr<ServoController> makeSsc32(const ControllerSpec& spec) {
    Ssc32Settings s;
    s.portName = spec.port;
    s.baudRate = spec.baudRate;
    s.map = spec.map;
    const QVariantMap& o = spec.options;
    s.raisePriority = o.value(QStringLiteral("raise_priority"), s.raisePriority).toBool();
    s.replyTimeoutMs = o.value(QStringLiteral("reply_timeout_ms"), s.replyTimeoutMs).toInt();
    s.writeTimeoutMs = o.value(QStringLiteral("write_timeout_ms"), s.writeTimeoutMs).toInt();
    s.pollIntervalMs = o.value(QStringLiteral("poll_interval_ms"), s.pollIntervalMs).toInt();
    s.moveMarginMs = o.value(QStringLiteral("move_margin_ms"), s.moveMarginMs).toInt();
    return std::make_unique<Ssc32Controller>(s);
}

std::unique_ptr<ServoController> makeSimulated(const ControllerSpec& spec) {
    auto c = std::make_unique<SimulatedServoController>(spec.map, spec.seed, spec.servoErrorDeg);
    c->setTimeScale(spec.timeScale);
    if (spec.startPulses)
        c->holdAt(*spec.startPulses);
    return c;
}

// The built-in kinds: one line each.
std::vector<ControllerKind> builtInKinds() {
    return {
        {QStringLiteral("simulated"),
         QStringLiteral("simulated SSC-32 in this process (the servos' static error included)"),
         false, true, makeSimulated},
        {QStringLiteral("ssc32"), QStringLiteral("Lynxmotion SSC-32 / SSC-32U on a serial port"),
         true, false, makeSsc32},
    };
}

QMutex& kindsMutex() {
    static QMutex m;
    return m;
}

std::vector<ControllerKind>& kinds() {
    static std::vector<ControllerKind> k = builtInKinds();
    return k;
}

} // namespace

std::vector<ControllerKind> controllerKinds() {
    QMutexLocker lock(&kindsMutex());
    return kinds();
}

std::optional<ControllerKind> controllerKind(const QString& name) {
    QMutexLocker lock(&kindsMutex());
    for (const ControllerKind& k : kinds())
        if (k.name == name)
            return k;
    return std::nullopt;
}

void registerControllerKind(const ControllerKind& kind) {
    QMutexLocker lock(&kindsMutex());
    for (ControllerKind& k : kinds())
        if (k.name == kind.name) {
            k = kind;
            return;
        }
    kinds().push_back(kind);
}

Result<std::unique_ptr<ServoController>> makeController(const ControllerSpec& spec) {
    using R = Result<std::unique_ptr<ServoController>>;
    const std::optional<ControllerKind> kind = controllerKind(spec.kind);
    if (!kind) {
        QStringList names;
        for (const ControllerKind& k : controllerKinds())
            names << k.name;
        return R::failure(QStringLiteral("no controller kind '%1': the kinds are %2")
                              .arg(spec.kind, names.join(QStringLiteral(", ")))
                              .toStdString());
    }
    if (kind->onPort && spec.port.isEmpty())
        return R::failure(QStringLiteral("the %1 controller needs a serial port: name one "
                                         "(/dev/ttyUSB0)")
                              .arg(spec.kind)
                              .toStdString());
    if (const std::string bad = spec.map.validate(); !bad.empty())
        return R::failure("the servo map is unusable: " + bad);
    std::unique_ptr<ServoController> made = kind->make(spec);
    if (!made)
        return R::failure(QStringLiteral("the %1 controller could not be built from these "
                                         "settings: check the port and the options")
                              .arg(spec.kind)
                              .toStdString());
    return R::success(std::move(made));
}

} // namespace sorter
