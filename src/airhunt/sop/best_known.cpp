#include "airhunt/sop/best_known.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <vector>

#include "airhunt/core/options.hpp"

namespace airhunt::sop {
namespace {

std::vector<std::string> SplitTabs(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t begin = 0;
  while (true) {
    const std::size_t tab = line.find('\t', begin);
    fields.push_back(line.substr(begin, tab == std::string::npos ? std::string::npos : tab - begin));
    if (tab == std::string::npos) break;
    begin = tab + 1;
  }
  if (!fields.empty() && !fields.back().empty() && fields.back().back() == '\r') fields.back().pop_back();
  return fields;
}

}  // namespace

Result<std::map<std::string, BestKnown>> ParseBestKnownTable(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  int col_instance = -1, col_n = -1, col_cost = -1, col_optimal = -1;
  std::map<std::string, BestKnown> table;
  const auto error = [&](const std::string& what) {
    return ParseError("best-known table '" + source + "' line " + std::to_string(line_no) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> fields = SplitTabs(line);
    if (col_instance < 0) {
      for (int c = 0; c < static_cast<int>(fields.size()); ++c) {
        if (fields[c] == "instance") col_instance = c;
        if (fields[c] == "n") col_n = c;
        if (fields[c] == "best_known_cost") col_cost = c;
        if (fields[c] == "optimal") col_optimal = c;
      }
      if (col_instance < 0 || col_n < 0 || col_cost < 0 || col_optimal < 0) {
        return error("header must name the columns instance, n, best_known_cost, optimal");
      }
      continue;
    }
    const int needed = std::max(std::max(col_instance, col_n), std::max(col_cost, col_optimal)) + 1;
    if (static_cast<int>(fields.size()) < needed) {
      return error("expected at least " + std::to_string(needed) + " tab-separated fields, got " +
                   std::to_string(fields.size()));
    }
    BestKnown row;
    const std::string& n_text = fields[col_n];
    const auto [p1, e1] = std::from_chars(n_text.data(), n_text.data() + n_text.size(), row.n);
    if (e1 != std::errc() || p1 != n_text.data() + n_text.size() || row.n < 1) {
      return error("n '" + n_text + "' is not a positive integer");
    }
    const std::string& c_text = fields[col_cost];
    const auto [p2, e2] = std::from_chars(c_text.data(), c_text.data() + c_text.size(), row.cost);
    if (e2 != std::errc() || p2 != c_text.data() + c_text.size() || !std::isfinite(row.cost)) {
      return error("best_known_cost '" + c_text + "' is not a number");
    }
    const std::string& o_text = fields[col_optimal];
    if (o_text != "yes" && o_text != "no") return error("optimal must be 'yes' or 'no', got '" + o_text + "'");
    row.optimal = o_text == "yes";
    table[fields[col_instance]] = row;
  }
  if (col_instance < 0) return error("empty table");
  return table;
}

Result<std::map<std::string, BestKnown>> ReadBestKnownTable(const std::string& path) {
  std::string text;
  AIRHUNT_RETURN_IF_ERROR(ReadTextFile(path, &text));
  return ParseBestKnownTable(text, path);
}

}  // namespace airhunt::sop
