// cell: {generate: {...}}: a cell made by planning/cell_plan.h from the
// study's robot, end effector and workpiece, read back through the same
// reader as a written cell (so it passes the same validation), and
// written as YAML for the user to pin (validate --write-cell FILE).
#pragma once

#include <string>

#include "io/config_tree.h"
#include "planning/cell_plan.h"

namespace posebudget {

// True when the cell map asks for generation.
bool IsGeneratedCell(const ConfigReader& cell);

// Reads `cell.generate`, generates the cell from `cell`'s robot, home, end
// effector and workpiece (already read), and returns the cell map it made
// (today's cell keys, marked at the generate key). A plan that cannot be
// made is a ConfigError at `generate` naming the holes out of reach or the
// occluded measurements (exit 2). *summary receives what was chosen.
ConfigNode GenerateCellConfig(const ConfigReader& cell_reader, const CellDesign& cell,
                              const InverseKinematics& ik, std::string* summary);

// A cell map as YAML (block maps, flow lists and small flow maps).
std::string CellConfigToYaml(const ConfigNode& cell, const std::string& header_comment);

}  // namespace posebudget
