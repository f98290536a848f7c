#include "airhunt/planning/tour_record.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <fstream>

namespace airhunt::planning {

std::string FormatTourRecord(const TourRecord& record) {
  const TourProblem& p = record.problem;
  // nlohmann writes the shortest text that reads back as the same double.
  return nlohmann::json{{"t_s", record.t_s},
                        {"strategy", TourStrategyName(record.strategy)},
                        {"two_stage_value_threshold", record.two_stage_value_threshold},
                        {"values", p.values},
                        {"costs_s", p.costs_s},
                        {"initial_order", p.initial_order}}
      .dump();
}

Result<TourRecord> ParseTourRecord(std::string_view line) {
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return ParseError("not a JSON object");
  const auto missing = [](const char* name) { return InvalidArgument(fmt::format("missing field '{}'", name)); };
  const auto number = [&](const char* name, double* out) -> Status {
    const auto it = j.find(name);
    if (it == j.end()) return missing(name);
    if (!it->is_number()) return InvalidArgument(fmt::format("field '{}' must be a number", name));
    *out = it->get<double>();
    return Status::Ok();
  };
  const auto numbers = [&](const char* name, std::vector<double>* out) -> Status {
    const auto it = j.find(name);
    if (it == j.end()) return missing(name);
    if (!it->is_array()) return InvalidArgument(fmt::format("field '{}' must be an array of numbers", name));
    for (std::size_t i = 0; i < it->size(); ++i) {
      if (!(*it)[i].is_number()) return InvalidArgument(fmt::format("{}[{}] must be a number", name, i));
      out->push_back((*it)[i].get<double>());
    }
    return Status::Ok();
  };
  TourRecord r;
  AIRHUNT_RETURN_IF_ERROR(number("t_s", &r.t_s));
  AIRHUNT_RETURN_IF_ERROR(number("two_stage_value_threshold", &r.two_stage_value_threshold));
  const auto strategy = j.find("strategy");
  if (strategy == j.end()) return missing("strategy");
  if (!strategy->is_string()) return InvalidArgument("field 'strategy' must be a string");
  Result<TourStrategy> s = ParseTourStrategy(strategy->get<std::string>());
  if (!s.ok()) return InvalidArgument("field 'strategy': " + s.status().message());
  r.strategy = *s;
  AIRHUNT_RETURN_IF_ERROR(numbers("values", &r.problem.values));
  AIRHUNT_RETURN_IF_ERROR(numbers("costs_s", &r.problem.costs_s));
  const std::size_t n = r.problem.values.size();
  if (r.problem.costs_s.size() != (n + 1) * (n + 1)) {
    return InvalidArgument(fmt::format("field 'costs_s' has {} entries; {} values need (n + 1)^2 = {}",
                                       r.problem.costs_s.size(), n, (n + 1) * (n + 1)));
  }
  const auto order = j.find("initial_order");
  if (order == j.end()) return missing("initial_order");
  if (!order->is_array()) return InvalidArgument("field 'initial_order' must be an array of cluster indices");
  for (std::size_t i = 0; i < order->size(); ++i) {
    const nlohmann::json& k = (*order)[i];
    if (!k.is_number_integer() || k.get<std::int64_t>() < 0 || k.get<std::int64_t>() >= static_cast<std::int64_t>(n)) {
      return InvalidArgument(fmt::format("initial_order[{}] = {} must be a cluster index in [0, {})", i, k.dump(), n));
    }
    r.problem.initial_order.push_back(k.get<int>());
  }
  return r;
}

Result<std::vector<TourRecord>> ReadTourRecords(const std::string& path) {
  std::ifstream in(path);
  if (!in) return NotFound(fmt::format("cannot open file '{}'", path));
  std::vector<TourRecord> out;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    Result<TourRecord> r = ParseTourRecord(line);
    if (!r.ok()) return r.status().WithContext(fmt::format("{}:{}", path, number));
    out.push_back(std::move(*r));
  }
  if (in.bad()) return IoError(fmt::format("{}: read error", path));
  return out;
}

}  // namespace airhunt::planning
