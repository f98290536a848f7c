// The dispatcher driving the real OpenAI-compatible client against a loopback fake server, on
// worker threads: answers, invalid answers and failures all come back through Poll().
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "airhunt/reasoning/dispatcher.hpp"
#include "airhunt/reasoning/openai_client.hpp"
#include "fake_vlm_server.hpp"
#include "test_requests.hpp"

namespace airhunt::reasoning {
namespace {

using ::testing::HasSubstr;

TEST(DispatcherHttpTest, AnswersInvalidAnswersAndFailuresComeBack) {
  testing::FakeVlmServer server([](const httplib::Request& req, httplib::Response& res, int) {
    const nlohmann::json body = nlohmann::json::parse(req.body);
    const std::string prompt = body["messages"][1]["content"].is_string()
                                   ? body["messages"][1]["content"].get<std::string>()
                                   : body["messages"][1]["content"][0]["text"].get<std::string>();
    if (prompt.find("broken") != std::string::npos) {
      res.status = 503;
      return;
    }
    if (prompt.find("object categories") != std::string::npos) {
      res.set_content(testing::ChatResponse("```json\n{\"categories\": [\"tent\", \"canopy\"]}\n```"),
                      "application/json");
    } else if (prompt.find("candidate objects") != std::string::npos) {
      res.set_content(testing::ChatResponse(R"({"found": true, "image": 2, "object_id": 77})"), "application/json");
    } else {
      res.set_content(testing::ChatResponse(R"({"values": [{"image": 1, "value": 0.9}]})"), "application/json");
    }
  });
  Result<PromptSet> prompts = LoadPromptSet(testing::PromptDir());
  ASSERT_TRUE(prompts.ok());
  OpenAiClientOptions client;
  client.base_url = server.base_url();
  client.model = "test-model";
  client.max_attempts = 2;
  client.initial_backoff_s = 0.01;
  client.max_backoff_s = 0.02;
  SteadyClock clock;
  VlmDispatcher dut(std::make_unique<OpenAiCompatibleVlm>(client, *prompts, "k", clock), clock, DispatcherOptions{});

  const Ticket t0 = dut.Submit(testing::MakeTask0(), clock.NowSeconds());
  const Ticket t1 = dut.Submit(testing::MakeTask1(1), clock.NowSeconds());
  const Ticket t2 = dut.Submit(testing::MakeTask2(), clock.NowSeconds());
  Task0Request broken = testing::MakeTask0();
  broken.instruction = "find the broken drone";
  const Ticket t3 = dut.Submit(broken, clock.NowSeconds());

  std::map<std::uint64_t, VlmAnswer> got;
  for (int round = 0; round < 300 && got.size() < 4; ++round) {
    dut.WaitForReady(0.1);
    for (VlmAnswer& a : dut.Poll(clock.NowSeconds())) got[a.ticket.id] = std::move(a);
  }
  ASSERT_EQ(got.size(), 4u);
  ASSERT_TRUE(got[t0.id].ok()) << got[t0.id].error.ToString();
  EXPECT_THAT(got[t0.id].task0()->categories, ::testing::ElementsAre("tent", "canopy"));
  EXPECT_EQ(got[t0.id].usage.total_tokens, 150);
  ASSERT_TRUE(got[t1.id].ok());
  EXPECT_DOUBLE_EQ(got[t1.id].task1()->values[0], 0.9);
  EXPECT_EQ(got[t2.id].status, QueryStatus::kInvalidAnswer);  // object 77 is no candidate of image 2
  EXPECT_THAT(got[t2.id].error.message(), HasSubstr("field 'object_id'"));
  EXPECT_EQ(got[t3.id].status, QueryStatus::kFailed);
  EXPECT_THAT(got[t3.id].error.message(), HasSubstr("HTTP 503"));
  EXPECT_EQ(got[t3.id].usage.attempts, 2);
  EXPECT_EQ(server.calls(), 5);
  EXPECT_EQ(dut.queries_used(), 4);
}

}  // namespace
}  // namespace airhunt::reasoning
