#pragma once
/// \file JSON of a Monte Carlo run set (docs/FORMATS.md result.json with `--runs N`): "runs" (one
/// object per run, the keys of a single result without the trace) and "summary".
#include <nlohmann/json.hpp>
#include <string>

#include "sitenav/simulation/monte_carlo.hpp"

namespace sitenav::io {

/// One run as in result.json, without trace: status, errors, clearance, duration, distance,
/// planning time, plus index, seed, message and abort_reason.
nlohmann::json runJson(const SimResult& run, int index, std::uint64_t seed);
/// The "summary" object.
nlohmann::json summaryJson(const MonteCarloSummary& summary);
/// { "runs": [...], "summary": {...}, "monte_carlo": {runs, base_seed, threads, wall_time_s} }.
nlohmann::json monteCarloJson(const MonteCarloResult& result, std::uint64_t base_seed);
/// Writes monteCarloJson() to a file. \throws InputError when the file cannot be written.
void writeMonteCarloJson(const std::string& path, const MonteCarloResult& result,
                         std::uint64_t base_seed);

}  // namespace sitenav::io
