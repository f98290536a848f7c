// A saved scene (`airhunt world info|render|shoot DIR`): scene.json, then "\n=====\n", then
// mesh.bin, read back by LoadScene.
#include "airhunt/world/scene_io.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = airhunt::fuzz;
  const std::vector<std::string> parts = fz::SplitParts(fz::AsString(data, size), 2);
  const std::filesystem::path dir = fz::ScratchDir() / "scene";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "scene.json", std::ios::binary | std::ios::trunc) << parts[0];
  std::ofstream(dir / "mesh.bin", std::ios::binary | std::ios::trunc) << parts[1];
  (void)airhunt::world::LoadScene(dir.string());
  return 0;
}
