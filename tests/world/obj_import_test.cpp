#include "airhunt/world/obj_import.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "airhunt/world/ray_caster.hpp"

namespace airhunt::world {
namespace {

namespace fs = std::filesystem;

class ObjImportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("airhunt_obj_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    // A 20 m square of ground (z = 0) and a 1 m cube "Box_1" standing on it at (12, 12).
    Write("scene.obj",
          "# test\n"
          "o Ground\n"
          "v 0 0 0\nv 20 0 0\nv 20 20 0\nv 0 20 0\n"
          "f 1 2 3 4\n"
          "o Box_1\n"
          "v 11.5 11.5 0\nv 12.5 11.5 0\nv 12.5 12.5 0\nv 11.5 12.5 0\n"
          "v 11.5 11.5 1\nv 12.5 11.5 1\nv 12.5 12.5 1\nv 11.5 12.5 1\n"
          "f 9/1 10/1 11/1 12/1\n"
          "f -8//1 -7//1 -3//1 -4//1\n");
    Write("labels.json",
          R"({"default": "", "groups": {"Ground": "grass", "Box*": {"label": "trash_bin", "colour": "green", "surface": "grass"}}})");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Write(const std::string& name, const std::string& text) const { std::ofstream(dir_ / name) << text; }
  std::string P(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// The fixture's one object: a green trash bin, recentred from (12, 12) to (2, 2) because the
// 20 m ground square spans [-10, 10] after recentring, 1 m tall, whose top a ray from 5 m hits.
void ExpectRecentredGreenBin(const Scene& s, double tolerance_m) {
  ASSERT_EQ(s.objects.size(), 1u);
  const SceneObject& bin = s.objects[0];
  EXPECT_EQ(bin.Describe(), "green trash_bin on grass");
  EXPECT_NEAR(bin.p_W.x(), 2.0, tolerance_m);
  EXPECT_NEAR(bin.p_W.y(), 2.0, tolerance_m);
  EXPECT_NEAR(bin.size_m.z(), 1.0, tolerance_m);
  auto caster = RayCaster::Create(s);
  ASSERT_TRUE(caster.ok());
  Ray down;
  down.origin_W = Vec3f(2.0f, 2.0f, 5.0f);
  down.direction_W = -Vec3f::UnitZ();
  const RayHit h = (*caster)->Cast(down);
  EXPECT_EQ(h.instance, bin.instance_id);
  EXPECT_NEAR(h.distance_m, 4.0f, 1e-4f);
}

TEST_F(ObjImportTest, ImportsGroupsAsSurfacesAndObjects) {
  auto s = ImportObjScene(P("scene.obj"), P("labels.json"));
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->family, "external");
  EXPECT_EQ(s->mesh.TriangleCount(), 2u + 2u + 2u);
  EXPECT_DOUBLE_EQ(s->size_x_m, 20.0);
  ExpectRecentredGreenBin(*s, 1e-6);
  auto caster = RayCaster::Create(*s);
  ASSERT_TRUE(caster.ok());
  Ray down;
  down.direction_W = -Vec3f::UnitZ();
  down.origin_W = Vec3f(-5.0f, -5.0f, 5.0f);
  EXPECT_EQ((*caster)->Cast(down).label, LabelOf(SurfaceClass::kGrass));
}

TEST_F(ObjImportTest, UnlabelledGroupWithoutDefaultIsAnError) {
  Write("labels.json", R"({"groups": {"Ground": "grass"}})");
  const auto s = ImportObjScene(P("scene.obj"), P("labels.json"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("group 'Box_1'"), std::string::npos) << s.status().message();
}

TEST_F(ObjImportTest, UnknownLabelNameIsNamed) {
  Write("labels.json", R"({"groups": {"Ground": "lava"}})");
  const auto s = ImportObjScene(P("scene.obj"), P("labels.json"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("'lava'"), std::string::npos) << s.status().message();
}

TEST_F(ObjImportTest, BadFaceNamesFileAndLine) {
  Write("bad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 9\n");
  const auto s = ImportObjScene(P("bad.obj"), P("labels.json"));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kParseError);
  EXPECT_NE(s.status().message().find("line 4"), std::string::npos) << s.status().message();
  EXPECT_NE(s.status().message().find("'9'"), std::string::npos);
}

// Regression (issue 23): a line of any length was read whole (std::getline), like the replay's
// 300 MB line; a line beyond kMaxObjLineBytes is refused naming the file and the line.
TEST_F(ObjImportTest, OverlongLineIsRefusedNamingFileAndLine) {
  // (Built with append: GCC 12 warns falsely, -Warray-bounds, on operator+ with a long string.)
  std::string text = "v 0 0 0\nv 1 0 0\n# ";
  text.append(2 * kMaxObjLineBytes, 'x').append("\nv 1 1 0\nf 1 2 3\n");
  Write("long.obj", text);
  const auto s = ImportObjScene(P("long.obj"), P("labels.json"));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kParseError);
  EXPECT_THAT(s.status().message(), ::testing::HasSubstr("long.obj' line 3: longer than 1048576 bytes"));
  EXPECT_LT(s.status().message().size(), 300u);
  // A line of exactly the cap is read, and a last line without a line end still counts.
  text = "v 0 0 0\nv 1 0 0\n#";
  text.append(kMaxObjLineBytes - 1, 'x').append("\nv 1 1 0\nf 1 2 3");
  Write("edge.obj", text);
  Write("edge_labels.json", R"({"default": "grass", "groups": {}})");
  const auto edge = ImportObjScene(P("edge.obj"), P("edge_labels.json"));
  ASSERT_TRUE(edge.ok()) << edge.status().ToString();
  EXPECT_EQ(edge->mesh.triangles.size(), 1u);
}

// nlohmann::json throws out_of_range, not parse_error, for a number beyond a double: still a
// ParseError naming the label file (the scene.json fuzz finding, same reader pattern).
TEST_F(ObjImportTest, LabelNumberBeyondADoubleIsMalformedJson) {
  Write("overflow.json", R"({"default": "grass", "groups": {}, "x": 1e400})");
  const auto s = ImportObjScene(P("scene.obj"), P("overflow.json"));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kParseError);
  EXPECT_NE(s.status().message().find("overflow.json"), std::string::npos) << s.status().message();
  EXPECT_NE(s.status().message().find("malformed JSON"), std::string::npos) << s.status().message();
}

TEST_F(ObjImportTest, MissingFilesAreNotFound) {
  EXPECT_EQ(ImportObjScene(P("none.obj"), P("labels.json")).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(ImportObjScene(P("scene.obj"), P("none.json")).status().code(), StatusCode::kNotFound);
}

TEST_F(ObjImportTest, YUpIsConvertedToZUp) {
  Write("yup.obj", "o Ground\nv 0 0 0\nv 1 0 0\nv 0 5 0\nf 1 2 3\n");
  Write("labels.json", R"({"default": "building", "groups": {}})");
  ObjImportOptions o;
  o.y_up = true;
  o.recentre = false;
  auto s = ImportObjScene(P("yup.obj"), P("labels.json"), o);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_NEAR(s->mesh.vertices[2].z(), 5.0f, 1e-6f);
  EXPECT_NEAR(s->mesh.vertices[2].y(), 0.0f, 1e-6f);
}


// The same ground square and box as the OBJ fixture, as glTF 2.0 (y-up, names on nodes) with an
// embedded buffer, read through Assimp.
constexpr const char* kGltfScene = R"GLTF({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}], "nodes": [{"name": "Ground", "mesh": 0}, {"name": "Box_1", "mesh": 1}], "meshes": [{"name": "GroundMesh", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}, {"name": "BoxMesh", "primitives": [{"attributes": {"POSITION": 2}, "indices": 3}]}], "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, -20], "max": [20, 0, 0]}, {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}, {"bufferView": 2, "componentType": 5126, "count": 8, "type": "VEC3", "min": [11.5, 0, -12.5], "max": [12.5, 1, -11.5]}, {"bufferView": 3, "componentType": 5123, "count": 12, "type": "SCALAR"}], "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48, "target": 34962}, {"buffer": 0, "byteOffset": 48, "byteLength": 12, "target": 34963}, {"buffer": 0, "byteOffset": 60, "byteLength": 96, "target": 34962}, {"buffer": 0, "byteOffset": 156, "byteLength": 24, "target": 34963}], "buffers": [{"byteLength": 180, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACgQQAAAAAAAAAAAACgQQAAAAAAAKDBAAAAAAAAAAAAAKDBAAABAAIAAAACAAMAAAA4QQAAgD8AADjBAABIQQAAgD8AADjBAABIQQAAgD8AAEjBAAA4QQAAgD8AAEjBAAA4QQAAAAAAADjBAABIQQAAAAAAADjBAABIQQAAAAAAAEjBAAA4QQAAAAAAAEjBAAABAAIAAAACAAMABAAGAAUABAAHAAYA"}]})GLTF";

TEST_F(ObjImportTest, ImportsGltfThroughAssimpWithNodeNamesAsGroups) {
  Write("scene.gltf", kGltfScene);
  ObjImportOptions o;
  o.y_up = true;
  auto s = ImportMeshScene(P("scene.gltf"), P("labels.json"), o);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->mesh.TriangleCount(), 2u + 4u);
  EXPECT_NEAR(s->size_x_m, 20.0, 1e-6);
  EXPECT_NEAR(s->size_y_m, 20.0, 1e-6);
  ExpectRecentredGreenBin(*s, 1e-5);
}

TEST_F(ObjImportTest, ImportsAsciiPlyThroughAssimp) {
  Write("ground.ply",
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0\n20 0 0\n20 20 0\n0 20 0\n4 0 1 2 3\n");
  Write("all_grass.json", R"({"default": "grass", "groups": {}})");
  auto s = ImportMeshScene(P("ground.ply"), P("all_grass.json"));
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->mesh.TriangleCount(), 2u);
  EXPECT_TRUE(s->objects.empty());
  EXPECT_NEAR(s->size_x_m, 20.0, 1e-6);
}

TEST_F(ObjImportTest, MeshImportErrorsNameTheFile) {
  Write("broken.ply", "ply\nformat ascii 1.0\nelement vertex 4\nend_header\n1 2\n");
  const auto broken = ImportMeshScene(P("broken.ply"), P("labels.json"));
  ASSERT_FALSE(broken.ok());
  EXPECT_EQ(broken.status().code(), StatusCode::kParseError);
  EXPECT_NE(broken.status().message().find("broken.ply"), std::string::npos) << broken.status().message();
  EXPECT_EQ(ImportMeshScene(P("none.gltf"), P("labels.json")).status().code(), StatusCode::kNotFound);
  // A glTF whose nodes have no label and no default.
  Write("strict.json", R"({"default": "", "groups": {"Ground": "grass"}})");
  Write("scene.gltf", kGltfScene);
  const auto unlabelled = ImportMeshScene(P("scene.gltf"), P("strict.json"));
  ASSERT_FALSE(unlabelled.ok());
  EXPECT_NE(unlabelled.status().message().find("Box_1"), std::string::npos) << unlabelled.status().message();
  // .obj still goes through the line-numbered reader.
  const auto obj = ImportMeshScene(P("scene.obj"), P("labels.json"));
  ASSERT_TRUE(obj.ok()) << obj.status().ToString();
  EXPECT_EQ(obj->mesh.TriangleCount(), 6u);
}

// Regression (issue 23): a ~100-byte PLY header declaring 1e11 vertices grew past 3.9 GB in 15 s
// inside Assimp; the declared counts are now checked against the file's size first.
TEST_F(ObjImportTest, PlyCountsBeyondTheFileSizeFailFastNamingFileAndElement) {
  Write("huge.ply",
        "ply\nformat ascii 1.0\nelement vertex 100000000000\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n");
  Write("all_grass.json", R"({"default": "grass", "groups": {}})");
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = ImportMeshScene(P("huge.ply"), P("all_grass.json"));
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kParseError);
  EXPECT_THAT(r.status().message(), ::testing::HasSubstr("huge.ply' line 3: element 'vertex' declares 100000000000 "
                                                         "entries of at least 6 bytes each"));
  EXPECT_LT(elapsed_s, 1.0);
}

// Regression (issue 23): a header-only binary PLY declaring 1e7 faces burned over a minute.
TEST_F(ObjImportTest, HeaderOnlyBinaryPlyFailsFast) {
  Write("faces.ply",
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 10000000\nproperty list uchar int vertex_indices\nend_header\n");
  Write("all_grass.json", R"({"default": "grass", "groups": {}})");
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = ImportMeshScene(P("faces.ply"), P("all_grass.json"));
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(r.ok());
  // The vertices (3 x 12 bytes) already do not fit in the empty body.
  EXPECT_THAT(r.status().message(), ::testing::HasSubstr("faces.ply' line 3: element 'vertex' declares 3 entries"));
  EXPECT_LT(elapsed_s, 1.0);
}

TEST_F(ObjImportTest, PlyHeaderChecks) {
  Write("ok.ply",
        "ply\nformat binary_little_endian 1.0\ncomment x\nelement vertex 1\nproperty double x\nend_header\n"
        "12345678");
  EXPECT_TRUE(CheckPlyHeader(P("ok.ply")).ok());
  Write("short.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty double x\nend_header\n1234567");
  EXPECT_THAT(CheckPlyHeader(P("short.ply")).message(), ::testing::HasSubstr("element 'vertex' declares 1 entries"));
  Write("neg.ply", "ply\nformat ascii 1.0\nelement vertex -5\nproperty float x\nend_header\n");
  EXPECT_THAT(CheckPlyHeader(P("neg.ply")).message(),
              ::testing::HasSubstr("element 'vertex' count '-5' is not a non-negative integer"));
  Write("type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quaternion x\nend_header\n1\n");
  EXPECT_THAT(CheckPlyHeader(P("type.ply")).message(), ::testing::HasSubstr("unknown property type 'quaternion'"));
  Write("noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\n");
  EXPECT_THAT(CheckPlyHeader(P("noend.ply")).message(), ::testing::HasSubstr("no 'end_header' line"));
  EXPECT_TRUE(CheckPlyHeader(P("scene.obj")).ok());  // not a PLY: left to the importer
}

// Found by fuzzing (issue 23, fuzz/corpus/ply_import/timeout-garbled-magic): a first line of
// "ply" and garbage passed the header check as "not a PLY file", and Assimp, whose magic check
// reads three bytes, then read a vertex count of 1e15 unchecked (a hang). A file starting with
// "ply" in any case is checked as PLY, and its first line must be exactly the magic.
TEST_F(ObjImportTest, PlyMagicWithGarbageOrInUpperCaseIsChecked) {
  Write("garbled.ply", "ply\xb0\xb0\xb0\nformat ascii 1.0\nelement vertex 1000000000000000\nproperty float x\nend_header\n");
  EXPECT_THAT(CheckPlyHeader(P("garbled.ply")).message(),
              ::testing::HasSubstr("garbled.ply' line 1: the first line must be 'ply', not 'ply"));
  Write("upper.ply", "PLY\r\nformat ascii 1.0\nelement vertex 1000000000000000\nproperty float x\nend_header\n");
  EXPECT_THAT(CheckPlyHeader(P("upper.ply")).message(),
              ::testing::HasSubstr("element 'vertex' declares 1000000000000000 entries"));
  const auto start = std::chrono::steady_clock::now();
  const auto s = ImportMeshScene(P("garbled.ply"), P("labels.json"));
  EXPECT_FALSE(s.ok());
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
}

// Found by fuzzing (issue 23, fuzz/corpus/ply_import/leading_newline_magic.ply): Assimp skips
// a first line that starts with a line end and reads the magic from the second, so "\nply" is
// PLY to it; the header check took the empty first line as "not PLY" and Assimp then hung on an
// element without a count (timeout after 10 s under the fuzzer).
TEST_F(ObjImportTest, PlyMagicAfterALeadingLineEndIsChecked) {
  Write("newline.ply", std::string("\nply\nformat ascii 2.0\nelement vertex"));
  EXPECT_THAT(CheckPlyHeader(P("newline.ply")).message(),
              ::testing::HasSubstr("newline.ply': no 'end_header' line"));
  Write("cr.ply", std::string("\r\nPLY\nformat ascii 1.0\nelement vertex 1000000000000000\nproperty float x\nend_header\n"));
  EXPECT_THAT(CheckPlyHeader(P("cr.ply")).message(),
              ::testing::HasSubstr("element 'vertex' declares 1000000000000000 entries"));
  Write("nul.ply", std::string("\0garbage\nply junk\nformat ascii 1.0\nend_header\n", 46));
  EXPECT_THAT(CheckPlyHeader(P("nul.ply")).message(), ::testing::HasSubstr("line 2: the first line must be 'ply'"));
  // fuzz/corpus/ply_import/vertical_tab_after_end_header.ply: Assimp reads "end_header\v0 0 0"
  // as no end of the header and hung in the body; a control character in a header line is refused.
  Write("vtab.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\v0\n1\n");
  EXPECT_THAT(CheckPlyHeader(P("vtab.ply")).message(),
              ::testing::HasSubstr("vtab.ply' line 5: control character 0x0b in a header line"));
  Write("cr_inside.ply", "ply\nformat ascii 1.0\relement vertex 1000000000000000\nproperty float x\nend_header\n");
  EXPECT_THAT(CheckPlyHeader(P("cr_inside.ply")).message(), ::testing::HasSubstr("control character 0x0d"));
  Write("crlf.ply", "ply\r\nformat ascii 1.0\r\nelement vertex 1\r\nproperty\tfloat x\r\nend_header\r\n1\r\n");
  EXPECT_TRUE(CheckPlyHeader(P("crlf.ply")).ok());
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(ImportMeshScene(P("newline.ply"), P("labels.json")).ok());
  EXPECT_FALSE(ImportMeshScene(P("vtab.ply"), P("labels.json")).ok());
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
}

// Found by fuzzing (issue 23, fuzz/corpus/ply_import/face_index_out_of_range.ply): Assimp's
// PLY reader keeps a face index past the vertex count, and its JoinIdenticalVertices step then
// read out of bounds (SEGV under ASan). The indices are checked before that step runs.
TEST_F(ObjImportTest, PlyFaceIndexOutOfRangeIsAnError) {
  Write("index.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  const auto s = ImportMeshScene(P("index.ply"), P("labels.json"));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kParseError);
  EXPECT_THAT(s.status().message(), ::testing::HasSubstr("index.ply' mesh 0 face 0: vertex index 7 out of range (3 vertices)"));
}

// Found by fuzzing (issue 23, fuzz/corpus/ply_import/ascii_body_heap_corruption.ply): Assimp's
// ASCII PLY reader trusts the body, and a list shorter than its count, a word that is not a
// number or a control character inside an entry corrupted its heap (ASan: a CHECK failure in
// libassimp). The header check reads an ASCII body entry by entry first.
TEST_F(ObjImportTest, PlyAsciiBodyIsCheckedEntryByEntry) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  Write("good.ply", header + "0 0 0\n1 0 0\n0 1.5e0 -0\n3 0 1 2\n");
  EXPECT_TRUE(CheckPlyHeader(P("good.ply")).ok()) << CheckPlyHeader(P("good.ply")).message();
  Write("short_list.ply", header + "0 0 0\n1 0 0\n0 1 0\n  5 1 2\n");
  EXPECT_THAT(CheckPlyHeader(P("short_list.ply")).message(),
              ::testing::HasSubstr("short_list.ply' line 13: element 'face' entry 1: fewer numbers than its properties"));
  Write("word.ply", header + "5 0\xe2 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_THAT(CheckPlyHeader(P("word.ply")).message(), ::testing::HasSubstr("line 10: element 'vertex' entry 1: '0"));
  Write("ctrl.ply", header + "0 0 0\n1 1 0\x04" "0 1 0\n0 1 0\n3 0 1 2\n");
  EXPECT_THAT(CheckPlyHeader(P("ctrl.ply")).message(), ::testing::HasSubstr("control character 0x04 in element 'vertex' entry 2"));
  Write("long.ply", header + "0 0 0\n1 0 0\n0 1 0 7\n3 0 1 2\n");
  EXPECT_THAT(CheckPlyHeader(P("long.ply")).message(), ::testing::HasSubstr("entry 3: more numbers than its properties"));
  Write("cut.ply", header + "0.00000 0.00000 0.00000\n1.00000 0.00000 0.00000\n0.00000 1.00000 0.00000\n");
  EXPECT_THAT(CheckPlyHeader(P("cut.ply")).message(), ::testing::HasSubstr("the body ends before element 'face' entry 1 of 1"));
  Write("float_index.ply", header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2.5\n");
  EXPECT_THAT(CheckPlyHeader(P("float_index.ply")).message(), ::testing::HasSubstr("'2.5' is not an integer"));
}

TEST_F(ObjImportTest, DirectoryGivenAsAFileIsNamedAsADirectory) {
  const auto mesh = ImportMeshScene(dir_.string(), P("labels.json"));
  EXPECT_EQ(mesh.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(mesh.status().message(), ::testing::HasSubstr("is a directory, not a file"));
  const auto obj = ImportObjScene(P("scene.obj"), dir_.string());
  EXPECT_THAT(obj.status().message(), ::testing::HasSubstr("label file '" + dir_.string() + "' is a directory"));
}

}  // namespace
}  // namespace airhunt::world
