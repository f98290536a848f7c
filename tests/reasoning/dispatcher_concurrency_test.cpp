// Dispatcher behaviour with a blocking back end on worker threads (run under ThreadSanitizer).
#include "airhunt/reasoning/dispatcher.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "fake_backends.hpp"
#include "test_requests.hpp"

namespace airhunt::reasoning {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::GatedBackend;
using testing::ScriptedSimBackend;

// Polls until `count` answers arrived or ~30 s passed (bounded; no timing assertion).
std::vector<VlmAnswer> CollectAnswers(VlmDispatcher& dut, const Clock& clock, std::size_t count) {
  std::vector<VlmAnswer> all;
  for (int round = 0; round < 300 && all.size() < count; ++round) {
    dut.WaitForReady(0.1);
    for (VlmAnswer& a : dut.Poll(clock.NowSeconds())) all.push_back(std::move(a));
  }
  return all;
}

TEST(DispatcherThreadsTest, SubmitAndPollDoNotWaitForABusyBackend) {
  SteadyClock clock;
  auto backend = std::make_unique<GatedBackend>(/*open=*/false);
  GatedBackend* gate = backend.get();
  VlmDispatcher dut(std::move(backend), clock, DispatcherOptions{});
  const Ticket t1 = dut.Submit(testing::MakeTask1(2), clock.NowSeconds());
  const Ticket t2 = dut.Submit(testing::MakeTask0(), clock.NowSeconds());
  const Ticket t3 = dut.Submit(testing::MakeTask2(), clock.NowSeconds());
  EXPECT_EQ(t1.id, 1u);
  EXPECT_EQ(t2.id, 2u);
  EXPECT_EQ(t3.id, 3u);
  EXPECT_EQ(dut.queries_used(), 3);
  EXPECT_EQ(dut.pending(), 3);
  // The gate is closed: nothing can be ready, and Poll returns at once instead of waiting.
  EXPECT_TRUE(dut.Poll(clock.NowSeconds()).empty());
  EXPECT_FALSE(dut.WaitForReady(0.0));
  gate->Open();
  std::vector<VlmAnswer> answers = CollectAnswers(dut, clock, 3);
  ASSERT_EQ(answers.size(), 3u);
  EXPECT_EQ(dut.pending(), 0);
  std::set<std::uint64_t> tickets;
  for (const VlmAnswer& a : answers) {
    tickets.insert(a.ticket.id);
    EXPECT_TRUE(a.ok()) << a.error.ToString();
    EXPECT_GE(a.receive_time_s, a.send_time_s);
    if (a.ticket == t1) {
      ASSERT_NE(a.task1(), nullptr);
      EXPECT_THAT(a.task1()->values, ElementsAre(0.0, 0.1));  // keyframe ids 100, 101
    } else if (a.ticket == t2) {
      ASSERT_NE(a.task0(), nullptr);
      EXPECT_THAT(a.task0()->categories, ElementsAre("tent"));
    } else {
      ASSERT_NE(a.task2(), nullptr);
      EXPECT_TRUE(a.task2()->found);
      EXPECT_EQ(a.task2()->object_id, 3);
    }
  }
  EXPECT_EQ(tickets, (std::set<std::uint64_t>{1, 2, 3}));
}

TEST(DispatcherThreadsTest, ManyConcurrentRequestsAreEachAnsweredOnce) {
  SteadyClock clock;
  DispatcherOptions o;
  o.worker_threads = 4;
  o.query_budget = 60;
  VlmDispatcher dut(std::make_unique<GatedBackend>(/*open=*/true), clock, o);
  std::map<std::uint64_t, std::uint64_t> keyframe_of_ticket;
  std::vector<VlmAnswer> all;
  for (int i = 0; i < 60; ++i) {
    Task1Request r = testing::MakeTask1(1);
    r.keyframes[0].id = static_cast<std::uint64_t>(i);
    keyframe_of_ticket[dut.Submit(r, clock.NowSeconds()).id] = static_cast<std::uint64_t>(i);
    // Interleave polling with submitting, as the reasoning pathway does.
    for (VlmAnswer& a : dut.Poll(clock.NowSeconds())) all.push_back(std::move(a));
  }
  for (VlmAnswer& a : CollectAnswers(dut, clock, 60 - all.size())) all.push_back(std::move(a));
  ASSERT_EQ(all.size(), 60u);
  std::set<std::uint64_t> seen;
  for (const VlmAnswer& a : all) {
    EXPECT_TRUE(seen.insert(a.ticket.id).second) << "ticket " << a.ticket.id << " delivered twice";
    ASSERT_TRUE(a.ok()) << a.error.ToString();
    const double expected = static_cast<double>(keyframe_of_ticket[a.ticket.id] % 10) / 10.0;
    EXPECT_DOUBLE_EQ(a.task1()->values[0], expected);
  }
  EXPECT_EQ(dut.log().size(), 60u);
}

TEST(DispatcherThreadsTest, DestructionCancelsCallsInFlight) {
  SteadyClock clock;
  auto backend = std::make_unique<GatedBackend>(/*open=*/false);
  GatedBackend* gate = backend.get();
  {
    VlmDispatcher dut(std::move(backend), clock, DispatcherOptions{});
    dut.Submit(testing::MakeTask0(), 0.0);
    dut.Submit(testing::MakeTask0(), 0.0);
    dut.Submit(testing::MakeTask0(), 0.0);  // queued behind the two workers
    for (int i = 0; i < 2000 && gate->entered() < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    EXPECT_EQ(gate->entered(), 2);
  }  // must return although the gate never opens
  SUCCEED();
}

}  // namespace
}  // namespace airhunt::reasoning
