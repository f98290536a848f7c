#include "airhunt/reasoning/prompt_template.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "airhunt/core/options.hpp"
#include "airhunt/core/text.hpp"

namespace airhunt::reasoning {
namespace {

bool IsNameStart(char c) { return (c >= 'a' && c <= 'z') || c == '_'; }
bool IsNameChar(char c) { return IsNameStart(c) || (c >= '0' && c <= '9'); }

std::string JoinBraced(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "{" : ", {") + n + "}";
  return out.empty() ? "none" : out;
}

std::string FormatPixels(double x) {
  // Boxes are whole pixels in practice; print integers without a decimal tail.
  std::ostringstream out;
  if (std::abs(x - std::round(x)) < 1e-9) {
    out << static_cast<long long>(std::llround(x));
  } else {
    out.precision(1);
    out << std::fixed << x;
  }
  return out.str();
}

}  // namespace

Result<PromptTemplate> PromptTemplate::Parse(const std::string& text, const std::string& source_name,
                                             const std::vector<std::string>& allowed,
                                             const std::vector<std::string>& required) {
  // The prompt travels as JSON text: a byte that is not UTF-8 would make every request fail.
  if (const std::string why = Utf8Error(text); !why.empty()) {
    return ParseError("prompt file '" + source_name + "': " + why);
  }
  PromptTemplate t;
  t.source_name_ = source_name;
  std::string literal;
  int line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '{' && i + 1 < text.size() && IsNameStart(text[i + 1])) {
      std::size_t j = i + 1;
      while (j < text.size() && IsNameChar(text[j])) ++j;
      if (j < text.size() && text[j] == '}') {
        const std::string name = text.substr(i + 1, j - i - 1);
        if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
          return ParseError("prompt file '" + source_name + "' line " + std::to_string(line) +
                            ": unknown placeholder {" + name + "}; known placeholders: " + JoinBraced(allowed));
        }
        if (!literal.empty()) t.pieces_.push_back({false, std::move(literal)});
        literal.clear();
        t.pieces_.push_back({true, name});
        i = j;
        continue;
      }
    }
    if (c == '\n') ++line;
    literal += c;
  }
  if (!literal.empty()) t.pieces_.push_back({false, std::move(literal)});
  const std::vector<std::string> used = t.Placeholders();
  for (const std::string& name : required) {
    if (std::find(used.begin(), used.end(), name) == used.end()) {
      return ParseError("prompt file '" + source_name + "': required placeholder {" + name + "} is missing");
    }
  }
  if (t.pieces_.empty()) return ParseError("prompt file '" + source_name + "': is empty");
  return t;
}

Result<PromptTemplate> PromptTemplate::LoadFile(const std::string& path, const std::vector<std::string>& allowed,
                                                const std::vector<std::string>& required) {
  std::string text;
  if (Status s = ReadTextFile(path, &text); !s.ok()) {
    return Status(s.code(), "prompt file '" + path + "': " + s.message());
  }
  return Parse(text, path, allowed, required);
}

std::string PromptTemplate::Render(const std::map<std::string, std::string>& values) const {
  std::string out;
  for (const Piece& p : pieces_) {
    if (!p.is_placeholder) {
      out += p.text;
      continue;
    }
    const auto it = values.find(p.text);
    if (it == values.end()) {
      throw std::invalid_argument("PromptTemplate::Render: no value for {" + p.text + "} used by '" +
                                  source_name_ + "'");
    }
    out += it->second;
  }
  return out;
}

std::vector<std::string> PromptTemplate::Placeholders() const {
  std::vector<std::string> names;
  for (const Piece& p : pieces_) {
    if (p.is_placeholder) names.push_back(p.text);
  }
  return names;
}

Result<PromptSet> LoadPromptSet(const std::string& directory) {
  const std::string dir = directory.empty() || directory.back() == '/' ? directory : directory + "/";
  PromptSet set;
  struct Spec {
    const char* file;
    PromptTemplate* target;
    std::vector<std::string> allowed;
    std::vector<std::string> required;
  };
  const Spec specs[] = {
      {"system.txt", &set.system, {}, {}},
      {"task0.txt", &set.task0, {"instruction", "k"}, {"instruction", "k"}},
      {"task1.txt", &set.task1, {"instruction", "num_images"}, {"instruction"}},
      {"task2.txt", &set.task2, {"instruction", "num_images", "candidates", "distance_rule"}, {"instruction", "candidates"}},
  };
  for (const Spec& spec : specs) {
    Result<PromptTemplate> t = PromptTemplate::LoadFile(dir + spec.file, spec.allowed, spec.required);
    if (!t.ok()) return t.status();
    *spec.target = std::move(t).value();
  }
  return set;
}

std::string DistanceRule(const Task2Request& request) {
  if (request.within_m <= 0.0) return "";
  std::ostringstream s;
  s << "Answer found only if the target is within " << request.within_m
    << " m of the camera; judge its distance from how large it appears. If it is visible but farther away, answer "
       "that none matches.";
  return s.str();
}

std::string FormatCandidates(const Task2Request& request) {
  std::ostringstream out;
  for (std::size_t i = 0; i < request.keyframes.size(); ++i) {
    const TaskKeyframe& tk = request.keyframes[i];
    if (tk.candidates.empty()) {
      out << "Image " << (i + 1) << ": no candidates\n";
      continue;
    }
    for (const CandidateObject& c : tk.candidates) {
      std::ostringstream score;
      score.precision(2);
      score << std::fixed << c.score;
      out << "Image " << (i + 1) << ": object " << c.id << " \"" << c.category << "\" score " << score.str()
          << " box [x_min=" << FormatPixels(c.box.x_min) << ", y_min=" << FormatPixels(c.box.y_min)
          << ", x_max=" << FormatPixels(c.box.x_max) << ", y_max=" << FormatPixels(c.box.y_max) << "]\n";
    }
  }
  std::string s = out.str();
  if (!s.empty() && s.back() == '\n') s.pop_back();
  return s;
}

std::string RenderUserPrompt(const PromptSet& prompts, const VlmRequest& request) {
  if (const auto* r0 = std::get_if<Task0Request>(&request)) {
    return prompts.task0.Render({{"instruction", r0->instruction}, {"k", std::to_string(r0->k)}});
  }
  if (const auto* r1 = std::get_if<Task1Request>(&request)) {
    return prompts.task1.Render(
        {{"instruction", r1->instruction}, {"num_images", std::to_string(r1->keyframes.size())}});
  }
  const auto& r2 = std::get<Task2Request>(request);
  const std::string rule = DistanceRule(r2);
  std::string text = prompts.task2.Render({{"instruction", r2.instruction},
                                           {"num_images", std::to_string(r2.keyframes.size())},
                                           {"candidates", FormatCandidates(r2)},
                                           {"distance_rule", rule}});
  // A prompt file without {distance_rule} still states it: the question is not the same without it.
  const std::vector<std::string> used = prompts.task2.Placeholders();
  if (!rule.empty() && std::find(used.begin(), used.end(), "distance_rule") == used.end()) text += "\n" + rule + "\n";
  return text;
}

}  // namespace airhunt::reasoning
