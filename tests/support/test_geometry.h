// Random geometry for invariant suites: every fit recovers the exact truth
// over many random cases, not one. The generator is an explicit, seeded
// object, never global.
#pragma once

#include <random>

#include "geometry/types.h"

namespace posebudget::testing {

using Rng = std::mt19937_64;

double UniformReal(Rng& rng, double lo, double hi);
Vec3 RandomUnitVector(Rng& rng);
Mat3 RandomRotation(Rng& rng);
// Rotation uniform over SO(3), translation uniform in a cube of half-width
// `translation_range_mm`.
Pose RandomPose(Rng& rng, double translation_range_mm);

}  // namespace posebudget::testing
