#pragma once
/// \file result.json of `sitenav simulate` (docs/FORMATS.md): status, final errors, lateral errors,
/// clearance, duration, distance, planning time and the trace [t, x, y, yaw, v, steer].
#include <nlohmann/json.hpp>
#include <string>

#include "sitenav/simulation/simulator.hpp"

namespace sitenav::io {

/// Every key of docs/FORMATS.md "result.json", plus message, abort_reason, segments_driven,
/// final_pose, final_estimate; with `with_trace` the "trace" rows and the "estimates" [x, y, yaw]
/// per row.
nlohmann::json resultJson(const SimResult& result, bool with_trace = true);
/// The share of consistency samples with the true error within 2 sigma (null without samples,
/// e.g. exact localization).
/// Every key of one run except `trace` / `estimates` (docs/FORMATS.md "result.json"), shared by
/// result.json and the runs of a Monte Carlo set.
nlohmann::json runFieldsJson(const SimResult& r);
nlohmann::json consistencyJson(const SimResult& result);
/// Writes resultJson() (pretty, 2 spaces). \throws InputError when the file cannot be written.
void writeResultJson(const std::string& path, const SimResult& result, bool with_trace = true);

}  // namespace sitenav::io
