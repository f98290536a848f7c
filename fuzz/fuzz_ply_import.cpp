// PLY import (`airhunt world import --mesh x.ply`): the header check that runs before Assimp
// allocates what the header declares, then the import itself (with a fixed label file).
#include "airhunt/world/obj_import.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = airhunt::fuzz;
  static const std::string labels = fz::WriteScratch(
      "ply_labels.json", R"({"default": "grass", "groups": {}})");
  const std::string ply = fz::WriteScratch("mesh.ply", fz::AsString(data, size));
  if (!airhunt::world::CheckPlyHeader(ply).ok()) return 0;
  (void)airhunt::world::ImportMeshScene(ply, labels, airhunt::world::ObjImportOptions{});
  return 0;
}
