// The graders (by the paper's areas, a grade table by size, or by colour and size) and the
// configuration that chooses between them.
#include "core/Grader.h"

namespace sorter {

GradeResult PaperAreaGrader::grade(const Measurement& m) const {
    // Without the sensor's pixel pitch there is no sensor area to grade by.
    if (!m.scaled)
        return {};
    const std::optional<SizeClass> c = gradeBySensorArea(m.sensorAreaMm2, t_);
    if (!c)
        return {};
    return {int(*c), colorOf(*c)};
}

std::string PaperAreaGrader::gradeName(int grade, bool) const {
    return grade >= 0 && grade < kBinCount ? toString(SizeClass(grade)) : "ungraded";
}

GradeResult GradeTableGrader::grade(const Measurement& m) const {
    if (!m.located)
        return {}; // no size in mm to grade by
    const int g = classify(m);
    if (g < 0)
        return {};
    return {g, t_.grades[std::size_t(g)].color};
}

std::string GradeTableGrader::gradeName(int grade, bool located) const {
    if (!located)
        return "ungraded";
    return grade >= 0 && grade < int(t_.grades.size()) ? t_.grades[std::size_t(grade)].name
                                                       : "out_of_grade";
}

std::string GradingConfig::validate() const {
    if (const std::string p = paper.validate(); !p.empty())
        return p;
    if (mode == GradingMode::Physical)
        return table.validate();
    return {};
}

std::unique_ptr<Grader> GradingConfig::grader() const {
    if (mode == GradingMode::Paper)
        return std::make_unique<PaperAreaGrader>(paper);
    if (table.byColour())
        return std::make_unique<ColourGrader>(table);
    return std::make_unique<DiameterTableGrader>(table);
}

} // namespace sorter
