#include "sitenav/io/monte_carlo_json.hpp"

#include <cmath>
#include <fstream>

#include "sitenav/io/error.hpp"
#include "sitenav/io/result_json.hpp"

namespace sitenav::io {

namespace {
/// JSON has no infinity or NaN: non-finite values become null.
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json pct(const Percentiles& p) {
  return {{"p50", num(p.p50)}, {"p95", num(p.p95)}, {"max", num(p.max)}};
}
}  // namespace

nlohmann::json runJson(const SimResult& r, int index, std::uint64_t seed) {
  nlohmann::json j = runFieldsJson(r);  // every key of a single run but the trace
  j["index"] = index;
  j["seed"] = seed;
  return j;
}

nlohmann::json summaryJson(const MonteCarloSummary& s) {
  nlohmann::json counts = nlohmann::json::object();
  for (std::size_t i = 0; i < s.status_counts.size(); ++i)
    counts[toString(static_cast<SimStatus>(i))] = s.status_counts[i];
  return {{"runs", s.runs},
          {"reached", s.reached},
          {"success_rate", num(s.success_rate)},
          {"final_position_error_m", pct(s.final_position_error_m)},
          {"final_heading_error_deg", pct(s.final_heading_error_deg)},
          {"rms_lateral_error_m", pct(s.rms_lateral_error_m)},
          {"max_lateral_error_m", pct(s.max_lateral_error_m)},
          {"min_clearance_m", num(s.min_clearance_m)},
          {"min_clearance_p05_m", num(s.min_clearance_p05_m)},
          {"contacts", s.contacts},
          {"consistency_2sigma", s.consistency_samples > 0
                                     ? num(static_cast<double>(s.consistency_inside) /
                                           static_cast<double>(s.consistency_samples))
                                     : nlohmann::json()},
          {"status_counts", counts},
          {"mean_duration_s", num(s.mean_duration_s)}};
}

nlohmann::json monteCarloJson(const MonteCarloResult& result, std::uint64_t base_seed) {
  nlohmann::json runs = nlohmann::json::array();
  for (std::size_t i = 0; i < result.runs.size(); ++i)
    runs.push_back(runJson(result.runs[i], static_cast<int>(i),
                           i < result.seeds.size() ? result.seeds[i] : 0));
  return {{"runs", std::move(runs)},
          {"summary", summaryJson(result.summary)},
          {"monte_carlo",
           {{"runs", result.runs.size()},
            {"base_seed", base_seed},
            {"threads", result.threads_used},
            {"wall_time_s", num(result.wall_time_s)}}}};
}

void writeMonteCarloJson(const std::string& path, const MonteCarloResult& result,
                         std::uint64_t base_seed) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot open for writing");
  out << monteCarloJson(result, base_seed).dump(2) << '\n';
  if (!out) throw InputError(path, "write failed");
}

}  // namespace sitenav::io
