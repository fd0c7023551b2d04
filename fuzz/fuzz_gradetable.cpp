// The grade table reader, from a file and from text (the Grading tab's editor).
#include "FuzzInput.h"
#include "io/GradeTableFile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto table = sorter::loadGradeTable(sorter::fuzz::asFile(data, size, "grades.yaml"));
    if (!table && table.error().empty())
        __builtin_trap();
    const auto fromText = sorter::gradeTableFromYaml(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz input");
    if (bool(fromText) != bool(table))
        __builtin_trap(); // the same text reads the same either way
    return 0;
}
