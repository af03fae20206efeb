// The Reeds-Shepp / Dubins invariant tests of test_reeds_shepp.cpp with 20x the random cases
// and other seeds (about 3 s in Release): end poses, optimality bounds, symmetry, sub-path
// optimality and the random-word brute force on some 10^5-10^6 more configurations.
#define SITENAV_RS_SCALE 20
#include "test_reeds_shepp.cpp"
