#include "airhunt/world/scene_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "airhunt/world/generator.hpp"

namespace airhunt::world {
namespace {

namespace fs = std::filesystem;

class SceneIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("airhunt_scene_io_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    GeneratorOptions o;
    o.family = "venice";
    o.seed = 4;
    o.size_m = 150.0;
    auto s = GenerateScene(o);
    ASSERT_TRUE(s.ok());
    scene_ = std::move(s).value();
    ASSERT_TRUE(SaveScene(scene_, dir_.string()).ok());
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string ReadJson() const {
    std::ifstream in(dir_ / kSceneJsonName);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  void WriteJson(const std::string& text) const { std::ofstream(dir_ / kSceneJsonName) << text; }

  fs::path dir_;
  Scene scene_;
};

TEST_F(SceneIoTest, RoundTripKeepsEverything) {
  auto loaded = LoadScene(dir_.string());
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  EXPECT_EQ(loaded->Hash(), scene_.Hash());
  EXPECT_EQ(loaded->family, "venice");
  EXPECT_EQ(loaded->seed, 4u);
  ASSERT_EQ(loaded->objects.size(), scene_.objects.size());
  for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
    EXPECT_EQ(loaded->objects[i].Describe(), scene_.objects[i].Describe());
    EXPECT_EQ(loaded->objects[i].p_W, scene_.objects[i].p_W);
    EXPECT_EQ(loaded->objects[i].distractor_kind, scene_.objects[i].distractor_kind);
  }
  EXPECT_EQ(loaded->mesh.vertices, scene_.mesh.vertices);
  EXPECT_EQ(loaded->mesh.colours, scene_.mesh.colours);
}

TEST_F(SceneIoTest, MissingDirectoryOrFileIsNotFound) {
  auto r = LoadScene((dir_ / "nope").string());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  fs::remove(dir_ / kSceneMeshName);
  r = LoadScene(dir_.string());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find("mesh.bin"), std::string::npos) << r.status().message();
}

TEST_F(SceneIoTest, MalformedJsonNamesTheFile) {
  WriteJson("{\"format\": \"airhunt-scene\",, }");
  const auto r = LoadScene(dir_.string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kParseError);
  EXPECT_NE(r.status().message().find("scene.json"), std::string::npos) << r.status().message();
  EXPECT_NE(r.status().message().find("malformed JSON"), std::string::npos);
}

// A number beyond a double makes nlohmann::json throw out_of_range, not parse_error (a fuzz
// finding, fuzz/corpus/scene/number_overflow.json): still a ParseError naming the file.
TEST_F(SceneIoTest, NumberBeyondADoubleIsMalformedJson) {
  WriteJson("{\n \"ily\": 1e6780ahs");
  const auto r = LoadScene(dir_.string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kParseError);
  EXPECT_NE(r.status().message().find("scene.json"), std::string::npos) << r.status().message();
  EXPECT_NE(r.status().message().find("malformed JSON"), std::string::npos) << r.status().message();
  WriteJson("{\"format\": \"airhunt-scene\", \"version\": 1e400}");
  EXPECT_EQ(LoadScene(dir_.string()).status().code(), StatusCode::kParseError);
}

TEST_F(SceneIoTest, MissingKeyIsNamed) {
  std::string text = ReadJson();
  const auto pos = text.find("\"size_x_m\"");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, 10, "\"sizex\"");
  WriteJson(text);
  const auto r = LoadScene(dir_.string());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("missing key 'size_x_m'"), std::string::npos) << r.status().message();
}

TEST_F(SceneIoTest, UnknownCategoryIsNamed) {
  std::string text = ReadJson();
  const auto pos = text.find("\"category\": \"");
  ASSERT_NE(pos, std::string::npos);
  text.insert(pos + 13, "zz");
  WriteJson(text);
  const auto r = LoadScene(dir_.string());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("objects[0].category"), std::string::npos) << r.status().message();
}

TEST_F(SceneIoTest, EditedContentFailsTheHashCheck) {
  std::string text = ReadJson();
  const auto pos = text.find("\"yaw_rad\": ");
  ASSERT_NE(pos, std::string::npos);
  text.insert(pos + 11, "1");
  WriteJson(text);
  const auto r = LoadScene(dir_.string());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("does not match"), std::string::npos) << r.status().message();
}

TEST_F(SceneIoTest, TruncatedMeshIsReported) {
  const auto size = fs::file_size(dir_ / kSceneMeshName);
  fs::resize_file(dir_ / kSceneMeshName, size - 7);
  const auto r = LoadScene(dir_.string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kParseError);
  EXPECT_NE(r.status().message().find("truncated"), std::string::npos) << r.status().message();
}

// Regression (issue 23): counts chosen so that header + 12 nv + 21 nt wraps around 2^64 back to
// the file's size passed the size check and ended in a raw vector::_M_default_append.
TEST_F(SceneIoTest, CountsThatOverflowTheSizeCheckNameTheField) {
  const std::uint64_t nv = scene_.mesh.vertices.size() + (std::uint64_t{1} << 62);  // 12 * 2^62 = 3 * 2^64
  {
    std::fstream f(dir_ / kSceneMeshName, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(16);
    f.write(reinterpret_cast<const char*>(&nv), 8);
  }
  std::string text = ReadJson();
  const std::string old_count = "\"vertices\": " + std::to_string(scene_.mesh.vertices.size());
  const auto pos = text.find(old_count);
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, old_count.size(), "\"vertices\": " + std::to_string(nv));
  WriteJson(text);
  const auto r = LoadScene(dir_.string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kParseError);
  EXPECT_NE(r.status().message().find("mesh.bin': field 'vertices' = " + std::to_string(nv)), std::string::npos)
      << r.status().message();
}

TEST_F(SceneIoTest, DirectoryWhereAFileIsExpectedIsNamed) {
  fs::remove(dir_ / kSceneJsonName);
  fs::create_directory(dir_ / kSceneJsonName);
  const auto r = LoadScene(dir_.string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("scene.json' is a directory, not a file"), std::string::npos)
      << r.status().message();
}

TEST_F(SceneIoTest, BadMagicIsReported) {
  {
    std::fstream f(dir_ / kSceneMeshName, std::ios::in | std::ios::out | std::ios::binary);
    f.write("XXXX", 4);
  }
  const auto r = LoadScene(dir_.string());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("bad magic"), std::string::npos) << r.status().message();
}

TEST_F(SceneIoTest, WrongVersionIsReported) {
  std::string text = ReadJson();
  const auto pos = text.find("\"version\": 1");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, 12, "\"version\": 7");
  WriteJson(text);
  const auto r = LoadScene(dir_.string());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("version 7"), std::string::npos) << r.status().message();
}

}  // namespace
}  // namespace airhunt::world
