// The sample configs/world.yaml must load into every Options struct it names, and validate.
#include <gtest/gtest.h>

#include "airhunt/sim/camera.hpp"
#include "airhunt/sim/dynamics.hpp"
#include "airhunt/sim/episode.hpp"
#include "airhunt/sim/lidar.hpp"
#include "airhunt/world/generator.hpp"

namespace airhunt::sim {
namespace {

const std::string kPath = std::string(AIRHUNT_SOURCE_DIR) + "/configs/world.yaml";

template <class T>
T Load(const char* section) {
  T o;
  const Status s = LoadOptionsFromYamlFile(kPath, &o, section);
  EXPECT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(o.Validate(), "") << section;
  return o;
}

TEST(SampleConfigTest, EverySectionLoadsAndMatchesTheDefaults) {
  const auto g = Load<world::GeneratorOptions>("generator");
  EXPECT_EQ(HashOptions(g), HashOptions(world::GeneratorOptions{}));
  EXPECT_EQ(HashOptions(Load<LidarOptions>("lidar")), HashOptions(LidarOptions{}));
  EXPECT_EQ(HashOptions(Load<CameraOptions>("camera")), HashOptions(CameraOptions{}));
  EXPECT_EQ(HashOptions(Load<DroneOptions>("drone")), HashOptions(DroneOptions{}));
  EXPECT_EQ(HashOptions(Load<SpawnOptions>("spawn")), HashOptions(SpawnOptions{}));
}

}  // namespace
}  // namespace airhunt::sim
