#pragma once
// The free-space heuristic tables of the default costs, precomputed at build time
// (tools/gen_free_space_tables.cpp writes free_space_defaults.cpp into the build tree), so that a
// process planning with the defaults computes none of them (issue 12: the one-off tables cost
// <= 1 ms per process).
#include <vector>

namespace sitenav::detail {

/// The precomputed table (FreeSpaceTable::values() of FreeSpaceTable(SearchConfig{},
/// kPrecomputedBlockLength, parity, arrival_gear, FreeSpaceTable::kMargin)) for parity 0 / 1 and
/// arrival gear +1 / -1; nullptr for anything else. FreeSpaceTable::get decides when a query's
/// costs are the defaults it was made for.
const std::vector<float>* precomputedFreeSpaceTable(int parity, int arrival_gear);

/// The block length [m] the precomputed tables are for (Thor at 1 m, 0.5 m and 0.25 m cells).
constexpr double kPrecomputedBlockLength = 4.0;

}  // namespace sitenav::detail
