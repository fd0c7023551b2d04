// What the records keep: one row per fruit whose test ended, the lots they belong to, and a lot's
// report. Plain values, copied across threads; times in UTC, lengths in mm.
#pragma once

#include <QByteArray>
#include <QDateTime>
#include <QString>

#include <map>
#include <optional>
#include <vector>

namespace sorter {

struct FruitRecord {
    QDateTime timeUtc;
    qint64 lotId = 0;        // filled in by the store: the open lot, or the day's default lot
    QString cell;            // the cell's name
    qint64 sequence = 0;     // per cell, from 1, in the order the tests ended
    double xMm = 0, yMm = 0; // where it lay on the table
    double diameterMm = 0, flattening = 0;
    // Colour features, where the detector measured them (none in records written before schema
    // version 3): CIELAB hue (deg) and chroma of the fruit's mean colour, and the share of its
    // surface in the profile's fruit colours.
    std::optional<double> hueDeg, chroma, colourShare;
    // The skin's colour after white balance (schema version 4): the tomato's USDA stage
    // ("green" ... "red"; null where not measured) and the colour index CCI.
    QString stage;
    std::optional<double> cci;
    QByteArray thumbnailJpeg; // the fruit as chosen (JPEG), when thumbnails are kept
    int grade = -1;           // -1: outside every grade
    QString gradeName;        // as the grade table names it ("out of grade" for -1)
    int bin = -1;             // the bin it went to (-1: none)
    // "sorted", "missed", "out_of_grade", "flagged" or "unreachable"; why, where it did not sort.
    QString outcome;
    QString reason;
    int attempts = 0;
    double cycleS = 0;
    bool simulated = false;
    std::optional<double> trueDiameterMm; // the simulation's truth
    std::optional<int> trueBin;
};

struct LotInfo {
    qint64 id = 0;
    QString name, grower, variety, note;
    QDateTime startUtc, endUtc; // end invalid while open
    bool open() const { return !endUtc.isValid(); }
};

struct LotReport {
    LotInfo lot;
    int fruit = 0;
    std::map<QString, int> perOutcome;
    std::map<QString, int> perGrade; // by grade name
    std::map<int, int> perBin;       // bin -> fruit sent there
    std::map<QString, int> missReasons;
    double diameterMin = 0, diameterMax = 0, diameterP10 = 0, diameterP50 = 0, diameterP90 = 0;
    std::vector<int> histogram; // 5 mm classes from histogramFromMm
    double histogramFromMm = 0;
    QDateTime firstUtc, lastUtc; // the first and last record
    double fruitPerMinute = 0;   // sorted fruit over the time from first to last record
};

} // namespace sorter
