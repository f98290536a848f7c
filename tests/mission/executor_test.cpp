#include "airhunt/mission/executor.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

namespace airhunt::mission {
namespace {

TEST(SimExecutor, FiresPeriodicTasksAtExactMultiplesInTimeOrder) {
  SimExecutor dut;
  std::vector<std::pair<std::string, double>> log;
  dut.AddPeriodic("fast", 0.1, 0.0, [&](double t) { log.emplace_back("fast", t); });
  dut.AddPeriodic("slow", 0.25, 0.05, [&](double t) { log.emplace_back("slow", t); });
  dut.Run([] { return false; }, 0.5);
  // fast: 0, .1, .2, .3, .4, .5; slow: .05, .30
  ASSERT_EQ(log.size(), 8u);
  EXPECT_EQ(log[0], std::make_pair(std::string("fast"), 0.0));
  EXPECT_EQ(log[1].first, "slow");
  EXPECT_DOUBLE_EQ(log[1].second, 0.05);
  for (std::size_t i = 1; i < log.size(); ++i) EXPECT_LE(log[i - 1].second, log[i].second);
  EXPECT_DOUBLE_EQ(dut.clock().NowSeconds(), 0.5);
}

TEST(SimExecutor, TiesFireInRegistrationOrder) {
  SimExecutor dut;
  std::vector<int> order;
  dut.AddPeriodic("a", 1.0, 0.0, [&](double) { order.push_back(1); });
  dut.AddPeriodic("b", 1.0, 0.0, [&](double) { order.push_back(2); });
  dut.Run([] { return false; }, 1.0);
  EXPECT_EQ(order, (std::vector<int>{1, 2, 1, 2}));
}

TEST(SimExecutor, WakeupsArriveAtTheirExactTime) {
  SimExecutor dut;
  std::vector<double> pending = {0.37, 1.234};
  std::vector<double> delivered;
  dut.AddPeriodic("tick", 0.1, 0.0, [](double) {});
  dut.SetWakeupSource([&]() -> std::optional<double> {
                        if (pending.empty()) return std::nullopt;
                        return pending.front();
                      },
                      [&](double t) {
                        delivered.push_back(t);
                        pending.erase(pending.begin());
                      });
  dut.Run([] { return false; }, 2.0);
  ASSERT_EQ(delivered.size(), 2u);
  EXPECT_DOUBLE_EQ(delivered[0], 0.37);
  EXPECT_DOUBLE_EQ(delivered[1], 1.234);
}

TEST(SimExecutor, StopsWhenDone) {
  SimExecutor dut;
  int n = 0;
  dut.AddPeriodic("count", 0.01, 0.01, [&](double) { ++n; });
  dut.Run([&] { return n >= 5; }, 100.0);
  EXPECT_EQ(n, 5);
  EXPECT_NEAR(dut.clock().NowSeconds(), 0.05, 1e-12);
}

TEST(SimExecutor, RejectsNonPositivePeriod) {
  SimExecutor dut;
  EXPECT_THROW(dut.AddPeriodic("bad", 0.0, 0.0, [](double) {}), std::invalid_argument);
}

TEST(SimExecutor, NoDriftOverManyPeriods) {
  SimExecutor dut;
  double last = 0.0;
  dut.AddPeriodic("physics", 0.01, 0.01, [&](double t) { last = t; });
  dut.Run([] { return false; }, 1000.0);
  EXPECT_NEAR(last, 1000.0, 1e-9);  // 100 000 steps of 0.01 s, no accumulated rounding
}

}  // namespace
}  // namespace airhunt::mission
