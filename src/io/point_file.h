// Point lists as the shop floor exchanges them: CSV rows "id,x,y,z" in mm,
// with an optional header row (id,x,y,z or id,x_mm,y_mm,z_mm).
#pragma once

#include <string>
#include <vector>

#include "geometry/types.h"

namespace posebudget {

struct NamedPoint {
  std::string id;
  Vec3 position_mm = Vec3::Zero();
  int line = 0;  // where it was read, for messages
};

// Throws InputError naming the file and line for: a row without exactly four
// fields, an empty or duplicate id, a coordinate that is not a finite
// number or lies beyond kMaxCoordinateMm, a file without points (empty,
// /dev/null), or an unreadable file (a directory, a symbolic-link loop, no
// permission: with the reason). A leading UTF-8 byte-order mark is skipped.
std::vector<NamedPoint> ReadPointFile(const std::string& path);

}  // namespace posebudget
