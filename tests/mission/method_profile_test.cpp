#include "airhunt/mission/method_profile.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace airhunt::mission {
namespace {

TEST(MethodProfile, EveryMethodHasExactlyOneProfileAndItsNameRoundTrips) {
  std::set<int> methods;
  std::set<std::string> names;
  for (const MethodProfile& p : MethodProfiles()) {
    EXPECT_TRUE(methods.insert(static_cast<int>(p.method)).second) << p.name << " twice";
    EXPECT_TRUE(names.insert(p.name).second) << p.name << " twice";
    Result<Method> parsed = ParseMethod(p.name);
    ASSERT_TRUE(parsed.ok()) << p.name;
    EXPECT_EQ(*parsed, p.method);
    EXPECT_EQ(&ProfileOf(p.method), &p);
  }
  EXPECT_EQ(methods.size(), 9u);  // DESIGN.md §7 names nine methods
  EXPECT_EQ(AllMethods().size(), MethodProfiles().size());
}

// rec-task2 stops where the VLM said "yes": it never flies to the verified object, so the
// confirmation on arrival (and the clear-view rejection) must not run for it even when
// mission.confirm_on_arrival is on. (Breaking it: RunEpisode would navigate and confirm.)
TEST(MethodProfile, RecTask2StopsOnFoundAndNeverNavigatesOrConfirms) {
  const MethodProfile& dut = ProfileOf(Method::kRecTask2);
  EXPECT_TRUE(dut.task2_on_raw_frames);
  EXPECT_TRUE(dut.stops_on_found);
  EXPECT_FALSE(dut.navigates_to_verified);
  EXPECT_FALSE(ConfirmsOnArrival(dut, /*configured=*/true));
  EXPECT_TRUE(ConfirmsOnArrival(ProfileOf(Method::kAirHunt), true));
  EXPECT_FALSE(ConfirmsOnArrival(ProfileOf(Method::kAirHunt), false));  // the paper's pipeline
}

TEST(MethodProfile, OnlyTheirOwnBaselinesChangeTheMissionsRules) {
  for (const MethodProfile& p : MethodProfiles()) {
    SCOPED_TRACE(p.name);
    EXPECT_EQ(p.hovers_while_vlm_pending, p.method == Method::kSequential);
    EXPECT_EQ(p.search == SearchMode::kNaiveAsync, p.method == Method::kNaiveAsync);
    EXPECT_EQ(p.task1_keyframes == KeyframePolicy::kMostRecent, p.method == Method::kRecTask1);
    EXPECT_EQ(p.stops_on_found, p.method == Method::kRecTask2);
  }
}

TEST(MethodProfile, TourBaselinesSetTheirStrategyAndTheRestFlySgcp) {
  using planning::TourStrategy;
  EXPECT_EQ(ProfileOf(Method::kValueGreedy).tour_strategy, TourStrategy::kValueGreedy);
  EXPECT_EQ(ProfileOf(Method::kScalarization).tour_strategy, TourStrategy::kScalarization);
  EXPECT_EQ(ProfileOf(Method::kTwoStage).tour_strategy, TourStrategy::kTwoStage);
  EXPECT_EQ(ProfileOf(Method::kGeometric).tour_strategy, TourStrategy::kGeometric);
  for (Method m : {Method::kAirHunt, Method::kRecTask1, Method::kRecTask2, Method::kSequential, Method::kNaiveAsync}) {
    EXPECT_EQ(ProfileOf(m).tour_strategy, TourStrategy::kSgcp) << MethodName(m);
  }
}

}  // namespace
}  // namespace airhunt::mission
