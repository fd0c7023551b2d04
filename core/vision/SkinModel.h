// A fruit's skin for the synthetic camera: the colour at each point of its surface (calyx, stem
// end, the plain, mottled or graded skin, its texture), the truth of its colour as a camera sees
// it, and the ripeness drawn for a generated fruit.
#pragma once

#include "SyntheticScene.h"

#include <Eigen/Core>

#include <cstdint>
#include <random>

namespace sorter {

// Trilinear value noise in [-1, 1].
float valueNoise(float x, float y, float z, std::uint32_t seed);

// The skin's colour (BGR, 8-bit units before light) at the point s of the fruit's unit sphere
// (z up), phi around the stem; `calyx` set where s lies on the calyx or stem end instead.
Eigen::Vector3f skinAlbedo(const SceneFruit& f, const Eigen::Vector3f& s, float phi,
                           bool* calyx = nullptr);

// The truth of the skin seen along `view` (unit, from the fruit towards the camera; straight
// up by default): every point of the half of the skin that faces the camera, weighed by the area
// it shows.
SkinTruth skinTruthOf(const SceneFruit& f, const Eigen::Vector3f& view = Eigen::Vector3f::UnitZ());

// Draws the skin of a fruit of `f.kind` at a random ripeness (tomatoes: one of the six stages,
// the shares of colour over the stage's range; oranges: green to deep orange), and its truth.
void drawRipeness(SceneFruit& f, std::mt19937_64& rng, int stage = -1);

} // namespace sorter
