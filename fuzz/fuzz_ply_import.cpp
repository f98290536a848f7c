// PLY import (`airhunt world import --mesh x.ply`): the header check that runs before Assimp
// allocates what the header declares, then the import itself (with a fixed label file).
#include "airhunt/world/obj_import.hpp"
#include "fuzz_input.hpp"

// LeakSanitizer: Debian's Assimp 5.2.5 PLY reader leaks the aiMesh it is filling (1 320 bytes,
// plus its vertex array) when a body ends before the element counts its header declares (found
// by this target, 2026-12-22: an ASCII body with a garbled vertex line and 2 of 4 faces). The
// memory is Assimp's own (ImportMeshScene holds the scene through Assimp::Importer), so only
// leaks allocated inside libassimp are ignored; crashes, hangs and out-of-memory inside it, and
// leaks anywhere else, are still findings. (CheckPlyHeader now refuses that ASCII input before
// Assimp reads it; a binary body is only checked for size.)
extern "C" const char* __lsan_default_suppressions();
extern "C" const char* __lsan_default_suppressions() { return "leak:libassimp.so\n"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = airhunt::fuzz;
  static const std::string labels = fz::WriteScratch(
      "ply_labels.json", R"({"default": "grass", "groups": {}})");
  const std::string ply = fz::WriteScratch("mesh.ply", fz::AsString(data, size));
  if (!airhunt::world::CheckPlyHeader(ply).ok()) return 0;
  (void)airhunt::world::ImportMeshScene(ply, labels, airhunt::world::ObjImportOptions{});
  return 0;
}
