#pragma once
/// @file
/// Bringing a real scene: a Wavefront OBJ mesh plus a JSON label file that says what each OBJ
/// group (`o`/`g` name) or material (`usemtl` name) is. OBJ is read here, for errors with line
/// numbers: `v`, `f` with any of the v, v/t, v//n, v/t/n forms and negative indices, `o`, `g`,
/// `usemtl`; everything else is ignored. Other formats (PLY, glTF, ...) go through Assimp
/// (ImportMeshScene).
///
/// Label file:
/// @code
/// {
///   "default": "building",                  // label of groups not listed ("" = error)
///   "groups": {
///     "Ground*": {"label": "grass"},        // trailing * matches a prefix
///     "Lake":    {"label": "water"},
///     "Car_07":  {"label": "car", "colour": "red", "type": "sedan", "surface": "road"}
///   }
/// }
/// @endcode
/// A label is a surface-class name (catalog semantic.hpp) or a category name; each group with a
/// category becomes one SceneObject (its bounding box gives pose and size). Ground classes get
/// instance 0; every other group gets its own instance id.

#include <string>

#include "airhunt/core/options.hpp"
#include "airhunt/core/status.hpp"
#include "airhunt/world/scene.hpp"

namespace airhunt::world {

struct ObjImportOptions {
  double scale = 1.0;   ///< multiplies every coordinate (e.g. 0.01 for centimetres)
  bool y_up = false;    ///< the OBJ is y-up (most DCC exports): convert to z-up
  bool recentre = true; ///< move the mesh so its xy bounding box is centred on the origin
  double max_altitude_margin_m = 20.0;  ///< flight ceiling above the highest vertex
  [[nodiscard]] std::string Validate() const;
};

void VisitFields(FieldVisitor& v, ObjImportOptions& o);

/// Reads any mesh format Assimp knows (PLY, glTF/GLB, FBX, DAE, STL, ...) plus the label file into a
/// Scene, with the same label rules as the OBJ reader: a group is an Assimp node (or mesh) name,
/// the material is its material name. `.obj` files go to ImportObjScene (line-numbered errors).
/// Errors: missing files (kNotFound), a directory given as a file (kInvalidArgument), a PLY header
/// that declares more than the file holds (CheckPlyHeader), a file Assimp cannot read (kParseError
/// with its reason), a mesh with no label (kParseError naming the mesh).
[[nodiscard]] Result<Scene> ImportMeshScene(const std::string& mesh_path, const std::string& labels_path,
                                            const ObjImportOptions& options = {});

/// Checks a PLY file's header against the file's size before Assimp reads it: Assimp reserves
/// what the header declares, so 1e11 vertices in a 100-byte file grew past 3.9 GB. Each element's
/// count times its smallest entry (binary: the sizes of its scalars and list counts; ASCII: two
/// characters per value) must fit in the bytes after the header, and the header must end within
/// 64 KiB. Ok for a file that does not start with "ply". Errors: kParseError naming the file, the
/// header line and the element.
[[nodiscard]] Status CheckPlyHeader(const std::string& path);

/// The longest OBJ line ImportObjScene reads (a vertex or face line is a few dozen bytes; a
/// 10 000-vertex polygon fits). A longer line is a corrupt file, refused before it is held.
inline constexpr std::size_t kMaxObjLineBytes = std::size_t{1} << 20;

/// Reads the OBJ and the label file into a Scene (family "external"). Errors: missing files
/// (kNotFound), malformed OBJ or a line longer than kMaxObjLineBytes (kParseError with file and
/// line), malformed label file or an unknown label name (kParseError naming the group).
[[nodiscard]] Result<Scene> ImportObjScene(const std::string& obj_path, const std::string& labels_path,
                                           const ObjImportOptions& options = {});

}  // namespace airhunt::world
