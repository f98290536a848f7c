// `airhunt vlm ask`: send one Task 0/1/2 query to an OpenAI-compatible VLM endpoint, to try an
// endpoint, a model or a prompt edit. Thin: flags -> OpenAiClientOptions + request, library call,
// answer out. This is the layer that reads the API-key environment variable (the library never
// reads the environment).
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "airhunt/core/clock.hpp"
#include "airhunt/core/data_path.hpp"
#include "airhunt/core/logging.hpp"
#include "airhunt/core/options.hpp"
#include "airhunt/reasoning/answer_parser.hpp"
#include "airhunt/reasoning/dispatcher.hpp"
#include "airhunt/reasoning/image_codec.hpp"
#include "airhunt/reasoning/openai_client.hpp"
#include "airhunt/reasoning/prompt_template.hpp"
#include "command.hpp"

namespace airhunt::app {
namespace {

using nlohmann::json;
namespace rs = airhunt::reasoning;

struct VlmAskFlags {
  std::string config_path;
  std::string base_url;
  std::string model;
  std::string api_key_env;
  std::string prompts_dir;  // "" = DataFilePath("prompts")
  int task = 1;
  std::string instruction;
  int k = 5;
  std::vector<std::string> images;
  std::string candidates_path;
  double timeout_s = 0.0;
  int max_attempts = 0;
  bool json_output = false;
};

// Candidates for Task 2: [{"image": 1, "id": 17, "category": "bench", "box": [x0, y0, x1, y1], "score": 0.6}]
Status ReadCandidates(const std::string& path, std::vector<rs::TaskKeyframe>* keyframes) {
  std::string text;
  AIRHUNT_RETURN_IF_ERROR(ReadTextFile(path, &text));
  const json list = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!list.is_array()) return ParseError("candidates file '" + path + "': expected a JSON list of objects");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const json& c = list[i];
    const std::string where = "candidates file '" + path + "' entry " + std::to_string(i) + ": ";
    if (!c.is_object() || !c.contains("image") || !c["image"].is_number_integer() || !c.contains("id") ||
        !c["id"].is_number_integer() || !c.contains("category") || !c["category"].is_string() ||
        !c.contains("box") || !c["box"].is_array() || c["box"].size() != 4) {
      return ParseError(where + "expected {\"image\": i, \"id\": n, \"category\": s, \"box\": [x0, y0, x1, y1]}");
    }
    const int image = c["image"].get<int>();
    if (image < 1 || image > static_cast<int>(keyframes->size())) {
      return InvalidArgument(where + "image " + std::to_string(image) + " is not one of the " +
                             std::to_string(keyframes->size()) + " --image files");
    }
    rs::CandidateObject o;
    o.id = c["id"].get<std::int64_t>();
    o.category = c["category"].get<std::string>();
    for (int j = 0; j < 4; ++j) {
      if (!c["box"][j].is_number()) return ParseError(where + "box values must be numbers");
    }
    o.box = {c["box"][0].get<double>(), c["box"][1].get<double>(), c["box"][2].get<double>(), c["box"][3].get<double>()};
    o.score = c.contains("score") && c["score"].is_number() ? c["score"].get<double>() : 1.0;
    (*keyframes)[static_cast<std::size_t>(image - 1)].candidates.push_back(std::move(o));
  }
  return Status::Ok();
}

int RunVlmAsk(const VlmAskFlags& flags) {
  rs::OpenAiClientOptions options;
  if (!flags.config_path.empty()) {
    if (Status s = LoadOptionsFromYamlFile(flags.config_path, &options); !s.ok()) return ReportError(s);
  }
  if (!flags.base_url.empty()) options.base_url = flags.base_url;
  if (!flags.model.empty()) options.model = flags.model;
  if (!flags.api_key_env.empty()) options.api_key_env = flags.api_key_env;
  if (flags.timeout_s > 0.0) options.request_timeout_s = flags.timeout_s;
  if (flags.max_attempts > 0) options.max_attempts = flags.max_attempts;
  if (const std::string why = options.Validate(); !why.empty()) return ReportError(InvalidArgument(why));

  std::string api_key;
  if (!options.api_key_env.empty()) {
    const char* value = std::getenv(options.api_key_env.c_str());
    if (value != nullptr) {
      api_key = value;
    } else if (!flags.api_key_env.empty()) {
      return ReportError(InvalidArgument("--api-key-env: environment variable '" + options.api_key_env +
                                         "' is not set"));
    } else {
      Logger().warn("environment variable '{}' is not set; sending no API key", options.api_key_env);
    }
  }

  const std::string prompts_dir = flags.prompts_dir.empty() ? DataFilePath("prompts") : flags.prompts_dir;
  Result<rs::PromptSet> prompts = rs::LoadPromptSet(prompts_dir);
  if (!prompts.ok()) return ReportError(prompts.status());

  std::vector<rs::Keyframe> keyframes;
  for (std::size_t i = 0; i < flags.images.size(); ++i) {
    Result<rs::Image> image = rs::LoadImageFile(flags.images[i]);
    if (!image.ok()) return ReportError(image.status());
    keyframes.push_back(rs::Keyframe{i + 1, 0.0, std::move(image).value()});
  }
  rs::VlmRequest request;
  if (flags.task == 0) {
    request = rs::Task0Request{flags.instruction, flags.k};
  } else if (flags.task == 1) {
    if (keyframes.empty()) return ReportError(InvalidArgument("--image: task 1 needs at least one image"));
    request = rs::Task1Request{flags.instruction, keyframes};
  } else {
    if (keyframes.empty()) return ReportError(InvalidArgument("--image: task 2 needs at least one image"));
    if (flags.candidates_path.empty()) return ReportError(InvalidArgument("--candidates: task 2 needs a candidates file"));
    rs::Task2Request r2{flags.instruction, {}};
    for (rs::Keyframe& k : keyframes) r2.keyframes.push_back(rs::TaskKeyframe{std::move(k), {}});
    if (Status s = ReadCandidates(flags.candidates_path, &r2.keyframes); !s.ok()) return ReportError(s);
    request = std::move(r2);
  }
  if (Status s = rs::ValidateRequest(request); !s.ok()) return ReportError(s);

  SteadyClock clock;
  rs::OpenAiCompatibleVlm vlm(options, std::move(prompts).value(), api_key, clock);
  Logger().info("asking {} ({})", vlm.Endpoint(), rs::VlmTaskName(rs::TaskOf(request)));
  const rs::BackendReply reply = vlm.Answer(request, clock.NowSeconds(), std::stop_token{});
  Status outcome = reply.status;
  std::optional<rs::VlmAnswerValue> answer;
  if (outcome.ok()) {
    Result<rs::VlmAnswerValue> parsed = rs::ParseAnswer(reply.raw_text, request);
    if (parsed.ok()) {
      answer = std::move(parsed).value();
    } else {
      outcome = parsed.status();
    }
  }

  if (flags.json_output) {
    json out;
    out["endpoint"] = vlm.Endpoint();
    out["model"] = options.model;
    out["task"] = rs::VlmTaskName(rs::TaskOf(request));
    out["status"] = outcome.ok() ? "ok" : (reply.status.ok() ? "invalid_answer" : "failed");
    out["error"] = outcome.ok() ? "" : outcome.ToString();
    out["latency_s"] = reply.usage.latency_s;
    out["attempts"] = reply.usage.attempts;
    out["http_status"] = reply.usage.http_status;
    out["usage"] = {{"prompt_tokens", reply.usage.prompt_tokens},
                    {"completion_tokens", reply.usage.completion_tokens},
                    {"total_tokens", reply.usage.total_tokens}};
    out["raw_text"] = reply.raw_text;
    out["answer"] = answer ? rs::AnswerValueToJson(*answer) : json(nullptr);
    std::cout << JsonText(out, 2) << "\n";
  } else {
    std::cout << "status: " << (outcome.ok() ? "ok" : outcome.ToString()) << "\n"
              << "latency: " << reply.usage.latency_s << " s, attempts: " << reply.usage.attempts
              << ", tokens: " << reply.usage.total_tokens << "\n";
    if (!reply.raw_text.empty()) std::cout << "reply: " << reply.raw_text << "\n";
    if (answer) std::cout << "answer: " << JsonText(rs::AnswerValueToJson(*answer)) << "\n";
  }
  if (outcome.ok()) return kExitOk;
  return reply.status.ok() ? kExitFailure : ExitCodeFor(outcome);
}

}  // namespace

void AddVlmCommand(CLI::App& app, Action* action) {
  CLI::App* vlm = app.add_subcommand("vlm", "Talk to a vision-language model endpoint");
  vlm->require_subcommand(1);
  CLI::App* ask = vlm->add_subcommand("ask", "Send one Task 0/1/2 query to an OpenAI-compatible endpoint and print the answer");
  auto flags = std::make_shared<VlmAskFlags>();
  ask->add_option("--config", flags->config_path, "YAML file with OpenAiClientOptions (flags override it)");
  ask->add_option("--base-url", flags->base_url,
                  "API root, e.g. https://dashscope.aliyuncs.com/compatible-mode/v1, http://localhost:11434/v1");
  ask->add_option("--model", flags->model, "model name, e.g. qwen-vl-max");
  ask->add_option("--api-key-env", flags->api_key_env, "name of the environment variable holding the API key");
  ask->add_option("--prompts", flags->prompts_dir,
                  "directory with system.txt and task0/1/2.txt (default: DATA/prompts, see --data-dir)");
  ask->add_option("--task", flags->task, "0: top-K categories, 1: value per image, 2: pick the target candidate")
      ->check(CLI::Range(0, 2))
      ->capture_default_str();
  ask->add_option("--instruction", flags->instruction, "what to find, e.g. \"the tent on the beach\"")
      ->required()
      ->check(TextCheck());
  ask->add_option("--k", flags->k, "task 0: number of categories")->check(CLI::PositiveNumber)->capture_default_str();
  ask->add_option("--image", flags->images, "PNG or JPEG keyframe (repeat for several)");
  ask->add_option("--candidates", flags->candidates_path,
                  "task 2: JSON list [{\"image\": 1, \"id\": 17, \"category\": \"bench\", \"box\": [x0, y0, x1, y1]}]");
  ask->add_option("--timeout", flags->timeout_s, "per-attempt timeout [s] (overrides the config)");
  ask->add_option("--max-attempts", flags->max_attempts, "attempts including retries (overrides the config)");
  ask->add_flag("--json", flags->json_output, "print one JSON object on stdout");
  ask->callback([action, flags] { *action = [flags] { return RunVlmAsk(*flags); }; });
}

}  // namespace airhunt::app
