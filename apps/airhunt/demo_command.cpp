// `airhunt demo` (what `make demo` runs): one default episode with the simulated VLM, a readable
// summary, and a top-down PNG of the flown trajectory over the world.
#define STB_IMAGE_WRITE_STATIC  // keep stb's symbols private to this file
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "airhunt/core/logging.hpp"
#include "airhunt/mission/episode_runner.hpp"
#include "airhunt/world/generator.hpp"
#include "airhunt/world/ray_caster.hpp"
#include "airhunt/world/top_down.hpp"
#include "command.hpp"

namespace airhunt::app {
namespace {

struct DemoFlags {
  std::string family = "neighborhood";
  std::uint64_t seed = 3;
  /// Demo world side [m]: smaller than the family's default so `make demo` stays well under a minute.
  double size_m = 160.0;
  std::string method = "airhunt";
  std::string figure = "airhunt_demo.png";
  double time_limit_s = 200.0;  // episodes run at ~25-45x real time: `make demo` stays within ~10 s
};

void DrawDisc(world::RgbImage* img, int cx, int cy, int r, const world::Rgb& c) {
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (dx * dx + dy * dy <= r * r) img->Set(cx + dx, cy + dy, c);
}

int RunDemo(const DemoFlags& flags) {
  Result<mission::Method> method = mission::ParseMethod(flags.method);
  if (!method.ok()) return ReportError(method.status().WithContext("--method"));
  mission::MissionConfig config;
  config.world.family = flags.family;
  config.world.seed = flags.seed;
  config.world.size_m = flags.size_m;
  config.mission.sim_time_limit_s = flags.time_limit_s;
  config.sim.spawn.min_distance_to_target_m = 25.0;
  config.sim.spawn.max_distance_to_target_m = 60.0;
  Result<world::Scene> scene = world::GenerateScene(config.world);
  if (!scene.ok()) return ReportError(scene.status());
  Result<std::unique_ptr<world::RayCaster>> caster = world::RayCaster::Create(*scene);
  if (!caster.ok()) return ReportError(caster.status());

  mission::EpisodeSpec spec;
  spec.family = flags.family;
  spec.world_seed = flags.seed;
  spec.run_seed = flags.seed;
  spec.method = *method;
  mission::RunHooks hooks;
  hooks.cached_scene = &*scene;
  hooks.cached_caster = caster->get();
  Result<mission::EpisodeResult> run = mission::RunEpisode(spec, config, hooks);
  if (!run.ok()) return ReportError(run.status());
  const mission::EpisodeResult& r = *run;

  std::printf("AirHunt demo: one episode in a %s world (seed %llu, %.0f m x %.0f m), method %s\n", flags.family.c_str(),
              static_cast<unsigned long long>(flags.seed), scene->size_x_m, scene->size_y_m, r.method.c_str());
  std::printf("  instruction   \"%s\"\n", r.instruction.c_str());
  std::printf("  target        object %u, %s\n", r.target_id, r.target_description.c_str());
  std::printf("  outcome       %s (%s)\n", r.success ? "SUCCESS: stopped within 5 m of the target" : "failure",
              mission::FailureReasonName(r.failure));
  std::printf("  flight        %.1f s, %.1f m flown (straight-line bound %.1f m), SPL %.3f, DTG %.1f m\n",
              r.flight_time_s, r.path_length_m, r.shortest_path_m, r.spl, r.dtg_m);
  std::printf("  VLM           %d queries (simulated, answered while the drone kept flying)\n", r.vlm_queries);
  std::printf("  speed         %.1fx real time (%.2f s of wall time)\n", r.sim_speed, r.wall_time_s);
  std::printf("  timings [ms]  value map %.3f, frontiers %.3f, tour %.3f, trajectory %.3f (medians)\n",
              r.timing_ms.at("value_map"), r.timing_ms.at("frontier_viewpoint"), r.timing_ms.at("global_tour"),
              r.timing_ms.at("trajectory"));

  // Figure: world top-down, trajectory red, start blue, target green.
  world::TopDownOptions td;
  td.metres_per_pixel = 0.5;
  Result<world::RgbImage> img = world::RenderTopDown(*scene, **caster, td);
  if (!img.ok()) return ReportError(img.status());
  auto to_px = [&](const Vec3d& p) {
    const int x = static_cast<int>(std::floor((p.x() + 0.5 * scene->size_x_m) / td.metres_per_pixel));
    const int y = img->height - 1 - static_cast<int>(std::floor((p.y() + 0.5 * scene->size_y_m) / td.metres_per_pixel));
    return std::pair<int, int>{x, y};
  };
  for (const mission::TrajectorySample& s : r.trajectory) {
    const auto [x, y] = to_px(s.pose_W.p_W);
    DrawDisc(&*img, x, y, 1, {220, 30, 30});
  }
  if (const world::SceneObject* t = scene->FindObject(r.target_id)) {
    const auto [x, y] = to_px(t->p_W);
    DrawDisc(&*img, x, y, 4, {20, 200, 40});
  }
  const auto [sx, sy] = to_px(r.start_W.p_W);
  DrawDisc(&*img, sx, sy, 4, {30, 60, 230});
  if (stbi_write_png(flags.figure.c_str(), img->width, img->height, 3, img->pixels.data(), img->width * 3) == 0) {
    return ReportError(IoError("cannot write PNG '" + flags.figure + "'"));
  }
  std::printf("  figure        %s (trajectory red, start blue, target green)\n", flags.figure.c_str());
  return kExitOk;
}

}  // namespace

void AddDemoCommand(CLI::App& app, Action* action) {
  auto flags = std::make_shared<DemoFlags>();
  CLI::App* cmd = app.add_subcommand("demo", "Run the demo: one episode with the simulated VLM, a summary and a PNG figure");
  cmd->add_option("--world", flags->family, "world family")->capture_default_str();
  cmd->add_option("--seed", flags->seed, "world and run seed")->capture_default_str();
  cmd->add_option("--size", flags->size_m, "world side [m]")->capture_default_str();
  cmd->add_option("--method", flags->method, "method name")->capture_default_str();
  cmd->add_option("--figure", flags->figure, "PNG figure path")->capture_default_str();
  cmd->add_option("--time-limit", flags->time_limit_s, "simulated-time limit [s]")->capture_default_str();
  cmd->callback([action, flags] { *action = [flags] { return RunDemo(*flags); }; });
}

}  // namespace airhunt::app
