#include "airhunt/mission/method_profile.hpp"

#include <stdexcept>
#include <string>

namespace airhunt::mission {

namespace {

using planning::TourStrategy;

MethodProfile Tour(Method method, const char* name, TourStrategy strategy) {
  MethodProfile p;
  p.method = method;
  p.name = name;
  p.tour_strategy = strategy;
  return p;
}

std::vector<MethodProfile> MakeProfiles() {
  std::vector<MethodProfile> t;
  t.push_back(Tour(Method::kAirHunt, "airhunt", TourStrategy::kSgcp));
  MethodProfile rec_task1 = Tour(Method::kRecTask1, "rec-task1", TourStrategy::kSgcp);
  rec_task1.task1_keyframes = KeyframePolicy::kMostRecent;
  t.push_back(rec_task1);
  // The paper's rec-task2 baseline asks the VLM whether the target is visible within the success
  // distance and stops on a "yes": there is no navigation, so nothing to confirm on arrival.
  MethodProfile rec_task2 = Tour(Method::kRecTask2, "rec-task2", TourStrategy::kSgcp);
  rec_task2.task2_on_raw_frames = true;
  rec_task2.stops_on_found = true;
  rec_task2.navigates_to_verified = false;
  rec_task2.may_confirm_on_arrival = false;
  t.push_back(rec_task2);
  t.push_back(Tour(Method::kValueGreedy, "value-greedy", TourStrategy::kValueGreedy));
  t.push_back(Tour(Method::kScalarization, "scalarization", TourStrategy::kScalarization));
  t.push_back(Tour(Method::kTwoStage, "two-stage", TourStrategy::kTwoStage));
  t.push_back(Tour(Method::kGeometric, "geometric", TourStrategy::kGeometric));
  MethodProfile sequential = Tour(Method::kSequential, "sequential", TourStrategy::kSgcp);
  sequential.hovers_while_vlm_pending = true;
  t.push_back(sequential);
  MethodProfile naive = Tour(Method::kNaiveAsync, "naive-async", TourStrategy::kSgcp);
  naive.search = SearchMode::kNaiveAsync;
  t.push_back(naive);
  return t;
}

const std::vector<MethodProfile>& Profiles() {
  static const std::vector<MethodProfile> profiles = MakeProfiles();
  return profiles;
}

}  // namespace

std::span<const MethodProfile> MethodProfiles() { return Profiles(); }

const MethodProfile& ProfileOf(Method method) {
  for (const MethodProfile& p : Profiles()) {
    if (p.method == method) return p;
  }
  throw std::invalid_argument("ProfileOf: method " + std::to_string(static_cast<int>(method)) + " has no profile");
}

bool ConfirmsOnArrival(const MethodProfile& profile, bool configured) {
  return configured && profile.may_confirm_on_arrival;
}

const char* MethodName(Method method) {
  for (const MethodProfile& p : Profiles()) {
    if (p.method == method) return p.name;
  }
  return "unknown";
}

Result<Method> ParseMethod(std::string_view name) {
  std::string valid;
  for (const MethodProfile& p : Profiles()) {
    if (name == p.name) return p.method;
    valid += valid.empty() ? "" : ", ";
    valid += p.name;
  }
  return InvalidArgument("unknown method '" + std::string(name) + "' (valid: " + valid + ")");
}

const std::vector<Method>& AllMethods() {
  static const std::vector<Method> all = [] {
    std::vector<Method> v;
    for (const MethodProfile& p : Profiles()) v.push_back(p.method);
    return v;
  }();
  return all;
}

}  // namespace airhunt::mission
