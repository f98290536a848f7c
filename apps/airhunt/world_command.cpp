// `airhunt world ...`: generate, inspect, render and photograph procedural scenes.
#define STB_IMAGE_WRITE_STATIC  // keep stb's symbols private to this file
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/logging.hpp"
#include "airhunt/core/output_file.hpp"
#include "airhunt/sim/camera.hpp"
#include "airhunt/world/catalog.hpp"
#include "airhunt/world/generator.hpp"
#include "airhunt/world/obj_import.hpp"
#include "airhunt/world/ray_caster.hpp"
#include "airhunt/world/scene_io.hpp"
#include "airhunt/world/top_down.hpp"
#include "command.hpp"

namespace airhunt::app {
namespace {

using nlohmann::json;

void AppendPngBytes(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
}

// Encoded in memory and written with a checked write and a rename: stbi_write_png's own file
// output ignores write errors (a 0-byte PNG on /dev/full, reported as written).
Status WritePng(const std::string& path, int width, int height, const std::uint8_t* rgb) {
  std::string png;
  if (stbi_write_png_to_func(AppendPngBytes, &png, width, height, 3, rgb, width * 3) == 0) {
    return Internal(fmt::format("cannot encode PNG '{}'", path));
  }
  return WriteFileAtomically(path, png);
}

json InfoJson(const world::Scene& scene) {
  json cats = json::object();
  const auto counts = scene.CountPerCategory();
  for (int c = 0; c < world::CategoryCount(); ++c) {
    if (counts[static_cast<std::size_t>(c)] > 0) cats[std::string(world::CategoryInfoOf(c).name)] = counts[static_cast<std::size_t>(c)];
  }
  int distractors = 0;
  for (const auto& o : scene.objects) distractors += o.distractor_kind != world::DistractorKind::kNone ? 1 : 0;
  using world::LabelOf;
  using world::SurfaceClass;
  return {{"family", scene.family},
          {"seed", scene.seed},
          {"size_m", {scene.size_x_m, scene.size_y_m}},
          {"area_m2", scene.AreaM2()},
          {"vertices", scene.mesh.vertices.size()},
          {"triangles", scene.mesh.triangles.size()},
          {"objects", scene.objects.size()},
          {"distractors", distractors},
          {"category_count", cats.size()},
          {"categories", cats},
          {"buildings", scene.CountInstances(LabelOf(SurfaceClass::kBuilding))},
          {"trees", scene.CountInstances(LabelOf(SurfaceClass::kTree))},
          {"lamp_posts", scene.CountInstances(LabelOf(SurfaceClass::kLampPost))},
          {"fences", scene.CountInstances(LabelOf(SurfaceClass::kFence))},
          {"stairs", scene.CountInstances(LabelOf(SurfaceClass::kStairs))},
          {"flight_volume",
           {{"min_xy", {scene.flight_volume.min_xy.x(), scene.flight_volume.min_xy.y()}},
            {"max_xy", {scene.flight_volume.max_xy.x(), scene.flight_volume.max_xy.y()}},
            {"min_altitude_m", scene.flight_volume.min_altitude_m},
            {"max_altitude_m", scene.flight_volume.max_altitude_m}}},
          {"hash", world::HashToHex(scene.Hash())}};
}

void PrintInfo(const json& j) {
  std::cout << fmt::format("family      {}\nseed        {}\narea        {:.0f} m² ({} m × {} m)\n",
                           j["family"].get<std::string>(), j["seed"].get<std::uint64_t>(), j["area_m2"].get<double>(),
                           j["size_m"][0].get<double>(), j["size_m"][1].get<double>());
  std::cout << fmt::format("triangles   {}\nobjects     {} ({} distractors) in {} categories\n",
                           j["triangles"].get<std::size_t>(), j["objects"].get<std::size_t>(),
                           j["distractors"].get<int>(), j["category_count"].get<std::size_t>());
  std::cout << fmt::format("structures  {} buildings, {} trees, {} lamp posts, {} fences, {} stairs\n",
                           j["buildings"].get<int>(), j["trees"].get<int>(), j["lamp_posts"].get<int>(),
                           j["fences"].get<int>(), j["stairs"].get<int>());
  std::cout << "per category";
  for (const auto& [name, n] : j["categories"].items()) std::cout << fmt::format(" {}={}", name, n.get<int>());
  std::cout << fmt::format("\nhash        {}\n", j["hash"].get<std::string>());
}

Status ParsePose(const std::string& text, PoseYaw* pose) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      return InvalidArgument(fmt::format("--pose '{}': '{}' is not a number", text, item));
    }
  }
  if (v.size() != 4) return InvalidArgument(fmt::format("--pose '{}' must be x,y,z,yaw (4 numbers)", text));
  // Checked here, where the pose enters: nan, inf or 1e20 reached an Embree assertion (exit 134).
  // 100 km is far outside any scene (at most 1 km square); the yaw is an angle, not a count of turns.
  constexpr double kMaxCoordinateM = 1e5;
  constexpr double kMaxYawRad = 1e3;
  static constexpr const char* kNames[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if (!(std::abs(v[i]) <= kMaxCoordinateM)) {
      return InvalidArgument(fmt::format("--pose '{}': {} = {} must be finite and within +-{} m", text, kNames[i],
                                         v[i], kMaxCoordinateM));
    }
  }
  if (!(std::abs(v[3]) <= kMaxYawRad)) {
    return InvalidArgument(
        fmt::format("--pose '{}': yaw = {} must be finite and within +-{} rad", text, v[3], kMaxYawRad));
  }
  pose->p_W = Vec3d(v[0], v[1], v[2]);
  pose->yaw_rad = v[3];
  return Status::Ok();
}

}  // namespace

void AddWorldCommand(CLI::App& app, Action* action) {
  CLI::App* world_cmd = app.add_subcommand("world", "Generate, inspect and render simulated outdoor scenes");
  world_cmd->require_subcommand(1);

  // generate
  auto gen = std::make_shared<world::GeneratorOptions>();
  auto gen_out = std::make_shared<std::string>();
  auto gen_config = std::make_shared<std::string>();
  auto gen_json = std::make_shared<bool>(false);
  CLI::App* g = world_cmd->add_subcommand("generate", "Generate a scene of a family from a seed into a directory");
  g->add_option("--family", gen->family, "downtown, cabinlake, neighborhood or venice")->required();
  g->add_option("--seed", gen->seed, "generator seed")->required()->transform(SeedCheck());
  g->add_option("--size", gen->size_m, "side of the square scene [m] (0 = family default)");
  g->add_option("--config", *gen_config, "YAML file whose `generator:` section holds generator options (flags override it)");
  g->add_option("--out", *gen_out, "output directory")->required();
  g->add_flag("--json", *gen_json, "print the scene summary as one JSON object");
  g->callback([=] {
    *action = [=] {
      world::GeneratorOptions opts = *gen;
      if (!gen_config->empty()) {
        world::GeneratorOptions from_file;
        if (Status s = LoadOptionsFromYamlFile(*gen_config, &from_file, "generator"); !s.ok()) return ReportError(s);
        from_file.family = opts.family;
        from_file.seed = opts.seed;
        if (opts.size_m != 0.0) from_file.size_m = opts.size_m;
        opts = from_file;
      }
      SteadyClock clock;
      const double t0 = clock.NowSeconds();
      auto scene = world::GenerateScene(opts);
      if (!scene.ok()) return ReportError(scene.status());
      const double gen_s = clock.NowSeconds() - t0;
      if (Status s = world::SaveScene(*scene, *gen_out); !s.ok()) return ReportError(s);
      const std::string cfg_path = (std::filesystem::path(*gen_out) / "generator.yaml").string();
      if (std::FILE* f = std::fopen(cfg_path.c_str(), "w")) {
        const std::string yaml = DumpOptionsToYaml(opts);
        std::fwrite(yaml.data(), 1, yaml.size(), f);
        std::fclose(f);
      }
      Logger().info("generated {} seed {} in {:.2f} s -> {}", opts.family, opts.seed, gen_s, *gen_out);
      json j = InfoJson(*scene);
      j["generation_s"] = gen_s;
      j["out"] = *gen_out;
      if (*gen_json) {
        std::cout << JsonText(j) << "\n";
      } else {
        PrintInfo(j);
      }
      return kExitOk;
    };
  });

  // info
  auto info_dir = std::make_shared<std::string>();
  auto info_json = std::make_shared<bool>(false);
  CLI::App* inf = world_cmd->add_subcommand("info", "Print a scene's family, area, counts per category and hash");
  inf->add_option("dir", *info_dir, "scene directory")->required();
  inf->add_flag("--json", *info_json, "print one JSON object");
  inf->callback([=] {
    *action = [=] {
      auto scene = world::LoadScene(*info_dir);
      if (!scene.ok()) return ReportError(scene.status());
      const json j = InfoJson(*scene);
      if (*info_json) {
        std::cout << JsonText(j) << "\n";
      } else {
        PrintInfo(j);
      }
      return kExitOk;
    };
  });

  // render
  auto render_dir = std::make_shared<std::string>();
  auto render_out = std::make_shared<std::string>();
  auto render_opts = std::make_shared<world::TopDownOptions>();
  CLI::App* ren = world_cmd->add_subcommand("render", "Write a top-down semantic map (PNG) with objects marked");
  ren->add_option("dir", *render_dir, "scene directory")->required();
  ren->add_option("--out", *render_out, "output PNG file")->required();
  ren->add_option("--mpp", render_opts->metres_per_pixel, "metres per pixel")->capture_default_str();
  ren->callback([=] {
    *action = [=] {
      auto scene = world::LoadScene(*render_dir);
      if (!scene.ok()) return ReportError(scene.status());
      auto caster = world::RayCaster::Create(*scene);
      if (!caster.ok()) return ReportError(caster.status());
      auto img = world::RenderTopDown(*scene, **caster, *render_opts);
      if (!img.ok()) return ReportError(img.status());
      if (Status s = WritePng(*render_out, img->width, img->height, img->pixels.data()); !s.ok()) return ReportError(s);
      Logger().info("wrote {} ({}x{} px)", *render_out, img->width, img->height);
      return kExitOk;
    };
  });

  // shoot
  auto shoot_dir = std::make_shared<std::string>();
  auto shoot_out = std::make_shared<std::string>();
  auto shoot_pose = std::make_shared<std::string>();
  auto shoot_cam = std::make_shared<sim::CameraOptions>();
  CLI::App* sh = world_cmd->add_subcommand("shoot", "Render the three RGB-D cameras at a pose into PNG files");
  sh->add_option("dir", *shoot_dir, "scene directory")->required();
  sh->add_option("--pose", *shoot_pose, "drone pose x,y,z,yaw (metres, radians)")->required();
  sh->add_option("--out", *shoot_out, "output directory")->required();
  sh->add_option("--width", shoot_cam->width_px, "image width [px]")->capture_default_str();
  sh->add_option("--height", shoot_cam->height_px, "image height [px]")->capture_default_str();
  sh->callback([=] {
    *action = [=] {
      PoseYaw pose;
      if (Status s = ParsePose(*shoot_pose, &pose); !s.ok()) return ReportError(s);
      if (const std::string why = shoot_cam->Validate(); !why.empty()) return ReportError(InvalidArgument(why));
      auto scene = world::LoadScene(*shoot_dir);
      if (!scene.ok()) return ReportError(scene.status());
      auto caster = world::RayCaster::Create(*scene);
      if (!caster.ok()) return ReportError(caster.status());
      std::error_code ec;
      std::filesystem::create_directories(*shoot_out, ec);
      if (ec) return ReportError(IoError(fmt::format("cannot create '{}': {}", *shoot_out, ec.message())));
      const auto rig = sim::ThreeCameraRig(*shoot_cam);
      for (const auto& mount : rig) {
        const sim::CameraImage img = sim::RenderCamera(**caster, pose, mount, 0.0);
        const std::string base = (std::filesystem::path(*shoot_out) / mount.name).string();
        if (Status s = WritePng(base + "_rgb.png", img.width, img.height, img.rgb.data()); !s.ok()) return ReportError(s);
        std::vector<std::uint8_t> depth_vis(img.depth_m.size() * 3), class_vis(img.depth_m.size() * 3);
        for (std::size_t i = 0; i < img.depth_m.size(); ++i) {
          const float d = img.depth_m[i];
          const auto v = static_cast<std::uint8_t>(d <= 0.0f ? 0 : 255.0f * std::max(0.0f, 1.0f - d / 100.0f));
          depth_vis[3 * i] = depth_vis[3 * i + 1] = depth_vis[3 * i + 2] = v;
          const world::Rgb c = img.instance_id[i] == 0 && img.depth_m[i] <= 0.0f ? world::Rgb{135, 190, 235}
                                                                                 : world::SemanticColour(img.class_id[i]);
          class_vis[3 * i] = c[0];
          class_vis[3 * i + 1] = c[1];
          class_vis[3 * i + 2] = c[2];
        }
        if (Status s = WritePng(base + "_depth.png", img.width, img.height, depth_vis.data()); !s.ok()) return ReportError(s);
        if (Status s = WritePng(base + "_class.png", img.width, img.height, class_vis.data()); !s.ok()) return ReportError(s);
      }
      Logger().info("wrote front/left/right rgb, depth and class PNGs to {}", *shoot_out);
      return kExitOk;
    };
  });

  // import
  auto imp_obj = std::make_shared<std::string>();
  auto imp_labels = std::make_shared<std::string>();
  auto imp_out = std::make_shared<std::string>();
  auto imp_opts = std::make_shared<world::ObjImportOptions>();
  CLI::App* imp = world_cmd->add_subcommand(
      "import", "Turn a mesh (OBJ, PLY, glTF/GLB, ... via Assimp) plus a JSON label file into a scene directory");
  imp->add_option("--mesh,--obj", *imp_obj, "mesh file: .obj read directly, other formats through Assimp")->required();
  imp->add_option("--labels", *imp_labels, "JSON label file (see src/airhunt/world/obj_import.hpp)")->required();
  imp->add_option("--out", *imp_out, "output scene directory")->required();
  imp->add_option("--scale", imp_opts->scale, "coordinate scale factor")->capture_default_str();
  imp->add_flag("--y-up", imp_opts->y_up, "the mesh is y-up (most exports; glTF always is)");
  imp->callback([=] {
    *action = [=] {
      auto scene = world::ImportMeshScene(*imp_obj, *imp_labels, *imp_opts);
      if (!scene.ok()) return ReportError(scene.status());
      if (Status s = world::SaveScene(*scene, *imp_out); !s.ok()) return ReportError(s);
      PrintInfo(InfoJson(*scene));
      return kExitOk;
    };
  });

  // categories
  CLI::App* cats = world_cmd->add_subcommand("categories", "Print the category -> allowed surfaces table (Markdown)");
  cats->callback([action] {
    *action = [] {
      std::cout << world::CatalogMarkdownTable();
      return kExitOk;
    };
  });
}

}  // namespace airhunt::app
