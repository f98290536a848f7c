#include "airhunt/reasoning/answer_parser.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

namespace airhunt::reasoning {
namespace {

using nlohmann::json;

std::string Preview(const std::string& text) {
  constexpr std::size_t kMax = 80;
  std::string p = text.substr(0, kMax);
  for (char& c : p) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  return "'" + p + (text.size() > kMax ? "...'" : "'");
}

std::string Describe(const json& j) {
  std::string d = j.dump();
  if (d.size() > 60) d = d.substr(0, 60) + "...";
  return d;
}

Status FieldError(const char* task, const std::string& field, const std::string& what) {
  return ParseError(std::string(task) + " answer: field '" + field + "': " + what);
}

// Index of the '}' that closes the '{' at `open`, skipping braces inside strings; npos if none.
std::size_t MatchingBrace(const std::string& s, std::size_t open) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = open; i < s.size(); ++i) {
    const char c = s[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '{') {
      ++depth;
    } else if (c == '}') {
      if (--depth == 0) return i;
    }
  }
  return std::string::npos;
}

std::optional<json> FirstObjectIn(const std::string& s) {
  for (std::size_t open = s.find('{'); open != std::string::npos; open = s.find('{', open + 1)) {
    const std::size_t close = MatchingBrace(s, open);
    if (close == std::string::npos) continue;
    json j = json::parse(s.begin() + static_cast<std::ptrdiff_t>(open),
                         s.begin() + static_cast<std::ptrdiff_t>(close) + 1, nullptr,
                         /*allow_exceptions=*/false, /*ignore_comments=*/true);
    if (j.is_object()) return j;
  }
  return std::nullopt;
}

// Whole numbers given as 2 or 2.0; a digit string "2" too (models often quote ids).
std::optional<std::int64_t> AsInteger(const json& j) {
  if (j.is_number_integer()) return j.get<std::int64_t>();
  if (j.is_number_float()) {
    const double d = j.get<double>();
    if (std::isfinite(d) && d == std::floor(d) && std::abs(d) < 9e15) return static_cast<std::int64_t>(d);
    return std::nullopt;
  }
  if (j.is_string()) {
    const std::string& s = j.get_ref<const std::string&>();
    if (s.empty() || s.size() > 15) return std::nullopt;
    const bool digits = std::all_of(s.begin() + (s[0] == '-' ? 1 : 0), s.end(),
                                    [](unsigned char c) { return std::isdigit(c) != 0; });
    if (!digits || s == "-") return std::nullopt;
    return std::stoll(s);
  }
  return std::nullopt;
}

std::string Trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const std::size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

Result<json> ObjectFor(const char* task, const std::string& text) {
  Result<json> j = ExtractJsonObject(text);
  if (!j.ok()) return ParseError(std::string(task) + " answer: " + j.status().message());
  return j;
}

Result<double> UnitValue(const char* task, const std::string& field, const json& j) {
  if (!j.is_number()) return FieldError(task, field, "expected a number in [0, 1], got " + Describe(j));
  const double v = j.get<double>();
  if (!(v >= 0.0 && v <= 1.0)) return FieldError(task, field, Describe(j) + " is outside [0, 1]");
  return v;
}

}  // namespace

Result<json> ExtractJsonObject(const std::string& text) {
  // A fenced block wins: models put the answer there and prose (with stray braces) around it.
  for (std::size_t fence = text.find("```"); fence != std::string::npos;) {
    std::size_t body = text.find('\n', fence + 3);
    const std::size_t close = text.find("```", fence + 3);
    if (close == std::string::npos) break;
    if (body == std::string::npos || body > close) body = fence + 3;
    if (auto j = FirstObjectIn(text.substr(body, close - body))) return *j;
    fence = text.find("```", close + 3);
  }
  if (auto j = FirstObjectIn(text)) return *j;
  if (Trim(text).empty()) return ParseError("the reply is empty");
  return ParseError("no JSON object found in the reply " + Preview(text));
}

Result<Task0Answer> ParseTask0Answer(const std::string& text, const Task0Request& request) {
  constexpr const char* kTask = "task0";
  Result<json> obj = ObjectFor(kTask, text);
  if (!obj.ok()) return obj.status();
  const json& root = *obj;
  if (!root.contains("categories")) return FieldError(kTask, "categories", "is missing");
  const json& list = root["categories"];
  if (!list.is_array()) return FieldError(kTask, "categories", "expected a list of strings, got " + Describe(list));
  if (list.empty() || static_cast<int>(list.size()) > request.k) {
    return FieldError(kTask, "categories",
                      "expected 1 to " + std::to_string(request.k) + " entries, got " + std::to_string(list.size()));
  }
  Task0Answer answer;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string field = "categories[" + std::to_string(i) + "]";
    if (!list[i].is_string()) return FieldError(kTask, field, "expected a string, got " + Describe(list[i]));
    std::string c = Lower(Trim(list[i].get<std::string>()));
    if (c.empty()) return FieldError(kTask, field, "is empty");
    if (seen.insert(c).second) answer.categories.push_back(std::move(c));
  }
  return answer;
}

Result<Task1Answer> ParseTask1Answer(const std::string& text, const Task1Request& request) {
  constexpr const char* kTask = "task1";
  Result<json> obj = ObjectFor(kTask, text);
  if (!obj.ok()) return obj.status();
  const json& root = *obj;
  if (!root.contains("values")) return FieldError(kTask, "values", "is missing");
  const json& list = root["values"];
  if (!list.is_array()) return FieldError(kTask, "values", "expected a list, got " + Describe(list));
  const std::size_t n = request.keyframes.size();
  if (list.size() != n) {
    return FieldError(kTask, "values",
                      "expected " + std::to_string(n) + " entries (one per image), got " + std::to_string(list.size()));
  }
  Task1Answer answer;
  answer.values.assign(n, 0.0);
  std::vector<bool> filled(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const json& e = list[i];
    const std::string field = "values[" + std::to_string(i) + "]";
    if (e.is_number()) {
      Result<double> v = UnitValue(kTask, field, e);
      if (!v.ok()) return v.status();
      answer.values[i] = *v;
      filled[i] = true;
      continue;
    }
    if (!e.is_object()) {
      return FieldError(kTask, field, "expected a number or {\"image\": i, \"value\": v}, got " + Describe(e));
    }
    if (!e.contains("image")) return FieldError(kTask, field + ".image", "is missing");
    const std::optional<std::int64_t> image = AsInteger(e["image"]);
    if (!image || *image < 1 || *image > static_cast<std::int64_t>(n)) {
      return FieldError(kTask, field + ".image",
                        "expected an image number from 1 to " + std::to_string(n) + ", got " + Describe(e["image"]));
    }
    const std::size_t index = static_cast<std::size_t>(*image - 1);
    if (filled[index]) return FieldError(kTask, field + ".image", "image " + std::to_string(*image) + " appears twice");
    if (!e.contains("value")) return FieldError(kTask, field + ".value", "is missing");
    Result<double> v = UnitValue(kTask, field + ".value", e["value"]);
    if (!v.ok()) return v.status();
    answer.values[index] = *v;
    filled[index] = true;
  }
  return answer;
}

Result<Task2Answer> ParseTask2Answer(const std::string& text, const Task2Request& request) {
  constexpr const char* kTask = "task2";
  Result<json> obj = ObjectFor(kTask, text);
  if (!obj.ok()) return obj.status();
  const json& root = *obj;
  Task2Answer answer;
  if (root.contains("reason")) {
    if (!root["reason"].is_string() && !root["reason"].is_null()) {
      return FieldError(kTask, "reason", "expected a string, got " + Describe(root["reason"]));
    }
    if (root["reason"].is_string()) answer.reason = root["reason"].get<std::string>();
  }
  if (!root.contains("found")) return FieldError(kTask, "found", "is missing");
  if (!root["found"].is_boolean()) {
    return FieldError(kTask, "found", "expected true or false, got " + Describe(root["found"]));
  }
  if (!root["found"].get<bool>()) return answer;

  const std::size_t n = request.keyframes.size();
  if (!root.contains("image")) return FieldError(kTask, "image", "is missing (required when found is true)");
  const std::optional<std::int64_t> image = AsInteger(root["image"]);
  if (!image || *image < 1 || *image > static_cast<std::int64_t>(n)) {
    return FieldError(kTask, "image",
                      "expected an image number from 1 to " + std::to_string(n) + ", got " + Describe(root["image"]));
  }
  if (!root.contains("object_id")) return FieldError(kTask, "object_id", "is missing (required when found is true)");
  const std::optional<std::int64_t> id = AsInteger(root["object_id"]);
  if (!id) return FieldError(kTask, "object_id", "expected an integer id, got " + Describe(root["object_id"]));
  const TaskKeyframe& tk = request.keyframes[static_cast<std::size_t>(*image - 1)];
  const bool known = std::any_of(tk.candidates.begin(), tk.candidates.end(),
                                 [&](const CandidateObject& c) { return c.id == *id; });
  if (!known) {
    std::string ids;
    for (const CandidateObject& c : tk.candidates) ids += (ids.empty() ? "" : ", ") + std::to_string(c.id);
    return FieldError(kTask, "object_id",
                      std::to_string(*id) + " is not a candidate of image " + std::to_string(*image) +
                          " (candidates: " + (ids.empty() ? "none" : ids) + ")");
  }
  answer.found = true;
  answer.keyframe_index = static_cast<int>(*image - 1);
  answer.object_id = *id;
  return answer;
}

Result<VlmAnswerValue> ParseAnswer(const std::string& text, const VlmRequest& request) {
  return std::visit(
      [&](const auto& r) -> Result<VlmAnswerValue> {
        using R = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<R, Task0Request>) {
          Result<Task0Answer> a = ParseTask0Answer(text, r);
          if (!a.ok()) return a.status();
          return VlmAnswerValue(std::move(a).value());
        } else if constexpr (std::is_same_v<R, Task1Request>) {
          Result<Task1Answer> a = ParseTask1Answer(text, r);
          if (!a.ok()) return a.status();
          return VlmAnswerValue(std::move(a).value());
        } else {
          Result<Task2Answer> a = ParseTask2Answer(text, r);
          if (!a.ok()) return a.status();
          return VlmAnswerValue(std::move(a).value());
        }
      },
      request);
}

}  // namespace airhunt::reasoning
