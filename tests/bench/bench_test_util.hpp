#pragma once
// Helpers shared by the bench tests: a hand-made suite (no worlds) and a fresh temp directory.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "airhunt/bench/suite.hpp"

namespace airhunt::bench::testing {

inline Suite TinySuite(int episodes = 4) {
  Suite s;
  s.name = "tiny";
  s.seed = 11;
  const char* families[] = {"downtown", "venice"};
  for (int i = 0; i < episodes; ++i) {
    EpisodeSpec e;
    e.family = families[i % 2];
    e.id = e.family + "-" + std::to_string(i);
    e.world_seed = 100 + i;
    e.target_instance = 5 + i;
    e.target_category = i % 2 ? "boat" : "car";
    e.start.p_W = Vec3d(10.0 * i, 0, 2.5);
    e.instruction = "find it";
    e.time_limit_s = 60;
    s.episodes.push_back(e);
  }
  return s;
}

/// A new empty directory under the test temp dir, unique per test.
inline std::string FreshDir(const std::string& tag) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path p = std::filesystem::temp_directory_path() / "airhunt_bench_tests" /
                                  (std::string(info->test_suite_name()) + "." + info->name() + "." + tag);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p.parent_path());
  return p.string();
}

}  // namespace airhunt::bench::testing
