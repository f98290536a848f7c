#include "airhunt/sop/tsplib.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "airhunt/core/input_file.hpp"
#include "airhunt/core/output_file.hpp"

namespace airhunt::sop {
namespace {

constexpr int kMaxDimension = 5000;

std::string_view Trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::optional<double> ParseNumber(std::string_view token) {
  double value = 0.0;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;  // from_chars rejects a leading '+'
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr != last || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<long long> ParseInteger(std::string_view token) {
  long long value = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || ptr != token.data() + token.size()) return std::nullopt;
  return value;
}

struct Token {
  std::string_view text;
  int line = 0;
};

class Parser {
 public:
  Parser(const std::string& text, const std::string& source) : text_(text), source_(source) {}

  Result<SopProblem> Run();

 private:
  Status Error(int line, const std::string& what) const {
    return ParseError("sop file '" + source_ + "' line " + std::to_string(line) + ": " + what);
  }

  const std::string& text_;
  const std::string& source_;
};

Result<SopProblem> Parser::Run() {
  // Split into lines, keeping 1-based line numbers.
  std::vector<std::string_view> lines;
  {
    std::string_view all(text_);
    std::size_t begin = 0;
    while (begin <= all.size()) {
      const std::size_t nl = all.find('\n', begin);
      if (nl == std::string_view::npos) {
        if (begin < all.size()) lines.push_back(all.substr(begin));
        break;
      }
      lines.push_back(all.substr(begin, nl - begin));
      begin = nl + 1;
    }
  }
  static const char* const kKnownKeys[] = {"NAME", "TYPE", "COMMENT", "DIMENSION", "EDGE_WEIGHT_TYPE",
                                           "EDGE_WEIGHT_FORMAT"};
  std::map<std::string, std::pair<std::string, int>> header;  // key -> (value, line)
  std::size_t section_line_index = lines.size();
  std::string_view section_rest;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const int line_no = static_cast<int>(k) + 1;
    const std::string_view line = Trim(lines[k]);
    if (line.empty()) continue;
    if (line.substr(0, 19) == "EDGE_WEIGHT_SECTION") {
      section_rest = Trim(line.substr(19));
      if (!section_rest.empty() && section_rest.front() == ':') section_rest = Trim(section_rest.substr(1));
      section_line_index = k;
      break;
    }
    if (line == "EOF") return Error(line_no, "EOF before EDGE_WEIGHT_SECTION");
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) {
      return Error(line_no, "bad header line '" + std::string(line) + "' (expected 'KEY: value')");
    }
    const std::string key(Trim(line.substr(0, colon)));
    const std::string value(Trim(line.substr(colon + 1)));
    bool known = false;
    for (const char* known_key : kKnownKeys) known = known || key == known_key;
    if (!known) {
      return Error(line_no, "unknown header key '" + key +
                                "' (known: NAME, TYPE, COMMENT, DIMENSION, EDGE_WEIGHT_TYPE, EDGE_WEIGHT_FORMAT)");
    }
    if (header.count(key) != 0) {
      return Error(line_no, "header key '" + key + "' repeated (first on line " +
                                std::to_string(header[key].second) + ")");
    }
    header[key] = {value, line_no};
  }
  const int last_line = static_cast<int>(lines.size() == 0 ? 1 : lines.size());
  if (section_line_index == lines.size()) return Error(last_line, "missing EDGE_WEIGHT_SECTION");
  const int section_line = static_cast<int>(section_line_index) + 1;
  for (const char* required : {"TYPE", "DIMENSION", "EDGE_WEIGHT_TYPE", "EDGE_WEIGHT_FORMAT"}) {
    if (header.count(required) == 0) {
      return Error(section_line, std::string("missing header key '") + required + "' before EDGE_WEIGHT_SECTION");
    }
  }
  const auto expect = [&](const char* key, const char* wanted) -> Status {
    const auto& [value, line] = header[key];
    if (value != wanted) {
      return Error(line, std::string(key) + " is '" + value + "', only '" + wanted + "' is supported");
    }
    return Status::Ok();
  };
  AIRHUNT_RETURN_IF_ERROR(expect("TYPE", "SOP"));
  AIRHUNT_RETURN_IF_ERROR(expect("EDGE_WEIGHT_TYPE", "EXPLICIT"));
  AIRHUNT_RETURN_IF_ERROR(expect("EDGE_WEIGHT_FORMAT", "FULL_MATRIX"));
  const auto& [dim_text, dim_line] = header["DIMENSION"];
  const std::optional<long long> dim = ParseInteger(dim_text);
  if (!dim) return Error(dim_line, "DIMENSION '" + dim_text + "' is not an integer");
  if (*dim < 1 || *dim > kMaxDimension) {
    return Error(dim_line, "DIMENSION " + dim_text + " is out of range [1, " + std::to_string(kMaxDimension) + "]");
  }
  const int n = static_cast<int>(*dim);

  // Tokens of the section, each with its line.
  std::vector<Token> tokens;
  const auto tokenize = [&tokens](std::string_view line, int line_no) {
    std::size_t k = 0;
    while (k < line.size()) {
      while (k < line.size() && std::isspace(static_cast<unsigned char>(line[k]))) ++k;
      std::size_t e = k;
      while (e < line.size() && !std::isspace(static_cast<unsigned char>(line[e]))) ++e;
      if (e > k) tokens.push_back({line.substr(k, e - k), line_no});
      k = e;
    }
  };
  tokenize(section_rest, section_line);
  for (std::size_t k = section_line_index + 1; k < lines.size(); ++k) tokenize(lines[k], static_cast<int>(k) + 1);

  std::size_t t = 0;
  if (t >= tokens.size() || tokens[t].text == "EOF") {
    return Error(t < tokens.size() ? tokens[t].line : last_line,
                 "expected the dimension (" + std::to_string(n) + ") as first token of EDGE_WEIGHT_SECTION");
  }
  {
    const std::optional<long long> repeat = ParseInteger(tokens[t].text);
    if (!repeat) {
      return Error(tokens[t].line, "expected the dimension as first token of EDGE_WEIGHT_SECTION, got '" +
                                       std::string(tokens[t].text) + "'");
    }
    if (*repeat != n) {
      return Error(tokens[t].line, "EDGE_WEIGHT_SECTION starts with dimension " + std::string(tokens[t].text) +
                                       ", but DIMENSION is " + std::to_string(n) + " (line " +
                                       std::to_string(dim_line) + ")");
    }
    ++t;
  }
  const std::size_t nn = static_cast<std::size_t>(n) * n;
  std::vector<double> costs(nn, 0.0);
  std::vector<Precedence> precedences;
  for (std::size_t k = 0; k < nn; ++k, ++t) {
    if (t >= tokens.size() || tokens[t].text == "EOF") {
      return Error(t < tokens.size() ? tokens[t].line : last_line,
                   "too few numbers in EDGE_WEIGHT_SECTION: expected " + std::to_string(nn) + " (n*n, n = " +
                       std::to_string(n) + "), got " + std::to_string(k));
    }
    const std::optional<double> value = ParseNumber(tokens[t].text);
    if (!value) {
      return Error(tokens[t].line, "expected a number for C[" + std::to_string(k / n + 1) + "][" +
                                       std::to_string(k % n + 1) + "], got '" + std::string(tokens[t].text) + "'");
    }
    const int i = static_cast<int>(k / n);
    const int j = static_cast<int>(k % n);
    if (*value == -1.0) {
      precedences.push_back({j, i});  // C[i][j] = -1: j before i
    } else if (*value < 0.0) {
      return Error(tokens[t].line, "negative entry " + std::string(tokens[t].text) + " for C[" +
                                       std::to_string(i + 1) + "][" + std::to_string(j + 1) +
                                       "] (only -1, meaning a precedence, is allowed)");
    } else {
      costs[k] = *value;
    }
  }
  if (t < tokens.size()) {
    if (tokens[t].text != "EOF") {
      return Error(tokens[t].line, "too many numbers in EDGE_WEIGHT_SECTION: expected " + std::to_string(nn) +
                                       " (n*n, n = " + std::to_string(n) + ") then EOF, got '" +
                                       std::string(tokens[t].text) + "'");
    }
    ++t;
    if (t < tokens.size()) {
      return Error(tokens[t].line, "unexpected '" + std::string(tokens[t].text) + "' after EOF");
    }
  }
  std::string name;
  if (header.count("NAME") != 0) name = header["NAME"].first;
  Result<SopProblem> problem = SopProblem::Create(n, std::move(costs), std::move(precedences), name);
  if (!problem.ok()) return ParseError("sop file '" + source_ + "': " + problem.status().message());
  return problem;
}

}  // namespace

std::string FormatCost(double value) {
  char buffer[64];
  // Integral values as plain integers (to_chars' shortest form would write 1e+06).
  if (std::isfinite(value) && value == std::floor(value) && std::abs(value) < 1e15) {
    std::snprintf(buffer, sizeof(buffer), "%.0f", value);
    return buffer;
  }
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  if (ec != std::errc()) return "nan";
  return std::string(buffer, ptr);
}

Result<SopProblem> ParseSop(const std::string& text, const std::string& source_name) {
  return Parser(text, source_name).Run();
}

Result<SopProblem> ReadSopFile(const std::string& path) {
  // A directory opens as a stream on Linux and reads as empty ("missing EDGE_WEIGHT_SECTION").
  AIRHUNT_RETURN_IF_ERROR(CheckInputFile(path, "sop file"));
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound("sop file '" + path + "' cannot be opened");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return IoError("sop file '" + path + "' could not be read");
  return ParseSop(buffer.str(), path);
}

std::string WriteSop(const SopProblem& problem) {
  if (!problem.IsFeasible()) {
    throw std::invalid_argument("WriteSop: problem is infeasible (" + problem.InfeasibilityReason() + ")");
  }
  const int n = problem.size();
  std::string out;
  out.reserve(static_cast<std::size_t>(n) * n * 6 + 256);
  if (!problem.name().empty()) out += "NAME: " + problem.name() + "\n";
  out += "TYPE: SOP\n";
  out += "DIMENSION: " + std::to_string(n) + "\n";
  out += "EDGE_WEIGHT_TYPE: EXPLICIT\n";
  out += "EDGE_WEIGHT_FORMAT: FULL_MATRIX\n";
  out += "EDGE_WEIGHT_SECTION\n";
  out += std::to_string(n) + "\n";
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (j > 0) out += ' ';
      out += (i != j && problem.MustPrecede(j, i)) ? std::string("-1") : FormatCost(problem.cost(i, j));
    }
    out += '\n';
  }
  out += "EOF\n";
  return out;
}

Status WriteSopFile(const SopProblem& problem, const std::string& path) {
  if (!problem.IsFeasible()) return InvalidArgument("cannot write an infeasible problem: " + problem.InfeasibilityReason());
  return WriteFileAtomically(path, WriteSop(problem));
}

}  // namespace airhunt::sop
