#include "airhunt/sop/tsplib.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "test_util.hpp"

namespace airhunt::sop {
namespace {

using ::testing::HasSubstr;

const char* const kEsc07 = R"(NAME: ESC07.sop
TYPE: SOP
COMMENT: Received by Norbert Ascheuer / Laureano Escudero
DIMENSION: 9
EDGE_WEIGHT_TYPE: EXPLICIT
EDGE_WEIGHT_FORMAT: FULL_MATRIX 
EDGE_WEIGHT_SECTION
9
    0    0    0    0    0    0    0    0 1000000
   -1    0  100  200   75    0  300  100    0
   -1  400    0  500  325  400  600    0    0
   -1  700  800    0  550  700  900  800    0
   -1   -1  250  225    0  275  525  250    0
   -1   -1  100  200   -1    0   -1   -1    0
   -1   -1 1100 1200 1075 1000    0 1100    0
   -1   -1    0  500  325  400  600    0    0
   -1   -1   -1   -1   -1   -1   -1   -1    0
EOF
)";

// A small valid file; tests break one thing in it at a time.
std::string Tiny(const std::string& header_extra = "", const std::string& dim = "3", const std::string& repeat = "3",
                 const std::string& body = "0 5 7\n-1 0 2\n-1 -1 0\n", const std::string& tail = "EOF\n") {
  return "NAME: tiny\nTYPE: SOP\n" + header_extra + "DIMENSION: " + dim +
         "\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: FULL_MATRIX\nEDGE_WEIGHT_SECTION\n" + repeat + "\n" + body +
         tail;
}

Status ParseStatus(const std::string& text) { return ParseSop(text, "t.sop").status(); }

TEST(TsplibTest, ParsesEsc07WithTsplibPrecedenceDirection) {
  const SopProblem dut = ParseSop(kEsc07, "ESC07.sop").value();
  EXPECT_EQ(dut.size(), 9);
  EXPECT_EQ(dut.name(), "ESC07.sop");
  EXPECT_DOUBLE_EQ(dut.cost(1, 2), 100.0);
  EXPECT_DOUBLE_EQ(dut.cost(0, 8), 1000000.0);
  EXPECT_DOUBLE_EQ(dut.cost(6, 4), 1075.0);
  // Row 5 (0-based) has -1 in columns 0, 1, 4, 6, 7: those nodes come before node 5.
  for (int before : {1, 4, 6, 7}) EXPECT_TRUE(dut.MustPrecede(before, 5)) << before;
  EXPECT_FALSE(dut.MustPrecede(5, 4));
  EXPECT_FALSE(dut.MustPrecede(2, 5));
  EXPECT_TRUE(dut.IsFeasible());
}

TEST(TsplibTest, EveryInstanceOfTheSharedSetParsesWithTheTableDimension) {
  std::map<std::string, int> expected;
  {
    std::ifstream in(testing::DataDir() + "/BEST_KNOWN.tsv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::istringstream row(line);
      std::string name;
      int n = 0;
      row >> name >> n;
      expected[name] = n;
    }
  }
  ASSERT_EQ(expected.size(), 41u);
  int parsed = 0;
  for (const auto& [name, n] : expected) {
    const Result<SopProblem> p = ReadSopFile(testing::DataDir() + "/" + name + ".sop");
    ASSERT_TRUE(p.ok()) << p.status().ToString();
    EXPECT_EQ(p->size(), n) << name;
    EXPECT_TRUE(p->IsFeasible()) << name;
    ++parsed;
  }
  EXPECT_EQ(parsed, 41);
}

TEST(TsplibTest, AcceptsMissingEofAndMatrixNotOneRowPerLine) {
  const SopProblem dut = ParseSop(Tiny("", "3", "3", "0 5 7 -1\n0\n2 -1 -1 0\n", ""), "t.sop").value();
  EXPECT_EQ(dut.size(), 3);
  EXPECT_DOUBLE_EQ(dut.cost(1, 2), 2.0);
  EXPECT_DOUBLE_EQ(dut.cost(0, 2), 7.0);
}

TEST(TsplibTest, AcceptsSpacesAroundTheColon) {
  const std::string text = "TYPE : SOP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EXPLICIT\nEDGE_WEIGHT_FORMAT : FULL_MATRIX\n"
                           "EDGE_WEIGHT_SECTION\n3\n0 1 1\n-1 0 1\n-1 -1 0\nEOF\n";
  EXPECT_TRUE(ParseSop(text, "t.sop").ok());
}

struct MalformedCase {
  const char* what;
  std::string text;
  const char* message_part;
  int line;
};

TEST(TsplibTest, RejectsMalformedFilesWithFileAndLine) {
  const std::vector<MalformedCase> cases = {
      {"bad header line", Tiny("this is not a header\n"), "bad header line", 3},
      {"unknown key", Tiny("CAPACITY: 5\n"), "unknown header key 'CAPACITY'", 3},
      {"repeated key", Tiny("TYPE: SOP\n"), "repeated", 3},
      {"wrong type", "TYPE: TSP\nDIMENSION: 3\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: FULL_MATRIX\n"
                     "EDGE_WEIGHT_SECTION\n3\n0 1 1\n-1 0 1\n-1 -1 0\n", "TYPE is 'TSP'", 1},
      {"wrong format", "TYPE: SOP\nDIMENSION: 3\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: UPPER_ROW\n"
                       "EDGE_WEIGHT_SECTION\n3\n0 1 1\n-1 0 1\n-1 -1 0\n", "EDGE_WEIGHT_FORMAT is 'UPPER_ROW'", 4},
      {"wrong weight type", "TYPE: SOP\nDIMENSION: 3\nEDGE_WEIGHT_TYPE: EUC_2D\nEDGE_WEIGHT_FORMAT: FULL_MATRIX\n"
                            "EDGE_WEIGHT_SECTION\n3\n0 1 1\n-1 0 1\n-1 -1 0\n", "EDGE_WEIGHT_TYPE is 'EUC_2D'", 3},
      {"missing key", "TYPE: SOP\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: FULL_MATRIX\n"
                      "EDGE_WEIGHT_SECTION\n3\n0 1 1\n-1 0 1\n-1 -1 0\n", "missing header key 'DIMENSION'", 4},
      {"dimension not a number", Tiny("", "three"), "DIMENSION 'three' is not an integer", 3},
      {"dimension zero", Tiny("", "0"), "out of range", 3},
      {"repeated dimension differs", Tiny("", "3", "4"), "EDGE_WEIGHT_SECTION starts with dimension 4", 7},
      {"repeated dimension missing", Tiny("", "3", "", "", ""), "expected the dimension", 7},
      {"non-number", Tiny("", "3", "3", "0 5 7\n-1 0 x2\n-1 -1 0\n"), "got 'x2'", 9},
      {"too few numbers", Tiny("", "3", "3", "0 5 7\n-1 0 2\n-1 -1\n"), "too few numbers", 11},
      {"too few numbers without EOF", Tiny("", "3", "3", "0 5 7\n-1 0 2\n-1 -1\n", ""), "got 8", 10},
      {"too many numbers", Tiny("", "3", "3", "0 5 7\n-1 0 2\n-1 -1 0 4\n"), "too many numbers", 10},
      {"negative other than -1", Tiny("", "3", "3", "0 5 7\n-2 0 2\n-1 -1 0\n"), "negative entry -2", 9},
      {"text after EOF", Tiny("", "3", "3", "0 5 7\n-1 0 2\n-1 -1 0\n", "EOF\nmore\n"), "after EOF", 12},
      {"EOF in header", "TYPE: SOP\nEOF\n", "EOF before EDGE_WEIGHT_SECTION", 2},
      {"no section", "TYPE: SOP\nDIMENSION: 3\n", "missing EDGE_WEIGHT_SECTION", 2},
  };
  for (const MalformedCase& c : cases) {
    const Status s = ParseStatus(c.text);
    EXPECT_EQ(s.code(), StatusCode::kParseError) << c.what;
    EXPECT_THAT(s.message(), HasSubstr("sop file 't.sop' line " + std::to_string(c.line) + ":")) << c.what;
    EXPECT_THAT(s.message(), HasSubstr(c.message_part)) << c.what;
  }
}

TEST(TsplibTest, CyclicPrecedenceParsesAsInfeasibleProblem) {
  // C[1][2] = -1 (2 before 1) and C[2][1] = -1 (1 before 2).
  const std::string text = Tiny("", "4", "4", "0 1 1 1\n-1 0 -1 1\n-1 -1 0 1\n-1 -1 -1 0\n");
  const SopProblem dut = ParseSop(text, "t.sop").value();
  EXPECT_FALSE(dut.IsFeasible());
  EXPECT_EQ(dut.InfeasibilityReason(), "precedence cycle 1 -> 2 -> 1");
}

TEST(TsplibTest, MissingFileIsNotFound) {
  const Status s = ReadSopFile("/nonexistent/x.sop").status();
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_THAT(s.message(), HasSubstr("/nonexistent/x.sop"));
}

// Regression (issue 23): a directory opened as an empty stream: "missing EDGE_WEIGHT_SECTION".
TEST(TsplibTest, DirectoryIsNamedAsADirectory) {
  const Status s = ReadSopFile(::testing::TempDir()).status();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("is a directory, not a file"));
}

TEST(TsplibTest, WeightsWhoseSumOverflowsNameTheFile) {
  const Status s = ParseStatus(Tiny("", "3", "3", "0 1e308 1e308\n-1 0 1e308\n-1 -1 0\n"));
  EXPECT_EQ(s.code(), StatusCode::kParseError);
  EXPECT_THAT(s.message(), HasSubstr("sop file 't.sop': SOP problem: costs too large"));
}

void ExpectSameProblem(const SopProblem& a, const SopProblem& b) {
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) {
    for (int j = 0; j < a.size(); ++j) {
      ASSERT_EQ(a.MustPrecede(i, j), b.MustPrecede(i, j)) << i << " " << j;
      if (i != j && a.ArcAllowed(i, j)) {
        ASSERT_EQ(a.cost(i, j), b.cost(i, j)) << i << " " << j;
      }
    }
  }
}

TEST(TsplibTest, WriteThenParseRoundTripsSharedInstances) {
  for (const char* name : {"ESC07", "br17.10", "rbg048a", "ft53.2"}) {
    const SopProblem original = ReadSopFile(testing::DataDir() + "/" + name + ".sop").value();
    const std::string text = WriteSop(original);
    const SopProblem again = ParseSop(text, "roundtrip").value();
    ExpectSameProblem(original, again);
    EXPECT_EQ(WriteSop(again), text) << name;
  }
}

TEST(TsplibTest, WrittenTextMatchesTheTsplibLayout) {
  const SopProblem original = ParseSop(kEsc07, "ESC07.sop").value();
  const std::string text = WriteSop(original);
  EXPECT_THAT(text, HasSubstr("TYPE: SOP\nDIMENSION: 9\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: FULL_MATRIX\n"
                              "EDGE_WEIGHT_SECTION\n9\n0 0 0 0 0 0 0 0 1000000\n-1 0 100 200 75 0 300 100 0\n"));
  EXPECT_THAT(text, HasSubstr("\n-1 -1 -1 -1 -1 -1 -1 -1 0\nEOF\n"));
}

TEST(TsplibTest, WriteThenParseRoundTripsDoubleCosts) {
  const SopProblem original = testing::RandomProblem(12, 0.2, 7, /*integer_costs=*/false);
  const SopProblem again = ParseSop(WriteSop(original), "roundtrip").value();
  ExpectSameProblem(original, again);
}

TEST(TsplibTest, WriteSopFileCreatesAReadableFile) {
  const SopProblem original = ParseSop(kEsc07, "ESC07.sop").value();
  const std::string path = (std::filesystem::temp_directory_path() / "airhunt_tsplib_test.sop").string();
  ASSERT_TRUE(WriteSopFile(original, path).ok());
  const SopProblem again = ReadSopFile(path).value();
  ExpectSameProblem(original, again);
  std::filesystem::remove(path);
}

TEST(TsplibTest, FormatCostHasNoTrailingNoise) {
  EXPECT_EQ(FormatCost(2125.0), "2125");
  EXPECT_EQ(FormatCost(0.0), "0");
  EXPECT_EQ(FormatCost(0.1), "0.1");
  EXPECT_EQ(FormatCost(1e6), "1000000");
}

TEST(TsplibDataTest, Prob100HasAFeasibleTourBelowTheTableValue) {
  // Found by this solver (seed 1, 10 CPU-seconds, default options); its cost 1148 is below the
  // 1163 listed as best known in BEST_KNOWN.tsv (lower bound 1045). Kept so the claim can be checked.
  const SopProblem problem = ReadSopFile(testing::DataDir() + "/prob.100.sop").value();
  const std::vector<int> tour = {
      0, 13, 93, 40, 15, 97, 34, 62, 58, 51, 69, 56, 50, 60, 73, 90, 70, 59, 39, 1,
      41, 63, 11, 44, 64, 49, 57, 20, 32, 52, 2, 18, 72, 7, 10, 46, 71, 94, 33, 77,
      45, 35, 3, 48, 27, 55, 16, 66, 96, 14, 26, 22, 47, 31, 29, 86, 89, 84, 9, 4,
      8, 19, 87, 74, 79, 91, 5, 65, 83, 30, 76, 67, 42, 78, 37, 23, 98, 81, 88, 17,
      25, 82, 21, 92, 54, 6, 95, 75, 85, 12, 68, 61, 53, 43, 38, 28, 36, 24, 80, 99};
  testing::ExpectValidOrder(problem, tour, 1148.0);
}

}  // namespace
}  // namespace airhunt::sop
