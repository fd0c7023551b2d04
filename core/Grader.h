// Grading apart from detection: the detector measures a fruit (where, how large, its shape and
// colour), a Grader maps that measurement to a grade and the bin it goes to. The paper's sensor
// area thresholds and a table of diameters are two graders; a colour grader is a third. One
// GradingConfig value says which, and travels as a whole (profile, settings, window, loop).
#pragma once

#include "core/Grading.h"

#include <memory>
#include <string>

namespace sorter {

// What a grader may look at: the detector's measurement of one fruit.
struct Measurement {
    bool located = false;          // on the table, in mm (false: no size in mm)
    bool scaled = true;            // the camera is calibrated (false: pixels only, no sensor area)
    double diameterMm = 0;         // equatorial
    double sensorAreaMm2 = 0;      // the paper's S = N dx dy
    double flattening = 1;         // centre height over equatorial radius
    double hueDeg = 0, chroma = 0; // CIELAB of the mean colour
    // Its skin's colour after white balance: measured or not, the USDA stage (0 green ... 5 red)
    // and the citrus colour index.
    bool colourMeasured = false;
    int stage = 0;
    double cci = 0;
};

struct GradeResult {
    int grade = -1; // -1: no grade (outside every grade, or not measurable)
    Rgb colour = kUngradedColor;
};

class Grader {
  public:
    virtual ~Grader() = default;
    virtual GradeResult grade(const Measurement& m) const = 0;
    // The bin (0-based) a fruit of this grade goes to; -1 for no grade.
    virtual int binOf(int grade) const = 0;
    // "small", "Class I 57-67"...; "ungraded" when the fruit cannot be measured, "out_of_grade"
    // when it falls outside every grade.
    virtual std::string gradeName(int grade, bool located) const = 0;
    virtual int gradeCount() const = 0;
};

// The paper's eq. (19): S < G small, G <= S <= M medium, S > M large; each class its own bin.
class PaperAreaGrader final : public Grader {
  public:
    explicit PaperAreaGrader(const PaperThresholds& t) : t_(t) {}
    GradeResult grade(const Measurement& m) const override;
    int binOf(int grade) const override { return binOfClass(grade); }
    // Each size class is its own bin.
    static int binOfClass(int grade) { return grade >= 0 && grade < kBinCount ? grade : -1; }
    std::string gradeName(int grade, bool located) const override;
    int gradeCount() const override { return kBinCount; }

  private:
    PaperThresholds t_;
};

// Through a grade table (each grade its range, colour and bin), by what `classify` reads of the
// measurement; nothing without a size in mm.
class GradeTableGrader : public Grader {
  public:
    explicit GradeTableGrader(const GradeTable& t) : t_(t) {}
    GradeResult grade(const Measurement& m) const override;
    int binOf(int grade) const override { return t_.binOf(grade); }
    std::string gradeName(int grade, bool located) const override;
    int gradeCount() const override { return int(t_.grades.size()); }

  protected:
    // The grade of the table that holds the fruit, or -1.
    virtual int classify(const Measurement& m) const = 0;
    GradeTable t_;
};

// By equatorial diameter.
class DiameterTableGrader final : public GradeTableGrader {
  public:
    using GradeTableGrader::GradeTableGrader;

  private:
    int classify(const Measurement& m) const override { return t_.classify(m.diameterMm); }
};

// By colour, and by size where a grade gives one: the grade table's colour ranges (USDA tomato
// stages, or orange CCI ranges) with its diameter ranges. A fruit whose colour could not be
// measured is of no grade that asks for one.
class ColourGrader final : public GradeTableGrader {
  public:
    using GradeTableGrader::GradeTableGrader;

  private:
    int classify(const Measurement& m) const override {
        return t_.classify(m.diameterMm, m.colourMeasured, m.stage, m.cci);
    }
};

struct GradingConfig {
    GradingMode mode = GradingMode::Paper;
    PaperThresholds paper;
    GradeTable table = GradeTable::threeClass();

    std::string validate() const; // empty when usable
    // The grader this configuration describes.
    std::unique_ptr<Grader> grader() const;
    // As the grader does, without building one (no copy of the table).
    int binOf(int grade) const {
        return mode == GradingMode::Paper ? PaperAreaGrader::binOfClass(grade) : table.binOf(grade);
    }
};

} // namespace sorter
