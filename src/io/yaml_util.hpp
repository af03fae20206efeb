#pragma once
// Loading YAML text the one way every sitenav file is loaded (internal to sitenav_io): bounded
// nesting, duplicate keys refused, errors naming the file and the line.
#include <yaml-cpp/yaml.h>

#include <string>

namespace sitenav::detail {

/// Parses `text`; \throws InputError naming `source` for invalid YAML, a mapping nested deeper
/// than 64 levels, or a key given twice in one mapping (yaml-cpp would keep the first silently).
YAML::Node loadYaml(const std::string& text, const std::string& source);

/// A scalar written plain (`2.0`), not quoted (`"2.0"`, `'2.0'`): numbers must be numbers, a
/// quoted one is a string (yaml-cpp tags quoted scalars "!").
inline bool isPlainScalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() != "!"; }

}  // namespace sitenav::detail
