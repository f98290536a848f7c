#pragma once
/// @file
/// Scene files on disk. A scene is a directory with two files:
///
/// * `scene.json` — the sidecar: `{"format": "airhunt-scene", "version": 1, "family", "seed",
///   "size_x_m", "size_y_m", "flight_volume": {"min_xy": [x, y], "max_xy": [x, y],
///   "min_altitude_m", "max_altitude_m"}, "mesh": {"file": "mesh.bin", "vertices": N,
///   "triangles": M}, "labels": {"<label id>": "<name>", ...} (informational), "instance_labels":
///   [label of instance 0, 1, ...], "objects": [{"instance_id", "category" (name), "colour",
///   "type", "p_W": [x, y, z], "yaw_rad", "size_m": [l, w, h], "surface" (name),
///   "distractor_of", "distractor_kind"}], "hash": "<16 hex digits>"}`.
/// * `mesh.bin` — little-endian binary: 8-byte magic `AHMESH01`, uint32 version (1), uint32 0,
///   uint64 N vertices, uint64 M triangles, then float32 xyz × N, uint32 abc × M, uint16 label × M,
///   uint32 instance × M, uint8 rgb × M.
///
/// Loading checks every size, index and name and recomputes the hash; any mismatch is an error
/// naming the file and what is wrong.

#include <string>

#include "airhunt/core/status.hpp"
#include "airhunt/world/scene.hpp"

namespace airhunt::world {

inline constexpr int kSceneFormatVersion = 1;
inline constexpr const char* kSceneJsonName = "scene.json";
inline constexpr const char* kSceneMeshName = "mesh.bin";

/// Writes `scene` into directory `dir` (created if missing). Errors: kIoError naming the path.
[[nodiscard]] Status SaveScene(const Scene& scene, const std::string& dir);

/// Reads a scene directory written by SaveScene. Errors: kNotFound (missing directory or file),
/// kParseError (malformed JSON, missing key, bad value, truncated mesh, hash mismatch), each
/// naming the file and the problem.
[[nodiscard]] Result<Scene> LoadScene(const std::string& dir);

}  // namespace airhunt::world
