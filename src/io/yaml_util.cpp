#include "yaml_util.hpp"

#include <set>

#include "map_io_detail.hpp"
#include "sitenav/io/error.hpp"

namespace sitenav::detail {

namespace {

constexpr int kMaxDepth = 64;
// A 1 MiB file has far fewer nodes; more visits mean aliases expanding exponentially.
constexpr std::size_t kMaxVisits = 1'000'000;

void checkNode(const YAML::Node& node, const std::string& source, const std::string& path,
               int depth, std::size_t& visits) {
  if (++visits > kMaxVisits)
    throw InputError(source, "more than " + std::to_string(kMaxVisits) +
                                 " YAML nodes once aliases are expanded (refused)");
  if (depth > kMaxDepth)
    throw InputError(
        source, "nested deeper than " + std::to_string(kMaxDepth) + " levels at '" + path + "'");
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string key =
          kv.first.IsScalar() ? kv.first.Scalar() : std::string("(complex key)");
      const std::string at = path.empty() ? key : path + "." + key;
      if (!seen.insert(key).second) {
        const int line = kv.first.Mark().line + 1;
        throw InputError(source,
                         "duplicate key " + quote(at, 80) +
                             (line > 0 ? " (line " + std::to_string(line) + ")" : std::string()));
      }
      checkNode(kv.second, source, at, depth + 1, visits);
    }
  } else if (node.IsSequence()) {
    std::size_t i = 0;
    for (const auto& e : node)
      checkNode(e, source, path + "[" + std::to_string(i++) + "]", depth + 1, visits);
  }
}

}  // namespace

YAML::Node loadYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(withoutBom(text)));  // yaml-cpp takes one too: the same rule
  } catch (const YAML::Exception& e) {
    throw InputError(source,
                     "not valid YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  std::size_t visits = 0;
  checkNode(root, source, "", 0, visits);
  return root;
}

}  // namespace sitenav::detail
