#pragma once
/// @file
/// Prompt templates live in data files (data/prompts/*.txt), not in C++ strings, so they can be
/// tuned without a rebuild. A placeholder is `{name}` with name matching [a-z_][a-z0-9_]*; any
/// other brace is literal text, so the JSON examples a prompt shows need no escaping.

#include <map>
#include <string>
#include <vector>

#include "airhunt/core/status.hpp"
#include "airhunt/reasoning/vlm_types.hpp"

namespace airhunt::reasoning {

/// A parsed prompt text: literal pieces and placeholders.
class PromptTemplate {
 public:
  PromptTemplate() = default;

  /// Parses `text`. Errors (kParseError) name `source_name` and the line: a placeholder that is
  /// not in `allowed`, or a name from `required` that the text never uses.
  static Result<PromptTemplate> Parse(const std::string& text, const std::string& source_name,
                                      const std::vector<std::string>& allowed,
                                      const std::vector<std::string>& required);
  /// Reads and parses a file; a missing file is kNotFound naming the path.
  static Result<PromptTemplate> LoadFile(const std::string& path, const std::vector<std::string>& allowed,
                                         const std::vector<std::string>& required);

  /// The text with every placeholder replaced by `values[name]`. Throws std::invalid_argument
  /// when the template uses a name that `values` lacks (a bug in the caller, not in the file).
  [[nodiscard]] std::string Render(const std::map<std::string, std::string>& values) const;

  /// Placeholder names in order of appearance (with repeats).
  [[nodiscard]] std::vector<std::string> Placeholders() const;
  [[nodiscard]] const std::string& source_name() const { return source_name_; }

 private:
  struct Piece {
    bool is_placeholder = false;
    std::string text;  // literal text, or the placeholder name
  };
  std::vector<Piece> pieces_;
  std::string source_name_;
};

/// The four prompt files of the VLM tasks.
struct PromptSet {
  PromptTemplate system;  ///< system.txt: the role and the answer rules; no placeholders
  PromptTemplate task0;   ///< task0.txt: {instruction} {k}
  PromptTemplate task1;   ///< task1.txt: {instruction} and optionally {num_images}
  PromptTemplate task2;   ///< task2.txt: {instruction} {candidates}, optionally {num_images} {distance_rule}
};

/// Loads system.txt, task0.txt, task1.txt and task2.txt from `directory` (e.g. data/prompts).
/// The first missing or malformed file is reported by name.
Result<PromptSet> LoadPromptSet(const std::string& directory);

/// The user-message text for a request: the task template with its placeholders filled in.
/// Images are numbered from 1 in the order of the request ("Image 1", "Image 2", ...).
[[nodiscard]] std::string RenderUserPrompt(const PromptSet& prompts, const VlmRequest& request);

/// Task 2's {candidates} block: one line per candidate, grouped by image, e.g.
/// `Image 1: object 17 "bench" score 0.62 box [x_min=10, y_min=20, x_max=80, y_max=96]`.
[[nodiscard]] std::string FormatCandidates(const Task2Request& request);

/// Task 2's {distance_rule}: "" for a request at any distance, else the sentence that asks for a
/// target within Task2Request::within_m (appended to the prompt when task2.txt does not place it).
[[nodiscard]] std::string DistanceRule(const Task2Request& request);

}  // namespace airhunt::reasoning
