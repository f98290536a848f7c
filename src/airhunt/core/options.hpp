#pragma once
/// @file
/// One config schema (STYLE.md habit 4): every Options struct lists its fields once, in a
/// `VisitFields(FieldVisitor&, MyOptions&)` function found by argument-dependent lookup, and that
/// one list drives YAML loading (unknown keys and wrong types are errors naming the key path and
/// line), YAML writing (the effective config saved next to every output) and hashing.
///
/// Example:
/// @code
///   struct FooOptions {
///     double radius_m = 2.0;   // search radius
///     int max_iterations = 100;
///     std::string Validate() const;  // "" when valid, else what is wrong
///   };
///   inline void VisitFields(FieldVisitor& v, FooOptions& o) {
///     v.Field("radius_m", &o.radius_m, "search radius [m]");
///     v.Field("max_iterations", &o.max_iterations, "iteration cap");
///   }
/// @endcode

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "airhunt/core/status.hpp"

namespace airhunt {

/// Walks the fields of an Options struct. Implementations read, write or hash them.
class FieldVisitor {
 public:
  virtual ~FieldVisitor() = default;

  virtual void Field(std::string_view name, double* value, std::string_view doc = {}) = 0;
  virtual void Field(std::string_view name, int* value, std::string_view doc = {}) = 0;
  virtual void Field(std::string_view name, std::int64_t* value, std::string_view doc = {}) = 0;
  virtual void Field(std::string_view name, std::uint64_t* value, std::string_view doc = {}) = 0;
  virtual void Field(std::string_view name, bool* value, std::string_view doc = {}) = 0;
  virtual void Field(std::string_view name, std::string* value, std::string_view doc = {}) = 0;
  virtual void Field(std::string_view name, std::vector<double>* value, std::string_view doc = {}) = 0;
  virtual void Field(std::string_view name, std::vector<std::string>* value, std::string_view doc = {}) = 0;

  /// A nested Options struct under key `name`.
  template <class T>
  void Section(std::string_view name, T* sub, std::string_view doc = {}) {
    if (BeginSection(name, doc)) {
      path_.emplace_back(name);
      VisitFields(*this, *sub);
      EndSection();
      path_.pop_back();
    }
  }

  /// A key this config does not have (STYLE.md habit 15): `path` is dotted, relative to the
  /// section being visited, and names a key that was renamed or removed, or a field of a nested
  /// struct that the enclosing config sets itself (from another key, the method, the vehicle).
  /// Reading refuses a value there with "key 'PATH' (line N): `message`" (say what replaces it);
  /// writing and hashing skip such a field. Call before visiting the fields it covers.
  void Retire(std::string_view path, std::string_view message);

  /// An enum stored as one of a fixed set of strings.
  template <class E>
  void Enum(std::string_view name, E* value, std::initializer_list<std::pair<const char*, E>> table,
            std::string_view doc = {}) {
    std::string text;
    std::string allowed;
    for (const auto& [n, e] : table) {
      if (e == *value) text = n;
      allowed += allowed.empty() ? "" : ", ";
      allowed += n;
    }
    const std::string full_doc = std::string(doc) + (doc.empty() ? "" : "; ") + "one of: " + allowed;
    Field(name, &text, full_doc);
    for (const auto& [n, e] : table) {
      if (text == n) {
        *value = e;
        return;
      }
    }
    ReportBadValue(name, "'" + text + "' is not one of: " + allowed);
  }

 protected:
  /// Returns false to skip the section (e.g. absent from the YAML being read).
  virtual bool BeginSection(std::string_view name, std::string_view doc) = 0;
  virtual void EndSection() = 0;
  virtual void ReportBadValue(std::string_view name, const std::string& why) = 0;
  /// The message of the retired key `name` of the section being visited, or nullptr.
  [[nodiscard]] const std::string* RetiredMessage(std::string_view name) const;

 private:
  std::vector<std::string> path_;                             // the sections being visited
  std::vector<std::pair<std::string, std::string>> retired_;  // full dotted path, message
};

// Type-erased implementation behind the templates below.
namespace internal {
Status LoadFromYamlImpl(const std::string& yaml_text, const std::string& source_name,
                        const std::string& section, void* opts,
                        void (*visit)(FieldVisitor&, void*));
std::string DumpToYamlImpl(void* opts, void (*visit)(FieldVisitor&, void*));
std::uint64_t HashImpl(void* opts, void (*visit)(FieldVisitor&, void*));
}  // namespace internal

/// Overwrites the fields of `*opts` that appear in `yaml_text` (others keep their defaults).
/// `section` selects a top-level key ("" = the whole document). `source_name` (a file name)
/// prefixes error messages. Errors: a YAML syntax error, an unknown key (with the key path, line,
/// and the known keys), a value of the wrong type or out of an enum's set (with path and line).
/// Does not call Validate(); callers do.
template <class T>
Status LoadOptionsFromYaml(const std::string& yaml_text, const std::string& source_name, T* opts,
                           const std::string& section = "") {
  return internal::LoadFromYamlImpl(yaml_text, source_name, section, opts,
                                    [](FieldVisitor& v, void* o) { VisitFields(v, *static_cast<T*>(o)); });
}

/// As LoadOptionsFromYaml, reading the file at `path`. ReadTextFile refuses a directory and a file
/// past kMaxTextFileBytes (core/input_file.hpp) before reading.
Status ReadTextFile(const std::string& path, std::string* text);
template <class T>
Status LoadOptionsFromYamlFile(const std::string& path, T* opts, const std::string& section = "") {
  std::string text;
  AIRHUNT_RETURN_IF_ERROR(ReadTextFile(path, &text));
  return LoadOptionsFromYaml(text, path, opts, section);
}

/// The effective configuration as YAML, every field with its value and documentation comment.
template <class T>
std::string DumpOptionsToYaml(const T& opts) {
  T copy = opts;
  return internal::DumpToYamlImpl(&copy, [](FieldVisitor& v, void* o) { VisitFields(v, *static_cast<T*>(o)); });
}

/// `value` as Validate() messages print it (iostream's default: up to 6 significant digits).
[[nodiscard]] std::string FormatValue(double value);
/// "name = value: why", the form of Validate() messages.
[[nodiscard]] std::string FieldError(std::string_view name, double value, std::string_view why);
/// "" when `p` is in [0, 1], else FieldError(name, p, "must be in [0, 1]").
[[nodiscard]] std::string ProbabilityError(std::string_view name, double p);

/// A stable 64-bit hash of every field's name and value (the benchmark's config hash).
template <class T>
std::uint64_t HashOptions(const T& opts) {
  T copy = opts;
  return internal::HashImpl(&copy, [](FieldVisitor& v, void* o) { VisitFields(v, *static_cast<T*>(o)); });
}

}  // namespace airhunt
