// MakeWorldRecord (world_record.hpp) and the `world` record's round trip (format 2).
#include "airhunt/replay/world_record.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "airhunt/replay/reader.hpp"
#include "airhunt/replay/writer.hpp"
#include "airhunt/world/mesh_builder.hpp"

namespace airhunt::replay {
namespace {

using world::LabelOf;
using world::SurfaceClass;

// 40 m x 20 m: road on the west half, grass on the east half; a building yawed by 30 degrees,
// a tree and one object.
world::Scene SmallScene() {
  world::Scene s;
  s.family = "test";
  s.size_x_m = 40.0;
  s.size_y_m = 20.0;
  s.instance_labels.push_back(LabelOf(SurfaceClass::kUnknown));
  world::AddGroundRect(&s.mesh, -20, -10, 0, 10, 0.0, {LabelOf(SurfaceClass::kRoad), world::kNoInstance, {50, 50, 50}});
  world::AddGroundRect(&s.mesh, 0, -10, 20, 10, 0.0, {LabelOf(SurfaceClass::kGrass), world::kNoInstance, {20, 160, 20}});
  const std::uint32_t b = s.NewInstance(LabelOf(SurfaceClass::kBuilding));
  world::AddBoxWithTop(&s.mesh, Vec3d(10, 2, 0), M_PI / 6, Vec3d(8, 4, 12), {LabelOf(SurfaceClass::kBuilding), b, {200, 180, 160}},
                       {LabelOf(SurfaceClass::kRoof), b, {150, 40, 40}});
  const std::uint32_t t = s.NewInstance(LabelOf(SurfaceClass::kTree));
  world::AddPrism(&s.mesh, Vec3d(-10, -5, 0), 0.2, 3.0, 5, {LabelOf(SurfaceClass::kTree), t, {95, 70, 45}});
  world::AddPyramid(&s.mesh, Vec3d(-10, -5, 3.0), 2.0, 5.0, 6, {LabelOf(SurfaceClass::kTree), t, {30, 120, 35}});
  const std::uint32_t o = s.NewInstance(world::LabelOfCategory(0));
  world::AddBox(&s.mesh, Vec3d(-5, 5, 0), 0.3, Vec3d(4, 2, 1.5), {world::LabelOfCategory(0), o, {200, 20, 20}});
  world::SceneObject obj;
  obj.instance_id = o;
  obj.p_W = Vec3d(-5, 5, 0);
  obj.yaw_rad = 0.3;
  obj.size_m = Vec3d(4, 2, 1.5);
  s.objects.push_back(obj);
  return s;
}

const WorldPrimitive* Find(const WorldRecord& w, std::uint32_t id) {
  for (const WorldPrimitive& p : w.primitives) {
    if (p.instance_id == id) return &p;
  }
  return nullptr;
}

TEST(MakeWorldRecord, GroundRasterHoldsTheTerrainClasses) {
  const world::Scene scene = SmallScene();
  Result<WorldRecord> dut = MakeWorldRecord(scene, {});
  ASSERT_TRUE(dut.ok()) << dut.status().ToString();
  EXPECT_EQ(dut->nx, 40);
  EXPECT_EQ(dut->ny, 20);
  EXPECT_EQ(dut->min_xy, Vec2d(-20, -10));
  // Cell (5, 10) is at x = -14.5 (road), cell (30, 10) at x = 10.5 (grass).
  EXPECT_EQ(dut->ground_labels[10 * 40 + 5], LabelOf(SurfaceClass::kRoad));
  EXPECT_EQ(dut->ground_labels[10 * 40 + 30], LabelOf(SurfaceClass::kGrass));
  EXPECT_EQ(std::count(dut->ground_labels.begin(), dut->ground_labels.end(), 0), 0) << "every cell is covered";
  EXPECT_EQ(dut->GroundColour(LabelOf(SurfaceClass::kGrass)), (std::array<std::uint8_t, 3>{20, 160, 20}));
}

TEST(MakeWorldRecord, AYawedBuildingBecomesItsOwnBox) {
  const world::Scene scene = SmallScene();
  Result<WorldRecord> dut = MakeWorldRecord(scene, {});
  ASSERT_TRUE(dut.ok());
  ASSERT_EQ(dut->primitives.size(), 3u);
  const WorldPrimitive* b = Find(*dut, 1);
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->kind, WorldPrimitive::Kind::kBox);
  EXPECT_NEAR(b->base_W.x(), 10.0, 1e-3);
  EXPECT_NEAR(b->base_W.y(), 2.0, 1e-3);
  EXPECT_NEAR(b->size_m.z(), 12.0, 1e-3);
  // Length and width up to the box's 90-degree symmetry: 8 x 4 at 30 degrees, or 4 x 8 at -60.
  const double area = b->size_m.x() * b->size_m.y();
  EXPECT_NEAR(area, 32.0, 1e-2);
  const double folded = std::fmod(b->yaw_rad + 2.0 * M_PI, 0.5 * M_PI);
  EXPECT_NEAR(folded, M_PI / 6, 1e-3);
  EXPECT_EQ(b->rgb, (std::array<std::uint8_t, 3>{200, 180, 160}));
  EXPECT_EQ(b->top_rgb, (std::array<std::uint8_t, 3>{150, 40, 40}));
}

TEST(MakeWorldRecord, TreesAndObjectsKeepTheirShapeAndColours) {
  const world::Scene scene = SmallScene();
  Result<WorldRecord> dut = MakeWorldRecord(scene, {});
  ASSERT_TRUE(dut.ok());
  const WorldPrimitive* t = Find(*dut, 2);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->kind, WorldPrimitive::Kind::kTree);
  EXPECT_NEAR(t->base_W.head<2>().x(), -10.0, 0.3);
  EXPECT_NEAR(t->size_m.z(), 8.0, 1e-3);
  EXPECT_NEAR(t->size_m.x(), 4.0, 0.3);  // crown diameter (hexagon)
  EXPECT_EQ(t->top_rgb, (std::array<std::uint8_t, 3>{30, 120, 35}));  // crown
  EXPECT_EQ(t->rgb, (std::array<std::uint8_t, 3>{95, 70, 45}));       // trunk
  const WorldPrimitive* o = Find(*dut, 3);
  ASSERT_NE(o, nullptr);
  EXPECT_EQ(o->kind, WorldPrimitive::Kind::kObject);
  EXPECT_EQ(o->size_m, Vec3d(4, 2, 1.5));
  EXPECT_DOUBLE_EQ(o->yaw_rad, 0.3);
}

TEST(MakeWorldRecord, BadOptionsAndHugeRastersAreRefused) {
  const world::Scene scene = SmallScene();
  WorldRecordOptions o;
  o.ground_cell_m = 0.0;
  EXPECT_THAT(o.Validate(), ::testing::HasSubstr("ground_cell_m = 0"));
  EXPECT_EQ(MakeWorldRecord(scene, o).status().code(), StatusCode::kInvalidArgument);
  o = {};
  o.max_ground_cells = 100;
  Result<WorldRecord> r = MakeWorldRecord(scene, o);
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status().message(), ::testing::HasSubstr("max_ground_cells"));
}

TEST(WorldRecordFormat, RoundTripsThroughTheFile) {
  const std::string path = (std::filesystem::temp_directory_path() / "airhunt_world_record_test.replay.gz").string();
  const world::Scene scene = SmallScene();
  Result<WorldRecord> w = MakeWorldRecord(scene, {});
  ASSERT_TRUE(w.ok());
  {
    Result<ReplayWriter> dut = ReplayWriter::Open(path, ReplayHeader{});
    ASSERT_TRUE(dut.ok());
    ASSERT_TRUE(dut->Write(*w).ok());
    ASSERT_TRUE(dut->Close(EpisodeEnd{}).ok());
  }
  Result<ReplayLog> log = ReadReplay(path);
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  EXPECT_EQ(log->header.format_version, 2);
  ASSERT_TRUE(log->world.has_value());
  EXPECT_EQ(log->world->ground_labels, w->ground_labels);
  EXPECT_EQ(log->world->palette, w->palette);
  ASSERT_EQ(log->world->primitives.size(), w->primitives.size());
  for (std::size_t i = 0; i < w->primitives.size(); ++i) {
    const WorldPrimitive& a = w->primitives[i];
    const WorldPrimitive& b = log->world->primitives[i];
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_LT((a.base_W - b.base_W).norm(), 0.01);  // centimetres in the file
    EXPECT_LT((a.size_m - b.size_m).norm(), 0.01);
    EXPECT_EQ(a.rgb, b.rgb);
    EXPECT_EQ(a.top_rgb, b.top_rgb);
    EXPECT_EQ(a.label, b.label);
    EXPECT_EQ(a.instance_id, b.instance_id);
  }
  std::filesystem::remove(path);
}

TEST(WorldRecordFormat, MalformedWorldRecordsNameTheProblem) {
  const std::string header =
      R"({"type":"header","format_version":2,"airhunt_version":"x","world":{"family":"","seed":1,"size_m":0},"instruction":"i","method":"m","target":{"instance_id":0,"description":"","box":null},"start":[0,0,0,0],"config_hash":"","value_resolution_m":0.4})";
  const std::string ground = R"("ground":{"cell_m":1,"nx":2,"ny":2,"min_xy":[0,0],"rle":[3,3]})";
  const std::string end = R"({"type":"end","t":0,"outcome":"x"})";
  auto parse = [&](const std::string& world) {
    return ParseReplayText(header + "\n" + world + "\n" + end + "\n", "w.jsonl").status();
  };
  EXPECT_THAT(parse(R"({"type":"world","size":[2,2],)" + ground + R"(,"palette":[],"prims":[]})").message(),
              ::testing::HasSubstr("covers 3 cells, the raster has 4"));
  EXPECT_THAT(parse(R"({"type":"world","size":[2,2],"ground":{"cell_m":1,"nx":2,"ny":2,"min_xy":[0,0],"rle":[3,4]},"palette":[],"prims":[[7,0,0,0,1,1,1,0,0,0,0,0]]})").message(),
              ::testing::HasSubstr("kind 7"));
  EXPECT_THAT(parse(R"({"type":"world","size":[2,2],"ground":{"cell_m":1,"nx":2,"ny":2,"min_xy":[0,0],"rle":[3,4]},"palette":[],"prims":[[0,1]]})").message(),
              ::testing::HasSubstr("primitive 0"));
  // Found by fuzzing (issue 23, fuzz/corpus/replay/primitive_label_out_of_range.jsonl): a label,
  // colour or instance id beyond its integer type was cast (undefined behaviour); now an error.
  const std::string raster = R"({"type":"world","size":[2,2],"ground":{"cell_m":1,"nx":2,"ny":2,"min_xy":[0,0],"rle":[3,4]},"palette":[],"prims":)";
  EXPECT_THAT(parse(raster + R"([[0,0,0,0,1,1,1,0,0,0,72531900,0]]})").message(),
              ::testing::HasSubstr("primitive 0: rgb 0, top rgb 0, label 72531900 or instance 0 out of range"));
  EXPECT_THAT(parse(raster + R"([[0,0,0,0,1,1,1,0,-1,0,0,0]]})").message(), ::testing::HasSubstr("out of range"));
  EXPECT_THAT(parse(raster + R"([[0,0,0,0,1,1,1,0,0,0,0,1e300]]})").message(), ::testing::HasSubstr("out of range"));
  EXPECT_TRUE(parse(raster + R"([[0,0,0,0,1,1,1,0,16777215,0,65535,4294967295]]})").ok());
  const Status two = ParseReplayText(header + "\n" +
                                         R"({"type":"world","size":[2,2],"ground":{"cell_m":1,"nx":2,"ny":2,"min_xy":[0,0],"rle":[3,4]},"palette":[],"prims":[]})"
                                         "\n"
                                         R"({"type":"world","size":[2,2],"ground":{"cell_m":1,"nx":2,"ny":2,"min_xy":[0,0],"rle":[3,4]},"palette":[],"prims":[]})"
                                         "\n" + end + "\n",
                                     "w.jsonl")
                         .status();
  EXPECT_THAT(two.message(), ::testing::HasSubstr("a second world record"));
  EXPECT_THAT(two.message(), ::testing::HasSubstr("record 3"));
}

TEST(WorldRecordFormat, VersionOneFilesWithoutAWorldStillRead) {
  const std::string v1 =
      R"({"type":"header","format_version":1,"airhunt_version":"x","world":{"family":"downtown","seed":1,"size_m":0},"instruction":"i","method":"m","target":{"instance_id":0,"description":"","box":null},"start":[0,0,0,0],"config_hash":"","value_resolution_m":0.4})"
      "\n"
      R"({"type":"end","t":0,"outcome":"x"})"
      "\n";
  Result<ReplayLog> log = ParseReplayText(v1, "v1.jsonl");
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  EXPECT_EQ(log->header.format_version, 1);
  EXPECT_FALSE(log->world.has_value());
  EXPECT_EQ(log->header.world_family, "downtown");
}

}  // namespace
}  // namespace airhunt::replay
