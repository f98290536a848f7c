#pragma once
/// @file
/// The world's geometry for a replay (the `world` record, format 2): the ground's semantic classes
/// as a raster and every structure (building, tree, fence, lamp post, object) as a box or a tree
/// primitive with its semantic colour. The viewer and the figures draw the world from it, so a
/// replay stays readable when the world generator changes.

#include <string>

#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/replay/records.hpp"
#include "airhunt/world/scene.hpp"

namespace airhunt::replay {

struct WorldRecordOptions {
  /// Ground raster cell edge [m]. 1 m keeps sidewalks and paths (2-3 m wide) visible; a 750 m
  /// scene is 562 500 cells, a few kB once run-length coded (ground classes come in rectangles).
  double ground_cell_m = 1.0;
  int max_ground_cells = 4'000'000;
  [[nodiscard]] std::string Validate() const;
};
void VisitFields(FieldVisitor& v, WorldRecordOptions& o);

/// Ground: each cell gets the label of the highest terrain triangle (instance 0) over its centre.
/// Structures: one primitive per instance (the smallest-area yawed box around its vertices;
/// trees as trunk-and-crown primitives); the scene's objects as yawed boxes from their attributes.
/// Errors: invalid options, a raster above max_ground_cells (kInvalidArgument).
[[nodiscard]] Result<WorldRecord> MakeWorldRecord(const world::Scene& scene, const WorldRecordOptions& options = {});

}  // namespace airhunt::replay
