// The magnitudes an input may carry, by unit. No cell lies beyond them, and
// past them the fits lose their precision: they square coordinates, so a
// length of 1e154 mm overflows and one of 1e300 mm gave inf and NaN.
#pragma once

#include <cstddef>

namespace posebudget {

// Any length or coordinate, in mm (1 km). A cell is a few metres and a
// tracker reaches 80 m; at 1 km a double still resolves 1e-10 mm.
constexpr double kMaxLengthMm = 1e6;
// Any angle, in degrees (ten turns: joint ranges and angular errors are
// far below).
constexpr double kMaxAngleDeg = 3600.0;
// Any error of a length, in mm: a distribution's parameter (a tolerance, a
// sigma), a repeatability, a noise. One metre is as large as the panel, the
// robot's links and the tracker's distance to the panel: past it a
// reference hole lies beyond its neighbours, the frames calibrate no cell,
// and the panel's errors leave the statistics' range (16 m). Tolerances are
// tenths of a millimetre; an uncalibrated robot is off by a few.
constexpr double kMaxErrorMm = 1e3;
// Any error of an angle, in degrees: half a turn (beyond it an angular
// error is a smaller one of the other sign).
constexpr double kMaxAngleErrorDeg = 180.0;
// A temperature difference, in K.
constexpr double kMaxTemperatureDeltaK = 1000.0;
// A thermal expansion coefficient, per K (metals are near 1e-5/K).
constexpr double kMaxExpansionPerK = 1e-3;

// No config or point file comes near this; it stops /dev/zero or a wrong
// path from filling the memory.
constexpr std::size_t kMaxInputFileBytes = std::size_t{64} << 20;  // 64 MiB

}  // namespace posebudget
