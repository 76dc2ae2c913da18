// Hole lists from CAD as CSV: a workpiece's `drill_holes: {csv: ...}` and
// `reference_holes: {csv: ...}`, and the as-built deviations of its
// reference holes (`errors.reference_holes.as_built: {csv: ...}`). Paths are
// relative to the YAML file that names them. Every problem is an InputError
// "file:line:column: ..." raised before any work (see io/csv_columns.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "io/config_tree.h"
#include "optimisation/workpiece_surface.h"
#include "simulation/cell_design.h"

namespace posebudget {

// Where the rows of an imported list came from, for checks after the read
// (the surface distance) and for what `validate` prints.
struct ImportedHoleList {
  std::string key;                 // "drill_holes"
  std::string path;                // the CSV file as opened
  std::vector<SourceMark> rows;  // where each hole's row is (its x column)
  double surface_tolerance_mm = 0.0;
  std::string summary;  // "drill_holes: 1000 holes from FILE (mm, into_skin), box ..."
};

// True when the workpiece key is written as {csv: ...}.
bool IsCsvHoleList(const ConfigReader& parent, const std::string& key);

// The map {csv, units: mm | in, normals: into_skin | out_of_skin,
// x_axis: {project: [x, y, z]}, separator: ',' | ';' | tab,
// surface_tolerance_mm} at `key`. Normals come out as posebudget keeps
// them: a drill hole's Tag Z into the skin.
std::vector<DrillHole> ReadDrillHoleCsv(const ConfigReader& parent, const std::string& key,
                                        ImportedHoleList* imported);
std::vector<ReferenceHole> ReadReferenceHoleCsv(const ConfigReader& parent, const std::string& key,
                                                ImportedHoleList* imported);

// Each imported hole within its list's surface_tolerance_mm of `surface`;
// else an error at the hole's row.
void CheckHolesOnSurface(const WorkpieceSurface& surface, const ImportedHoleList& list,
                         const std::vector<Vec3>& positions_mm);

// Measured deviations (as built minus design, in the design frame O) of the
// workpiece's reference holes, by id: {csv, units, separator}; columns id,
// dx, dy, dz.
struct AsBuiltDeviation {
  std::string id;
  Vec3 deviation_mm = Vec3::Zero();
  std::string where;
};
struct AsBuiltDeviations {
  std::string path;
  std::string where;  // of the csv key, for a hole the file lacks
  std::vector<AsBuiltDeviation> holes;
};
AsBuiltDeviations ReadAsBuiltCsv(const ConfigReader& parent, const std::string& key);
// Attaches each deviation to the reference hole of its id; every hole needs
// one and every row a hole (an error naming the row or the key).
void ApplyAsBuilt(const AsBuiltDeviations& as_built, std::vector<ReferenceHole>* holes);

}  // namespace posebudget
