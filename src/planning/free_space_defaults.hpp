#pragma once
// The free-space heuristic tables of the default costs, precomputed at build time
// (tools/gen_free_space_tables.cpp writes free_space_defaults.cpp into the build tree), so that a
// process planning with the defaults computes none of them (issue 12: the one-off tables cost
// <= 1 ms per process).
#include <vector>

#include "sitenav/planning/planner_config.hpp"

namespace sitenav::detail {

/// The precomputed table (FreeSpaceTable::values() of FreeSpaceTable(config, block_length,
/// parity, arrival_gear, FreeSpaceTable::kMargin)) when `config`'s cost terms and
/// `block_length` are the defaults it was made for (SearchConfig{}, 4 m blocks: Thor at 1 m,
/// 0.5 m and 0.25 m cells); nullptr otherwise.
const std::vector<float>* precomputedFreeSpaceTable(const SearchConfig& config, double block_length, int parity,
                                                    int arrival_gear);

/// The block length [m] the precomputed tables are for.
constexpr double kPrecomputedBlockLength = 4.0;

}  // namespace sitenav::detail
