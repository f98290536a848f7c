// The reasoning pathway end to end on a rendered scene: camera -> CameraFrame -> simulated
// detector -> object map and keyframe sets -> VLM requests -> SimulatedVlm answers.

#include <gtest/gtest.h>

#include "airhunt/map/visibility.hpp"
#include "airhunt/map/voxel_key.hpp"
#include "airhunt/perception/keyframes.hpp"
#include "airhunt/perception/object_map.hpp"
#include "airhunt/perception/vlm_requests.hpp"
#include "airhunt/reasoning/answer_parser.hpp"
#include "airhunt/sim/camera.hpp"
#include "airhunt/sim/detector.hpp"
#include "airhunt/sim/simulated_vlm.hpp"
#include "airhunt/world/catalog.hpp"
#include "airhunt/world/mesh_builder.hpp"
#include "airhunt/world/ray_caster.hpp"

namespace airhunt::sim {
namespace {

using world::LabelOf;
using world::SurfaceClass;

// Sand with an orange 3 x 2.5 x 1.6 m tent (box-shaped here) 14 m ahead of the origin along +x,
// and a road strip behind the drone.
world::Scene BeachWithTent() {
  world::Scene s;
  s.size_x_m = s.size_y_m = 100.0;
  s.flight_volume = {Vec2d(-50, -50), Vec2d(50, 50), 0.5, 30.0};
  world::AddGroundRect(&s.mesh, -50, -50, 50, 50, 0.0, world::Paint{LabelOf(SurfaceClass::kBeach), 0, {225, 205, 150}});
  world::AddGroundRect(&s.mesh, -50, -50, -20, 50, 0.01, world::Paint{LabelOf(SurfaceClass::kRoad), 0, {70, 70, 75}});
  const int tent = *world::CategoryFromName("tent");
  world::SceneObject o;
  o.instance_id = s.NewInstance(world::LabelOfCategory(tent));
  o.category = tent;
  o.colour = "orange";
  o.type = "dome";
  o.p_W = Vec3d(14, 0, 0);
  o.size_m = Vec3d(3, 2.5, 1.6);
  o.surface = SurfaceClass::kBeach;
  world::AddBox(&s.mesh, o.p_W, 0.0, o.size_m, world::Paint{world::LabelOfCategory(tent), o.instance_id, {240, 130, 30}});
  s.objects.push_back(o);
  return s;
}

map::VisibilitySet Visible(const perception::CameraFrame& frame) {
  std::vector<Vec3f> points;
  for (int v = 0; v < frame.height(); v += 2) {
    for (int u = 0; u < frame.width(); u += 2) {
      if (std::optional<Vec3d> p = frame.Unproject(u, v)) points.push_back(p->cast<float>());
    }
  }
  return map::VisibilityFromPoints(map::VoxelGeometry(0.4), points);
}

TEST(PerceptionPipelineTest, RenderedTentIsDetectedPlacedFusedAndVerified) {
  const world::Scene scene = BeachWithTent();
  auto caster = std::move(world::RayCaster::Create(scene)).value();
  CameraOptions camera;
  camera.shadows = false;
  const std::array<CameraMount, 3> rig = ThreeCameraRig(camera);

  SimulatedDetectorOptions detector_options;
  detector_options.max_detection_probability = 1.0;
  detector_options.lookalike_rate = 0.0;
  detector_options.surface_confusion_rate = 0.0;
  detector_options.hallucination_rate = 0.0;
  SimulatedDetector detector(scene, detector_options, 1);
  perception::ObjectMap objects;
  perception::CoverageKeyframeOptions coverage_options;
  coverage_options.capacity = 3;
  perception::CoverageKeyframeSet coverage(coverage_options);
  perception::TaskKeyframeOptions task_options;
  task_options.capacity = 2;
  perception::TaskKeyframeSet task(task_options);
  SimulatedVlmOptions vlm_options;
  vlm_options.p_correct = 1.0;
  Result<AffinityTable> affinity = LoadAffinityTableFile(std::string(AIRHUNT_SOURCE_DIR) + "/data/affinity/affinity.yaml");
  ASSERT_TRUE(affinity.ok()) << affinity.status().ToString();
  SimulatedVlm vlm(vlm_options, 5, BuildAppearanceTable(scene), *affinity);
  const std::string instruction = "the orange tent on the beach";

  Result<reasoning::Task0Answer> top_k = reasoning::ParseTask0Answer(
      vlm.Answer(reasoning::Task0Request{instruction, 3}, 0.0, {}).raw_text, reasoning::Task0Request{instruction, 3});
  ASSERT_TRUE(top_k.ok());
  task.SetTargetCategories(top_k->categories);

  std::vector<perception::CoverageKeyframe> coverage_batch;
  std::vector<perception::TaskKeyframe> task_batch;
  std::uint64_t frame_id = 0;
  // The drone sidesteps to the left past the tent, 4 poses, three cameras each.
  for (int step = 0; step < 4; ++step) {
    const PoseYaw X_WB{Vec3d(0, 0.8 * step, 3.0), 0.0};
    for (const CameraImage& image : RenderRig(*caster, X_WB, rig, 0.2 * step)) {
      const perception::CameraFrame frame = ToCameraFrame(image);
      ++frame_id;
      Result<std::vector<perception::Detection>> detections = detector.Detect(frame, top_k->categories);
      ASSERT_TRUE(detections.ok()) << detections.status().ToString();
      const perception::IntegrateResult integrated = objects.Integrate(*detections, frame, frame_id);
      perception::TaskOffer t = task.Offer(frame_id, frame, *detections, integrated.object_ids);
      if (!t.batch.empty() && task_batch.empty()) task_batch = std::move(t.batch);
      perception::CoverageOffer c = coverage.Offer(frame_id, frame, Visible(frame));
      if (!c.batch.empty() && coverage_batch.empty()) coverage_batch = std::move(c.batch);
    }
  }

  // One tent, seen from every front-camera frame, fused into one object near the tent.
  ASSERT_EQ(objects.OfCategory("tent").size(), 1u);
  const perception::MapObject& tent = *objects.OfCategory("tent").front();
  EXPECT_EQ(tent.observations, 4);
  // The median of the visible surface points lies on the front face / top, within the box.
  EXPECT_LT((tent.p_W - scene.objects[0].Center()).norm(), 2.0);

  // Coverage: the three cameras of the first pose see disjoint ground, so the set fills at once.
  ASSERT_EQ(coverage_batch.size(), 3u);
  const reasoning::Task1Request r1 = perception::MakeTask1Request(instruction, coverage_batch);
  ASSERT_TRUE(reasoning::ValidateRequest(r1).ok());
  Result<reasoning::Task1Answer> values = reasoning::ParseTask1Answer(vlm.Answer(r1, 1.0, {}).raw_text, r1);
  ASSERT_TRUE(values.ok());
  // The front camera shows the tent itself.
  EXPECT_GE(values->values[0], 0.6);

  // Every front frame shows the same single object, so better views replaced the kept keyframe
  // instead of filling the set: it holds one keyframe until its timeout; take it now.
  ASSERT_TRUE(task_batch.empty());
  task_batch = task.Flush();
  ASSERT_EQ(task_batch.size(), 1u);
  const reasoning::Task2Request r2 = perception::MakeTask2Request(instruction, task_batch);
  ASSERT_TRUE(reasoning::ValidateRequest(r2).ok()) << reasoning::ValidateRequest(r2).ToString();
  Result<reasoning::Task2Answer> verified = reasoning::ParseTask2Answer(vlm.Answer(r2, 2.0, {}).raw_text, r2);
  ASSERT_TRUE(verified.ok());
  EXPECT_TRUE(verified->found);
  EXPECT_EQ(verified->object_id, tent.id);
}

}  // namespace
}  // namespace airhunt::sim
