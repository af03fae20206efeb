#pragma once
/// \file One rule for the numbers users write, in every text format and on the command line:
/// plain decimals, `[+-]digits[.digits][(e|E)[+-]digits]` (or `.5`, `5.`). No hexadecimal, no
/// `inf` / `nan`, no YAML spellings such as `.inf`; a value too large for a double is refused; one
/// too small is read as the nearest double (possibly 0). docs/FORMATS.md, "Numbers".
#include <cstdint>
#include <string_view>

namespace sitenav {

/// The valid range of pose numbers in every file and on the command line (docs/FORMATS.md).
namespace pose_limits {
inline constexpr double kMaxCoordinate = 1e7;  ///< [m] |x|, |y|
inline constexpr double kMaxYawDeg = 360.0;    ///< [deg] |yaw|
}  // namespace pose_limits

/// A whole word as a finite decimal number. False when the text breaks the rule above.
bool parseDecimal(std::string_view text, double& out);

/// A whole word as a decimal integer (optional sign, digits only) within [lo, hi].
bool parseInteger(std::string_view text, std::int64_t lo, std::int64_t hi, std::int64_t& out);

/// A whole word as a non-negative decimal integer (digits only) of at most `hi`.
bool parseUnsigned(std::string_view text, std::uint64_t hi, std::uint64_t& out);

}  // namespace sitenav
