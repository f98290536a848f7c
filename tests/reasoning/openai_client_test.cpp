#include "airhunt/reasoning/openai_client.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "airhunt/reasoning/answer_parser.hpp"
#include "fake_vlm_server.hpp"
#include "test_requests.hpp"

namespace airhunt::reasoning {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using nlohmann::json;
using testing::ChatResponse;
using testing::FakeVlmServer;

PromptSet Prompts() {
  Result<PromptSet> set = LoadPromptSet(testing::PromptDir());
  if (!set.ok()) throw std::runtime_error(set.status().ToString());
  return std::move(set).value();
}

// Quick settings: short waits so retry tests stay fast; every loop is bounded by max_attempts.
OpenAiClientOptions QuickOptions(const std::string& base_url) {
  OpenAiClientOptions o;
  o.base_url = base_url;
  o.model = "test-model";
  o.api_key_env = "AIRHUNT_TEST_KEY";
  o.image_format = ImageFormat::kPng;
  o.connect_timeout_s = 2.0;
  o.request_timeout_s = 10.0;
  o.max_attempts = 3;
  o.initial_backoff_s = 0.01;
  o.max_backoff_s = 0.05;
  return o;
}

class OpenAiClientTest : public ::testing::Test {
 protected:
  OpenAiCompatibleVlm MakeDut(const OpenAiClientOptions& o, const std::string& key = "test-key") {
    return OpenAiCompatibleVlm(o, Prompts(), key, clock_);
  }
  SteadyClock clock_;
};

TEST_F(OpenAiClientTest, SendsAWellFormedChatRequestAndReturnsTheContent) {
  FakeVlmServer server([](const httplib::Request&, httplib::Response& res, int) {
    res.set_content(ChatResponse(R"({"values": [{"image": 1, "value": 0.8}, {"image": 2, "value": 0.2}]})"),
                    "application/json");
  });
  OpenAiCompatibleVlm dut = MakeDut(QuickOptions(server.base_url()));
  const VlmRequest request = testing::MakeTask1(2);
  BackendReply reply = dut.Answer(request, 0.0, {});
  ASSERT_TRUE(reply.status.ok()) << reply.status.ToString();
  EXPECT_EQ(reply.usage.attempts, 1);
  EXPECT_EQ(reply.usage.http_status, 200);
  EXPECT_EQ(reply.usage.prompt_tokens, 120);
  EXPECT_EQ(reply.usage.completion_tokens, 30);
  EXPECT_EQ(reply.usage.total_tokens, 150);
  EXPECT_GT(reply.usage.request_bytes, 0u);
  EXPECT_GE(reply.usage.latency_s, 0.0);
  Result<VlmAnswerValue> parsed = ParseAnswer(reply.raw_text, request);
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  EXPECT_THAT(std::get<Task1Answer>(*parsed).values, ::testing::ElementsAre(0.8, 0.2));

  ASSERT_EQ(server.calls(), 1);
  const testing::RecordedRequest got = server.requests()[0];
  EXPECT_EQ(got.method, "POST");
  EXPECT_EQ(got.path, "/v1/chat/completions");
  EXPECT_EQ(got.authorization, "Bearer test-key");
  EXPECT_THAT(got.content_type, StartsWith("application/json"));
  const json body = json::parse(got.body);
  EXPECT_EQ(body["model"], "test-model");
  EXPECT_EQ(body["response_format"]["type"], "json_object");
  EXPECT_DOUBLE_EQ(body["temperature"].get<double>(), 0.0);
  ASSERT_EQ(body["messages"].size(), 2u);
  EXPECT_EQ(body["messages"][0]["role"], "system");
  EXPECT_THAT(body["messages"][0]["content"].get<std::string>(), HasSubstr("JSON"));
  const json& user = body["messages"][1];
  EXPECT_EQ(user["role"], "user");
  ASSERT_TRUE(user["content"].is_array());
  int images = 0;
  for (const json& part : user["content"]) {
    if (part["type"] == "image_url") {
      ++images;
      EXPECT_THAT(part["image_url"]["url"].get<std::string>(), StartsWith("data:image/png;base64,iVBORw0KGgo"));
    }
  }
  EXPECT_EQ(images, 2);
  EXPECT_THAT(user["content"][0]["text"].get<std::string>(), HasSubstr("find the tent on the beach"));
}

TEST_F(OpenAiClientTest, Task0IsTextOnlyAndJpegIsTheDefaultImageFormat) {
  FakeVlmServer server([](const httplib::Request&, httplib::Response& res, int) {
    res.set_content(ChatResponse(R"({"categories": ["tent"]})"), "application/json");
  });
  OpenAiCompatibleVlm dut = MakeDut(QuickOptions(server.base_url()));
  EXPECT_TRUE(dut.Answer(testing::MakeTask0(), 0.0, {}).status.ok());
  const json body = json::parse(server.requests()[0].body);
  EXPECT_TRUE(body["messages"][1]["content"].is_string());

  OpenAiClientOptions o = QuickOptions(server.base_url());
  o.image_format = OpenAiClientOptions{}.image_format;
  o.json_response_format = false;
  Result<json> task1 = MakeDut(o).BuildRequestBody(testing::MakeTask1(1));
  ASSERT_TRUE(task1.ok());
  EXPECT_FALSE(task1->contains("response_format"));
  EXPECT_THAT((*task1)["messages"][1]["content"][2]["image_url"]["url"].get<std::string>(),
              StartsWith("data:image/jpeg;base64,"));
}

TEST_F(OpenAiClientTest, NoKeyMeansNoAuthorizationHeader) {
  FakeVlmServer server([](const httplib::Request&, httplib::Response& res, int) {
    res.set_content(ChatResponse(R"({"categories": ["tent"]})"), "application/json");
  });
  OpenAiCompatibleVlm dut = MakeDut(QuickOptions(server.base_url()), "");
  EXPECT_TRUE(dut.Answer(testing::MakeTask0(), 0.0, {}).status.ok());
  EXPECT_EQ(server.requests()[0].authorization, "");
}

TEST_F(OpenAiClientTest, MalformedAssistantJsonReachesTheParser) {
  FakeVlmServer server([](const httplib::Request&, httplib::Response& res, int) {
    res.set_content(ChatResponse("The first image shows a beach, value high."), "application/json");
  });
  OpenAiCompatibleVlm dut = MakeDut(QuickOptions(server.base_url()));
  const VlmRequest request = testing::MakeTask1(1);
  BackendReply reply = dut.Answer(request, 0.0, {});
  ASSERT_TRUE(reply.status.ok());  // transport fine; the answer is what is wrong
  EXPECT_EQ(server.calls(), 1);
  const Status parsed = ParseAnswer(reply.raw_text, request).status();
  EXPECT_EQ(parsed.code(), StatusCode::kParseError);
  EXPECT_THAT(parsed.message(), HasSubstr("no JSON object found"));
}

TEST_F(OpenAiClientTest, MalformedResponseBodyIsAParseErrorWithoutRetry) {
  FakeVlmServer server([](const httplib::Request&, httplib::Response& res, int) {
    res.set_content("<html>gateway says hi</html>", "text/html");
  });
  OpenAiCompatibleVlm dut = MakeDut(QuickOptions(server.base_url()));
  BackendReply reply = dut.Answer(testing::MakeTask0(), 0.0, {});
  EXPECT_EQ(reply.status.code(), StatusCode::kParseError);
  EXPECT_THAT(reply.status.message(), HasSubstr("response body is not a JSON object"));
  EXPECT_EQ(server.calls(), 1);
  EXPECT_EQ(reply.raw_text, "<html>gateway says hi</html>");
}

TEST_F(OpenAiClientTest, RetriesAfter429ThenSucceeds) {
  FakeVlmServer server([](const httplib::Request&, httplib::Response& res, int call) {
    if (call == 0) {
      res.status = 429;
      res.set_header("Retry-After", "0");
      res.set_content(R"({"error": {"message": "rate limited"}})", "application/json");
      return;
    }
    res.set_content(ChatResponse(R"({"categories": ["tent", "canopy"]})"), "application/json");
  });
  OpenAiCompatibleVlm dut = MakeDut(QuickOptions(server.base_url()));
  BackendReply reply = dut.Answer(testing::MakeTask0(), 0.0, {});
  ASSERT_TRUE(reply.status.ok()) << reply.status.ToString();
  EXPECT_EQ(reply.usage.attempts, 2);
  EXPECT_EQ(server.calls(), 2);
  EXPECT_THAT(reply.raw_text, HasSubstr("canopy"));
}

TEST_F(OpenAiClientTest, GivesUpAfterMaxAttemptsOn500) {
  FakeVlmServer server([](const httplib::Request&, httplib::Response& res, int) {
    res.status = 500;
    res.set_content("internal error", "text/plain");
  });
  OpenAiClientOptions o = QuickOptions(server.base_url());
  o.max_attempts = 3;
  BackendReply reply = MakeDut(o).Answer(testing::MakeTask0(), 0.0, {});
  EXPECT_EQ(reply.status.code(), StatusCode::kUnavailable);
  EXPECT_THAT(reply.status.message(), HasSubstr("HTTP 500"));
  EXPECT_THAT(reply.status.message(), HasSubstr("giving up after 3 attempts"));
  EXPECT_EQ(reply.usage.attempts, 3);
  EXPECT_EQ(reply.usage.http_status, 500);
  EXPECT_EQ(server.calls(), 3);
}

TEST_F(OpenAiClientTest, DoesNotRetry401AndNamesTheKeyVariable) {
  FakeVlmServer server([](const httplib::Request&, httplib::Response& res, int) {
    res.status = 401;
    res.set_content(R"({"error": {"message": "invalid api key"}})", "application/json");
  });
  BackendReply reply = MakeDut(QuickOptions(server.base_url())).Answer(testing::MakeTask0(), 0.0, {});
  EXPECT_EQ(reply.status.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(reply.status.message(), HasSubstr("HTTP 401"));
  EXPECT_THAT(reply.status.message(), HasSubstr("AIRHUNT_TEST_KEY"));
  EXPECT_EQ(server.calls(), 1);
}

TEST_F(OpenAiClientTest, DoesNotRetry400) {
  FakeVlmServer server([](const httplib::Request&, httplib::Response& res, int) {
    res.status = 400;
    res.set_content(R"({"error": {"message": "response_format not supported"}})", "application/json");
  });
  BackendReply reply = MakeDut(QuickOptions(server.base_url())).Answer(testing::MakeTask0(), 0.0, {});
  EXPECT_EQ(reply.status.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(reply.status.message(), HasSubstr("response_format not supported"));
  EXPECT_EQ(server.calls(), 1);
}

TEST_F(OpenAiClientTest, DroppedConnectionsAreRetriedThenReported) {
  testing::DroppingServer server;
  OpenAiClientOptions o = QuickOptions(server.base_url());
  o.max_attempts = 2;
  BackendReply reply = MakeDut(o).Answer(testing::MakeTask0(), 0.0, {});
  EXPECT_EQ(reply.status.code(), StatusCode::kUnavailable);
  EXPECT_THAT(reply.status.message(), HasSubstr("giving up after 2 attempts"));
  EXPECT_EQ(reply.usage.attempts, 2);
  EXPECT_EQ(reply.usage.http_status, 0);
  EXPECT_EQ(server.connections(), 2);
}

TEST_F(OpenAiClientTest, RefusedConnectionIsUnavailable) {
  OpenAiClientOptions o = QuickOptions(testing::RefusedBaseUrl());
  o.max_attempts = 2;
  BackendReply reply = MakeDut(o).Answer(testing::MakeTask0(), 0.0, {});
  EXPECT_EQ(reply.status.code(), StatusCode::kUnavailable);
  EXPECT_EQ(reply.usage.attempts, 2);
  EXPECT_THAT(reply.status.message(), HasSubstr("giving up after 2 attempts"));
}

TEST_F(OpenAiClientTest, SlowReplyTimesOut) {
  FakeVlmServer server([&](const httplib::Request&, httplib::Response& res, int) {
    server.WaitForRelease(20.0);  // released when the test ends
    res.set_content(ChatResponse(R"({"categories": ["tent"]})"), "application/json");
  });
  OpenAiClientOptions o = QuickOptions(server.base_url());
  o.request_timeout_s = 0.3;
  o.max_attempts = 1;
  BackendReply reply = MakeDut(o).Answer(testing::MakeTask0(), 0.0, {});
  EXPECT_EQ(reply.status.code(), StatusCode::kTimeout);
  EXPECT_THAT(reply.status.message(), HasSubstr("no complete reply within 0.3 s"));
  server.Release();
}

TEST_F(OpenAiClientTest, StopRequestCancelsAnInFlightCall) {
  FakeVlmServer server([&](const httplib::Request&, httplib::Response& res, int) {
    server.WaitForRelease(20.0);
    res.set_content(ChatResponse(R"({"categories": ["tent"]})"), "application/json");
  });
  OpenAiCompatibleVlm dut = MakeDut(QuickOptions(server.base_url()));
  std::stop_source stop;
  BackendReply reply;
  std::thread caller([&] { reply = dut.Answer(testing::MakeTask0(), 0.0, stop.get_token()); });
  while (server.calls() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  stop.request_stop();
  caller.join();  // returns although the server has not answered (request_timeout_s is 10 s)
  EXPECT_EQ(reply.status.code(), StatusCode::kUnavailable);
  EXPECT_THAT(reply.status.message(), HasSubstr("cancelled"));
  server.Release();
}

TEST(OpenAiClientOptionsTest, ValidateNamesTheBadField) {
  EXPECT_EQ(OpenAiClientOptions{}.Validate(), "");
  OpenAiClientOptions o;
  o.base_url = "ftp://x";
  EXPECT_THAT(o.Validate(), HasSubstr("base_url = 'ftp://x'"));
  o = {};
  o.max_attempts = 0;
  EXPECT_THAT(o.Validate(), HasSubstr("max_attempts = 0"));
  o = {};
  o.request_timeout_s = -1;
  EXPECT_THAT(o.Validate(), HasSubstr("request_timeout_s = -1"));
  o = {};
  o.temperature = 3;
  EXPECT_THAT(o.Validate(), HasSubstr("temperature = 3"));
  SteadyClock clock;
  OpenAiClientOptions bad;
  bad.model = "";
  EXPECT_THROW(OpenAiCompatibleVlm(bad, PromptSet{}, "", clock), std::invalid_argument);
}

TEST(OpenAiClientOptionsTest, LoadsFromYaml) {
  OpenAiClientOptions o;
  const Status s = LoadOptionsFromYaml("base_url: http://localhost:11434/v1\nmodel: qwen2.5vl\nimage_format: png\n"
                                       "max_attempts: 5\n",
                                       "vlm.yaml", &o);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(o.base_url, "http://localhost:11434/v1");
  EXPECT_EQ(o.model, "qwen2.5vl");
  EXPECT_EQ(o.image_format, ImageFormat::kPng);
  EXPECT_EQ(o.max_attempts, 5);
  EXPECT_FALSE(LoadOptionsFromYaml("image_format: gif\n", "vlm.yaml", &o).ok());
  EXPECT_FALSE(LoadOptionsFromYaml("api_key: secret\n", "vlm.yaml", &o).ok());
}

TEST(OpenAiClientTest2, EndpointJoinsWithoutDoubleSlash) {
  SteadyClock clock;
  OpenAiClientOptions o;
  o.base_url = "http://127.0.0.1:1/v1/";
  OpenAiCompatibleVlm dut(o, PromptSet{}, "", clock);
  EXPECT_EQ(dut.Endpoint(), "http://127.0.0.1:1/v1/chat/completions");
}

TEST(ExtractChatContentTest, StringAndPartContent) {
  CallUsage usage;
  Result<std::string> s = ExtractChatContent(ChatResponse("hello"), &usage);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(*s, "hello");
  EXPECT_EQ(usage.total_tokens, 150);
  Result<std::string> parts = ExtractChatContent(
      R"({"choices": [{"message": {"content": [{"type": "text", "text": "a"}, {"type": "text", "text": "b"}]}}]})",
      nullptr);
  ASSERT_TRUE(parts.ok());
  EXPECT_EQ(*parts, "ab");
  EXPECT_THAT(ExtractChatContent(R"({"choices": []})", nullptr).status().message(), HasSubstr("'choices'"));
  EXPECT_THAT(ExtractChatContent(R"({"choices": [{"message": {}}]})", nullptr).status().message(),
              HasSubstr("'choices[0].message.content'"));
}

}  // namespace
}  // namespace airhunt::reasoning
