#include "airhunt/reasoning/prompt_template.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "test_requests.hpp"

namespace airhunt::reasoning {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

TEST(PromptTemplateTest, FillsPlaceholdersAndKeepsJsonBraces) {
  Result<PromptTemplate> t = PromptTemplate::Parse("Find {instruction} ({k} max).\nReply {\"categories\": []}",
                                                   "inline.txt", {"instruction", "k"}, {"instruction"});
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_EQ(t->Render({{"instruction", "a tent"}, {"k", "4"}}), "Find a tent (4 max).\nReply {\"categories\": []}");
  EXPECT_THAT(t->Placeholders(), ::testing::ElementsAre("instruction", "k"));
}

TEST(PromptTemplateTest, RepeatedPlaceholderIsFilledEachTime) {
  Result<PromptTemplate> t = PromptTemplate::Parse("{n} of {n}", "x.txt", {"n"}, {});
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->Render({{"n", "2"}}), "2 of 2");
}

TEST(PromptTemplateTest, UnknownPlaceholderNamesFileAndLine) {
  Result<PromptTemplate> t =
      PromptTemplate::Parse("line one\nline two {instrution}\n", "task1.txt", {"instruction", "num_images"}, {});
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().code(), StatusCode::kParseError);
  EXPECT_THAT(t.status().message(), HasSubstr("'task1.txt' line 2: unknown placeholder {instrution}"));
  EXPECT_THAT(t.status().message(), HasSubstr("{instruction}, {num_images}"));
}

TEST(PromptTemplateTest, MissingRequiredPlaceholderIsAnError) {
  Result<PromptTemplate> t = PromptTemplate::Parse("no placeholders here", "task2.txt", {"instruction", "candidates"},
                                                   {"instruction", "candidates"});
  ASSERT_FALSE(t.ok());
  EXPECT_THAT(t.status().message(), HasSubstr("'task2.txt': required placeholder {instruction} is missing"));
}

TEST(PromptTemplateTest, RenderWithoutAValueThrows) {
  Result<PromptTemplate> t = PromptTemplate::Parse("{instruction}", "a.txt", {"instruction"}, {});
  ASSERT_TRUE(t.ok());
  EXPECT_THROW((void)t->Render({}), std::invalid_argument);
}

TEST(PromptTemplateTest, MissingFileIsNotFoundNamingThePath) {
  Result<PromptTemplate> t = PromptTemplate::LoadFile("/nonexistent/dir/task0.txt", {}, {});
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().code(), StatusCode::kNotFound);
  EXPECT_THAT(t.status().message(), HasSubstr("/nonexistent/dir/task0.txt"));
}

TEST(PromptSetTest, ShippedPromptsLoad) {
  Result<PromptSet> set = LoadPromptSet(testing::PromptDir());
  ASSERT_TRUE(set.ok()) << set.status().ToString();
  EXPECT_THAT(set->system.Render({}), HasSubstr("JSON"));
}

class PromptDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("airhunt_prompts_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    for (const char* name : {"system.txt", "task0.txt", "task1.txt", "task2.txt"}) {
      fs::copy_file(fs::path(testing::PromptDir()) / name, dir_ / name, fs::copy_options::overwrite_existing);
    }
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(PromptDirTest, MissingFileInSetIsNamed) {
  fs::remove(dir_ / "task2.txt");
  Result<PromptSet> set = LoadPromptSet(dir_.string());
  ASSERT_FALSE(set.ok());
  EXPECT_EQ(set.status().code(), StatusCode::kNotFound);
  EXPECT_THAT(set.status().message(), HasSubstr("task2.txt"));
}

TEST_F(PromptDirTest, BadPlaceholderInSetIsNamed) {
  std::ofstream(dir_ / "task0.txt") << "Instruction: {instruction}\nGive {count} categories.\n{k}\n";
  Result<PromptSet> set = LoadPromptSet(dir_.string());
  ASSERT_FALSE(set.ok());
  EXPECT_THAT(set.status().message(), HasSubstr("task0.txt' line 2: unknown placeholder {count}"));
}

// Regression (issue 23): a prompt file with a \xff byte ended in std::terminate from a worker
// thread (the request's JSON could not be written). It is refused when the set is loaded.
TEST_F(PromptDirTest, InvalidUtf8IsRefusedNamingFileAndLine) {
  std::ofstream(dir_ / "task1.txt") << "Instruction: {instruction}\nRate \xff these images.\n";
  Result<PromptSet> set = LoadPromptSet(dir_.string());
  ASSERT_FALSE(set.ok());
  EXPECT_EQ(set.status().code(), StatusCode::kParseError);
  EXPECT_THAT(set.status().message(), HasSubstr("task1.txt': invalid UTF-8 at byte 32 (line 2)"));
}

TEST_F(PromptDirTest, DirectoryInPlaceOfAFileIsNamed) {
  fs::remove(dir_ / "task0.txt");
  fs::create_directories(dir_ / "task0.txt");
  Result<PromptSet> set = LoadPromptSet(dir_.string());
  ASSERT_FALSE(set.ok());
  EXPECT_EQ(set.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(set.status().message(), HasSubstr("task0.txt' is a directory, not a file"));
}

TEST_F(PromptDirTest, SystemPromptTakesNoPlaceholders) {
  std::ofstream(dir_ / "system.txt") << "You help with {instruction}.";
  Result<PromptSet> set = LoadPromptSet(dir_.string());
  ASSERT_FALSE(set.ok());
  EXPECT_THAT(set.status().message(), HasSubstr("system.txt' line 1: unknown placeholder {instruction}"));
}

TEST(RenderUserPromptTest, EachTaskGetsItsValues) {
  Result<PromptSet> set = LoadPromptSet(testing::PromptDir());
  ASSERT_TRUE(set.ok());
  const std::string p0 = RenderUserPrompt(*set, testing::MakeTask0(4));
  EXPECT_THAT(p0, HasSubstr("\"find the tent on the beach\""));
  EXPECT_THAT(p0, HasSubstr("List the 4 object categories"));
  EXPECT_THAT(p0, Not(HasSubstr("{k}")));

  const std::string p1 = RenderUserPrompt(*set, testing::MakeTask1(3));
  EXPECT_THAT(p1, HasSubstr("given 3 images"));
  EXPECT_THAT(p1, Not(HasSubstr("{num_images}")));

  const std::string p2 = RenderUserPrompt(*set, testing::MakeTask2());
  EXPECT_THAT(p2, HasSubstr("find the red tent on the beach"));
  EXPECT_THAT(p2, HasSubstr("Image 2: object 9 \"tent\" score 0.55 box [x_min=0, y_min=0, x_max=16, y_max=12]"));
  EXPECT_THAT(p2, Not(HasSubstr("{candidates}")));
}

// rec-task2 asks for a target within the success distance; the shipped task2.txt places the rule,
// a prompt file without {distance_rule} gets it appended, and a request at any distance has none.
TEST_F(PromptDirTest, TheDistanceRuleIsStatedOnlyWhenAsked) {
  Result<PromptSet> shipped = LoadPromptSet(testing::PromptDir());
  ASSERT_TRUE(shipped.ok()) << shipped.status().ToString();
  reasoning::Task2Request request = testing::MakeTask2();
  const std::string any = RenderUserPrompt(*shipped, request);
  EXPECT_THAT(any, Not(HasSubstr("within")));
  EXPECT_THAT(any, Not(HasSubstr("{distance_rule}")));
  request.within_m = 5.0;
  const std::string near = RenderUserPrompt(*shipped, request);
  EXPECT_THAT(near, HasSubstr("Answer found only if the target is within 5 m of the camera"));
  EXPECT_LT(near.find("within 5 m"), near.find("Reply with exactly one"));  // where task2.txt puts it

  std::ofstream(dir_ / "task2.txt") << "Instruction: {instruction}\n{candidates}\n";
  Result<PromptSet> custom = LoadPromptSet(dir_.string());
  ASSERT_TRUE(custom.ok()) << custom.status().ToString();
  const std::string appended = RenderUserPrompt(*custom, request);
  EXPECT_THAT(appended, HasSubstr("within 5 m of the camera"));
  EXPECT_GT(appended.find("within 5 m"), appended.find("Image 1"));
  request.within_m = 0.0;
  EXPECT_THAT(RenderUserPrompt(*custom, request), Not(HasSubstr("within")));
}

TEST(FormatCandidatesTest, ListsEveryCandidateGroupedByImage) {
  Task2Request r = testing::MakeTask2();
  r.keyframes[1].candidates[0].box.x_min = 0.5;
  EXPECT_EQ(FormatCandidates(r),
            "Image 1: object 3 \"bench\" score 0.40 box [x_min=1, y_min=1, x_max=5, y_max=6]\n"
            "Image 1: object 5 \"tent\" score 0.80 box [x_min=6, y_min=2, x_max=15, y_max=11]\n"
            "Image 2: object 9 \"tent\" score 0.55 box [x_min=0.5, y_min=0, x_max=16, y_max=12]");
}

}  // namespace
}  // namespace airhunt::reasoning
