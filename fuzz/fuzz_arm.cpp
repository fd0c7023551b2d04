// The arm file reader: any bytes end in an arm model or a message, never a crash or a hang.
#include "FuzzInput.h"
#include "io/ArmModelFile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto arm = sorter::loadArmModel(sorter::fuzz::asFile(data, size, "arm.yaml"));
    if (!arm && arm.error().empty())
        __builtin_trap(); // a refusal always says why
    return 0;
}
