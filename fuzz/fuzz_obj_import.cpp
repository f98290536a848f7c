// OBJ import (`airhunt world import --mesh x.obj --labels y.json`): the OBJ, then "\n=====\n",
// then the label file.
#include "airhunt/world/obj_import.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = airhunt::fuzz;
  const std::vector<std::string> parts = fz::SplitParts(fz::AsString(data, size), 2);
  const std::string obj = fz::WriteScratch("mesh.obj", parts[0]);
  const std::string labels = fz::WriteScratch("labels.json", parts[1]);
  (void)airhunt::world::ImportObjScene(obj, labels, airhunt::world::ObjImportOptions{});
  return 0;
}
