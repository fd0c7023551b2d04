// The fruit profile reader; a profile names its grade table, which is read too when it exists.
#include "FuzzInput.h"
#include "io/ProfileFile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto profile = sorter::loadProfile(sorter::fuzz::asFile(data, size, "profile.yaml"));
    if (!profile && profile.error().empty())
        __builtin_trap();
    return 0;
}
