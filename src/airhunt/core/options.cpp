#include "airhunt/core/options.hpp"

#include <fmt/format.h>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "airhunt/core/input_file.hpp"
#include "airhunt/core/rng.hpp"

namespace airhunt {
namespace {

std::string JoinPath(const std::string& prefix, std::string_view name) {
  return prefix.empty() ? std::string(name) : prefix + "." + std::string(name);
}

std::string LineOf(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return "";
  return " (line " + std::to_string(mark.line + 1) + ")";
}

std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar: return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Null: return "nothing (null)";
    default: return "an undefined value";
  }
}

// yaml-cpp keeps every copy of a repeated key and a lookup returns the first: `a: 1` then `a: 2`
// silently meant 1. Every mapping of the document is checked before any field is read. Aliases
// can make a small document a huge tree; the walk stops after kMaxNodes nodes or kMaxDepth
// levels (far above any config).
class DuplicateKeyFinder {
 public:
  explicit DuplicateKeyFinder(std::string source) : source_(std::move(source)) {}

  void Walk(const YAML::Node& node, const std::string& path, int depth = 0) {
    if (++visited_ > kMaxNodes || depth > kMaxDepth) return;
    if (node.IsMap()) {
      std::map<std::string, int> first_line;
      for (const auto& kv : node) {
        if (!kv.first.IsScalar()) continue;  // a complex key: no config has one; reported as unknown
        const std::string key = kv.first.Scalar();
        const int line = kv.first.Mark().line + 1;
        const auto [it, inserted] = first_line.emplace(key, line);
        if (!inserted) {
          errors_.push_back((source_.empty() ? "" : source_ + ": ") + "key '" + JoinPath(path, key) + "'" +
                            LineOf(kv.first) + ": duplicate key (first at line " + std::to_string(it->second) + ")");
        }
        Walk(kv.second, JoinPath(path, key), depth + 1);
      }
    } else if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) Walk(node[i], path + "[" + std::to_string(i) + "]", depth + 1);
    }
  }
  [[nodiscard]] const std::vector<std::string>& errors() const { return errors_; }

 private:
  static constexpr std::size_t kMaxNodes = 1'000'000;
  static constexpr int kMaxDepth = 256;
  std::string source_;
  std::size_t visited_ = 0;
  std::vector<std::string> errors_;
};

// Reads fields from a YAML mapping, recording every key it consumed so the rest can be reported.
class YamlReader final : public FieldVisitor {
 public:
  YamlReader(YAML::Node root, std::string source, std::string prefix) : source_(std::move(source)) {
    frames_.push_back(Frame{std::move(root), std::move(prefix), {}});
  }

  void Field(std::string_view name, double* value, std::string_view) override { Read(name, value, "a number"); }
  void Field(std::string_view name, int* value, std::string_view) override { Read(name, value, "an integer"); }
  void Field(std::string_view name, std::int64_t* value, std::string_view) override {
    Read(name, value, "an integer");
  }
  void Field(std::string_view name, std::uint64_t* value, std::string_view) override {
    Read(name, value, "a non-negative integer");
  }
  void Field(std::string_view name, bool* value, std::string_view) override {
    Read(name, value, "a boolean (true/false)");
  }
  void Field(std::string_view name, std::string* value, std::string_view) override {
    Read(name, value, "a string");
  }
  void Field(std::string_view name, std::vector<double>* value, std::string_view) override {
    ReadList(name, value, "a list of numbers");
  }
  void Field(std::string_view name, std::vector<std::string>* value, std::string_view) override {
    ReadList(name, value, "a list of strings");
  }

  // Checks the outermost frame's leftovers; call once after visiting.
  void Finish() { ReportUnknownKeys(frames_.back()); }
  [[nodiscard]] const std::vector<std::string>& errors() const { return errors_; }

 protected:
  bool BeginSection(std::string_view name, std::string_view) override {
    Frame& top = frames_.back();
    top.seen.insert(std::string(name));
    if (!top.node.IsMap()) return false;
    YAML::Node child = top.node[std::string(name)];
    if (!child.IsDefined() || child.IsNull()) {
      // Absent section: keep defaults, but still walk it so enum fields keep their values.
      frames_.push_back(Frame{YAML::Node(YAML::NodeType::Map), JoinPath(top.path, name), {}});
      return true;
    }
    if (!child.IsMap()) {
      Error(JoinPath(top.path, name), child, "expected a mapping of options, got " + Describe(child));
      frames_.push_back(Frame{YAML::Node(YAML::NodeType::Map), JoinPath(top.path, name), {}});
      return true;
    }
    frames_.push_back(Frame{child, JoinPath(top.path, name), {}});
    return true;
  }
  void EndSection() override {
    ReportUnknownKeys(frames_.back());
    frames_.pop_back();
  }
  void ReportBadValue(std::string_view name, const std::string& why) override {
    const Frame& top = frames_.back();
    YAML::Node child = top.node.IsMap() ? top.node[std::string(name)] : YAML::Node();
    Error(JoinPath(top.path, name), child, why);
  }

 private:
  struct Frame {
    YAML::Node node;
    std::string path;
    std::set<std::string> seen;
  };

  void Error(const std::string& path, const YAML::Node& node, const std::string& why) {
    std::string where = source_.empty() ? "" : source_ + ": ";
    errors_.push_back(where + "key '" + path + "'" + (node.IsDefined() ? LineOf(node) : "") + ": " + why);
  }

  template <class T>
  void Read(std::string_view name, T* value, const char* expected) {
    if (RetiredMessage(name) != nullptr) return;  // left unseen: ReportUnknownKeys names it
    Frame& top = frames_.back();
    top.seen.insert(std::string(name));
    if (!top.node.IsMap()) return;
    YAML::Node child = top.node[std::string(name)];
    if (!child.IsDefined()) return;
    if (!child.IsScalar()) {
      Error(JoinPath(top.path, name), child, std::string("expected ") + expected + ", got " + Describe(child));
      return;
    }
    try {
      if constexpr (std::is_same_v<T, std::uint64_t>) {
        if (!child.Scalar().empty() && child.Scalar()[0] == '-') throw YAML::BadConversion(child.Mark());
      }
      *value = child.as<T>();
    } catch (const YAML::Exception&) {
      Error(JoinPath(top.path, name), child, std::string("expected ") + expected + ", got " + Describe(child));
    }
  }

  template <class T>
  void ReadList(std::string_view name, std::vector<T>* value, const char* expected) {
    if (RetiredMessage(name) != nullptr) return;
    Frame& top = frames_.back();
    top.seen.insert(std::string(name));
    if (!top.node.IsMap()) return;
    YAML::Node child = top.node[std::string(name)];
    if (!child.IsDefined()) return;
    if (!child.IsSequence()) {
      Error(JoinPath(top.path, name), child, std::string("expected ") + expected + ", got " + Describe(child));
      return;
    }
    std::vector<T> out;
    for (std::size_t i = 0; i < child.size(); ++i) {
      try {
        if (!child[i].IsScalar()) throw YAML::BadConversion(child[i].Mark());
        out.push_back(child[i].as<T>());
      } catch (const YAML::Exception&) {
        Error(JoinPath(top.path, name) + "[" + std::to_string(i) + "]", child[i],
              std::string("expected ") + expected + ", got " + Describe(child[i]));
        return;
      }
    }
    *value = std::move(out);
  }

  void ReportUnknownKeys(const Frame& frame) {
    if (!frame.node.IsMap()) return;
    for (const auto& kv : frame.node) {
      const std::string key = kv.first.Scalar();
      if (frame.seen.count(key) != 0) continue;
      if (const std::string* retired = RetiredMessage(key)) {
        Error(JoinPath(frame.path, key), kv.first, *retired);
      } else {
        std::string known;
        for (const auto& k : frame.seen) known += (known.empty() ? "" : ", ") + k;
        Error(JoinPath(frame.path, key), kv.first,
              "unknown key" + (known.empty() ? std::string() : "; known keys here: " + known));
      }
    }
  }

  std::string source_;
  std::vector<Frame> frames_;
  std::vector<std::string> errors_;
};

// Writes fields as a YAML document with each field's documentation as a comment.
class YamlWriter final : public FieldVisitor {
 public:
  YamlWriter() { out_ << YAML::BeginMap; }
  std::string Finish() {
    out_ << YAML::EndMap;
    return std::string(out_.c_str()) + "\n";
  }

  void Field(std::string_view name, double* value, std::string_view doc) override { Write(name, *value, doc); }
  void Field(std::string_view name, int* value, std::string_view doc) override { Write(name, *value, doc); }
  void Field(std::string_view name, std::int64_t* value, std::string_view doc) override { Write(name, *value, doc); }
  void Field(std::string_view name, std::uint64_t* value, std::string_view doc) override { Write(name, *value, doc); }
  void Field(std::string_view name, bool* value, std::string_view doc) override { Write(name, *value, doc); }
  void Field(std::string_view name, std::string* value, std::string_view doc) override { Write(name, *value, doc); }
  void Field(std::string_view name, std::vector<double>* value, std::string_view doc) override {
    if (RetiredMessage(name) != nullptr) return;
    out_ << YAML::Key << std::string(name) << YAML::Value << YAML::Flow << *value;
    Comment(doc);
  }
  void Field(std::string_view name, std::vector<std::string>* value, std::string_view doc) override {
    if (RetiredMessage(name) != nullptr) return;
    out_ << YAML::Key << std::string(name) << YAML::Value << YAML::Flow << *value;
    Comment(doc);
  }

 protected:
  bool BeginSection(std::string_view name, std::string_view doc) override {
    // The section's doc after its key ("sim:  # simulated drone and sensors"); before the key it
    // was emitted at the end of the previous field's line.
    out_ << YAML::Key << std::string(name) << YAML::Value;
    Comment(doc);
    out_ << YAML::BeginMap;
    return true;
  }
  void EndSection() override { out_ << YAML::EndMap; }
  void ReportBadValue(std::string_view, const std::string&) override {}

 private:
  void Comment(std::string_view doc) {
    if (!doc.empty()) out_ << YAML::Comment(std::string(doc));
  }
  template <class T>
  void Write(std::string_view name, const T& value, std::string_view doc) {
    if (RetiredMessage(name) != nullptr) return;
    out_ << YAML::Key << std::string(name) << YAML::Value;
    if constexpr (std::is_same_v<T, double>) {
      // The shortest text that reads back as the same double ("0.9", not "0.90000000000000002").
      if (std::isfinite(value)) {
        out_ << fmt::format("{}", value);
      } else {
        out_ << YAML::Precision(17) << value;
      }
    } else {
      out_ << value;
    }
    Comment(doc);
  }
  YAML::Emitter out_;
};

// Hashes names and values in visiting order (FNV-1a over a canonical text form).
class Hasher final : public FieldVisitor {
 public:
  std::uint64_t hash() const { return hash_; }
  void Field(std::string_view name, double* value, std::string_view) override {
    std::uint64_t bits;
    std::memcpy(&bits, value, sizeof bits);
    MixField(name, std::to_string(bits));
  }
  void Field(std::string_view name, int* value, std::string_view) override { MixField(name, std::to_string(*value)); }
  void Field(std::string_view name, std::int64_t* value, std::string_view) override {
    MixField(name, std::to_string(*value));
  }
  void Field(std::string_view name, std::uint64_t* value, std::string_view) override {
    MixField(name, std::to_string(*value));
  }
  void Field(std::string_view name, bool* value, std::string_view) override { MixField(name, *value ? "1" : "0"); }
  void Field(std::string_view name, std::string* value, std::string_view) override { MixField(name, *value); }
  void Field(std::string_view name, std::vector<double>* value, std::string_view) override {
    std::string s;
    for (double d : *value) {
      std::uint64_t bits;
      std::memcpy(&bits, &d, sizeof bits);
      s += std::to_string(bits) + ",";
    }
    MixField(name, s);
  }
  void Field(std::string_view name, std::vector<std::string>* value, std::string_view) override {
    std::string s;
    for (const auto& v : *value) s += std::to_string(v.size()) + ":" + v;
    MixField(name, s);
  }

 protected:
  bool BeginSection(std::string_view name, std::string_view) override {
    Mix(name, "{");
    return true;
  }
  void EndSection() override { Mix("", "}"); }
  void ReportBadValue(std::string_view, const std::string&) override {}

 private:
  void MixField(std::string_view name, std::string_view value) {
    if (RetiredMessage(name) == nullptr) Mix(name, value);
  }
  void Mix(std::string_view name, std::string_view value) {
    hash_ = SplitMix64(hash_ ^ HashName(name));
    hash_ = SplitMix64(hash_ ^ HashName(value));
  }
  std::uint64_t hash_ = 0x414952484E54ULL;
};

}  // namespace

void FieldVisitor::Retire(std::string_view path, std::string_view message) {
  std::string full;
  for (const std::string& p : path_) full += p + ".";
  full += path;
  retired_.emplace_back(std::move(full), std::string(message));
}

const std::string* FieldVisitor::RetiredMessage(std::string_view name) const {
  if (retired_.empty()) return nullptr;
  std::string full;
  for (const std::string& p : path_) full += p + ".";
  full += name;
  for (const auto& [path, message] : retired_) {
    if (path == full) return &message;
  }
  return nullptr;
}

Status ReadTextFile(const std::string& path, std::string* text) {
  AIRHUNT_RETURN_IF_ERROR(CheckInputFile(path, "file", kMaxTextFileBytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound("cannot open file '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return IoError("error while reading '" + path + "'");
  *text = ss.str();
  return Status::Ok();
}

namespace {

// One error per line, the first kMaxShown of them: a generated file with 500 000 unknown keys
// printed 194 MB of errors.
std::string JoinErrors(const std::vector<std::string>& errors) {
  constexpr std::size_t kMaxShown = 20;
  std::string message;
  for (std::size_t i = 0; i < errors.size() && i < kMaxShown; ++i) message += (i == 0 ? "" : "\n") + errors[i];
  if (errors.size() > kMaxShown) message += "\n... and " + std::to_string(errors.size() - kMaxShown) + " more errors";
  return message;
}

}  // namespace

namespace internal {

Status LoadFromYamlImpl(const std::string& yaml_text, const std::string& source_name,
                        const std::string& section, void* opts, void (*visit)(FieldVisitor&, void*)) {
  const std::string where = source_name.empty() ? "" : source_name + ": ";
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    return ParseError(where + "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                      std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (root.IsNull() || !root.IsDefined()) return Status::Ok();  // empty document: all defaults
  if (!root.IsMap()) return InvalidArgument(where + "expected a mapping of options at the top level");
  DuplicateKeyFinder duplicates(source_name);
  duplicates.Walk(root, "");
  if (!duplicates.errors().empty()) {
    return InvalidArgument(JoinErrors(duplicates.errors()));
  }
  YAML::Node node = root;
  if (!section.empty()) {
    node = root[section];
    if (!node.IsDefined() || node.IsNull()) return Status::Ok();
    if (!node.IsMap()) {
      return InvalidArgument(where + "key '" + section + "'" + LineOf(node) + ": expected a mapping of options");
    }
  }
  YamlReader reader(node, source_name, section);
  visit(reader, opts);
  reader.Finish();
  if (!reader.errors().empty()) {
    return InvalidArgument(JoinErrors(reader.errors()));
  }
  return Status::Ok();
}

std::string DumpToYamlImpl(void* opts, void (*visit)(FieldVisitor&, void*)) {
  YamlWriter writer;
  visit(writer, opts);
  return writer.Finish();
}

std::uint64_t HashImpl(void* opts, void (*visit)(FieldVisitor&, void*)) {
  Hasher hasher;
  visit(hasher, opts);
  return hasher.hash();
}

}  // namespace internal
std::string FormatValue(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string FieldError(std::string_view name, double value, std::string_view why) {
  std::string out(name);
  out += " = ";
  out += FormatValue(value);
  out += ": ";
  out += why;
  return out;
}

std::string ProbabilityError(std::string_view name, double p) {
  return p >= 0.0 && p <= 1.0 ? std::string() : FieldError(name, p, "must be in [0, 1]");
}

}  // namespace airhunt
