// A simulated table with fruit on it: the ground truth the synthetic camera renders and the cell
// simulation changes (a picked fruit leaves, a new batch arrives).
#pragma once

#include "core/CameraModel.h"
#include "core/FruitGeometry.h"
#include "core/Grading.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace sorter {

enum class FruitKind { Tomato, Orange };
const char* toString(FruitKind kind); // "tomato" / "orange"
std::optional<FruitKind> fruitKindFromString(const std::string& text);

// How a fruit's skin is coloured. Plain: one colour with a faint texture. Patches: the mottled
// skin of a ripening tomato, a smooth random field over the skin deciding where each riper colour
// shows (above `levels[k]` the colour k + 1 or a riper one), as breakers and turning fruit show
// patches of yellow and pink on green. Gradient: the even change of an orange's peel, the
// colour at `ripeness` along the path through `colours` (0 the first, 3 the last), mottled a
// little.
struct SkinPattern {
    enum class Kind { Plain, Patches, Gradient };
    Kind kind = Kind::Plain;
    std::array<Rgb, 4> colours{}; // in the order of ripening: green, yellow, pink, red
    std::array<float, 3> levels{};
    float ripeness = 0;
};

// The colour of a fruit's visible skin as a camera straight above (or along `view`) sees it:
// the share of each colour class (ColourConfig's, redest first), its mean CIELAB, CCI and the
// tomato's USDA stage. The calyx or stem end is not skin.
struct SkinTruth {
    bool known = false;            // of a patterned or graded skin (a plain one has no truth)
    std::array<double, 4> share{}; // red, pink (orange), yellow, green
    double lab[3] = {0, 0, 0};
    double cci = 0;
    int stage = 0; // TomatoStage
};

struct SceneFruit {
    int id = 0;
    FruitKind kind = FruitKind::Tomato;
    Eigen::Vector2d xyMm = Eigen::Vector2d::Zero(); // centre on the table (table frame)
    double radiusMm = 30;                           // equatorial radius
    double flattening = 1.0;                        // polar / equatorial semi-axis (oblate < 1)
    Rgb color{200, 30, 25};
    double stemAngleRad = 0; // rotation of the calyx about the vertical
    std::uint64_t textureSeed = 0;
    SkinPattern skin;
    SkinTruth skinTruth; // seen from straight above

    double centreHeightMm() const { return radiusMm * flattening; }
    double diameterMm() const { return 2.0 * radiusMm; }
    Eigen::Vector3d centreTableMm() const { return {xyMm.x(), xyMm.y(), centreHeightMm()}; }
};

// Things on a table that are not fruit, as real photos show them: each must be told from fruit.
enum class DistractorKind { Banana, Leaf, Stem, Sticker, SoilClod };
const char* toString(DistractorKind kind); // "banana", "leaf", ...

struct SceneDistractor {
    DistractorKind kind = DistractorKind::Banana;
    Eigen::Vector2d xyMm = Eigen::Vector2d::Zero(); // centre of its footprint on the table
    double angleRad = 0;                            // of its long axis
    double lengthMm = 180, widthMm = 36;
    Rgb color{230, 200, 40};
    std::uint64_t seed = 0;
    // Whether table point (x, y) lies on it; its shading there (1 in the middle) when it does.
    std::optional<double> coverAt(const Eigen::Vector2d& xyMm) const;
    double boundingRadiusMm() const { return 0.5 * std::max(lengthMm, widthMm) + 2.0; }
};

// The table's surface: the synthetic camera's light neutral top, or what the real photos show.
enum class TableSurface { Plain, Concrete, Granite };
const char* toString(TableSurface surface); // "plain", "concrete", "granite"

// A ball above the table (the arm's calibration marker on its gripper): drawn matte, in one
// colour, over whatever lies below it.
struct SceneBall {
    Eigen::Vector3d centreTableMm = Eigen::Vector3d::Zero();
    double radiusMm = 10;
    Rgb color{20, 70, 210}; // a blue no fruit and no table has
};

// A part of the arm over the table (a segment with a radius: a link, a jaw, the fruit it holds),
// drawn matte in its colour over whatever lies below it.
struct SceneCapsule {
    Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
    double radiusMm = 10;
    Rgb color{96, 98, 104}; // anodised grey: no fruit's colour and not the table's
};

struct SceneLighting {
    double level = 1.0; // overall brightness factor
    double kelvin = 0; // the light's colour temperature; 0: the daylight the camera is balanced for
    Eigen::Vector2d gradientPerMm = Eigen::Vector2d::Zero(); // relative change of brightness per mm
    Eigen::Vector3d lightDirection =
        Eigen::Vector3d(0.25, 0.35, 1.0).normalized(); // towards the light
};

struct Scene {
    std::vector<SceneFruit> fruits;
    SceneLighting lighting;
    double noiseSigma = 2.0;  // sensor noise, grey levels (0-255)
    double blurSigmaPx = 0.6; // optics, px of the rendered frame
    std::uint64_t seed = 0;   // noise seed
    int nextId = 1;
    std::vector<SceneDistractor> distractors;
    TableSurface surface = TableSurface::Plain;
    bool shadows = false; // each fruit casts a soft shadow on the table, away from the light
    // Reflections of the lamp on a glossy table: (x, y, radius) in mm.
    std::vector<Eigen::Vector3d> lampReflections;
    std::vector<SceneBall> balls;
    std::vector<SceneCapsule> arm; // the arm where it really is (empty: out of the picture)
    // A neutral grey card lying on the table (mm), the white balance's reference; fruit are
    // placed clear of it.
    std::optional<Eigen::AlignedBox2d> greyCardMm;
    static constexpr double kGreyCardLevel = 128; // its sRGB level under the camera's daylight

    const SceneFruit* find(int id) const;
    bool remove(int id);
};

// What the generator draws: counts, kind and per-class diameter ranges (mm).
struct SceneSpec {
    std::uint64_t seed = 1;
    int fruits = 6;
    int touchingPairs = 0; // of the fruits, this many pairs are placed touching
    FruitKind kind = FruitKind::Tomato;
    bool mixedKinds = false;
    // Diameter ranges of the three classes; the defaults straddle the default grade thresholds
    // (50, 59 mm) with a margin and sit near the paper's areas s3, s2, s1 on the optical axis.
    double smallMinMm = 43.0, smallMaxMm = 48.0;
    double mediumMinMm = 52.0, mediumMaxMm = 57.0;
    double largeMinMm = 61.0, largeMaxMm = 68.0;
    double maxFlattening = 0.06; // flattening drawn from [1 - max, 1]
    bool varyLighting = false;   // level, gradient and light direction drawn at random
    bool varyNoise = false;      // noise and blur drawn at random
    double marginMm = 4.0;       // gap between fruit that do not touch, and to the image border
    // What the real photos show besides: distractors placed clear of the fruit (kinds in turn,
    // starting at `firstDistractor`), the table's surface, shadows, lamp reflections, and tomatoes
    // of every ripeness (green, breaker, orange, red) instead of red only.
    int distractors = 0;
    int firstDistractor = 0;
    TableSurface surface = TableSurface::Plain;
    bool shadows = false;
    int lampReflections = 0;
    bool anyRipeness = false;
    // Tomatoes of the six USDA stages in turn, with the mottled skin of each (shares of colour
    // drawn over the stage's range), and oranges from green to deep orange.
    bool varyRipeness = false;
    // The light's colour: a black body of this temperature (0: the daylight the camera is
    // balanced for), and whether each scene draws its own from 3000 - 6500 K.
    double lightKelvin = 0;
    bool varyLightColour = false;
    bool greyCard = false; // a 60 x 60 mm grey card in the view's first corner
    // Where fruit may lie besides in view (the cell simulation: within the arm's reach, clear of
    // the bins). Empty: anywhere in view.
    std::function<bool(const SceneFruit&)> placeable;
};

// The flattening the generator draws, as a detector is told it: mean and standard deviation of a
// uniform draw over [1 - maxFlattening, 1].
FlatteningPrior flatteningOf(const SceneSpec& spec);

// Places fruit fully inside the camera's view, not overlapping, touching pairs in contact.
// Deterministic for the spec (seed included).
Scene generateScene(const SceneSpec& spec, const CameraModel& camera);

// Adds fruit to an existing scene where there is room (the cell simulation's new batch).
// Returns how many were placed.
int addRandomFruit(Scene& scene, const SceneSpec& spec, const CameraModel& camera, int count);

// Adds one fruit of each listed class (0 small, 1 medium, 2 large) where there is room; the
// classes placed are removed from `classes`, those without room stay. Returns how many were placed.
int addFruitOfClasses(Scene& scene, const SceneSpec& spec, const CameraModel& camera,
                      std::vector<int>& classes);

// The part of the table the image's corners see, from table level up to `upToHeightMm` above it.
Eigen::AlignedBox2d visibleTableArea(const CameraModel& camera, double upToHeightMm);

// Whether a fruit lies on a grey card or, seen from the camera, over it: its footprint, or its top
// where the camera sees it against the table (a fruit off the axis leans outwards in the image),
// within `marginMm` of the card.
bool coversGreyCard(const SceneFruit& f, const Eigen::AlignedBox2d& card, const CameraModel& camera,
                    double marginMm);

// Where the camera sees a scene's grey card: the rectangle of whole pixels within its four corners'
// images, {x, y, width, height} (nullopt without a card, or when part of it is out of view).
std::optional<std::array<int, 4>> greyCardPixels(const Scene& scene, const CameraModel& camera);

// The class of a fruit's true diameter under a grade table (-1: outside every grade).
int trueGrade(const SceneFruit& fruit, const GradeTable& table);

} // namespace sorter
