// The cell file reader (arm, servo map, table, bins, camera mount).
#include "FuzzInput.h"
#include "core/ArmModel.h"
#include "io/CellFile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto cell = sorter::loadCellFile(sorter::fuzz::asFile(data, size, "cell.yaml"),
                                           sorter::ArmModel::paper());
    if (!cell && cell.error().empty())
        __builtin_trap();
    return 0;
}
