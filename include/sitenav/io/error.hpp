#pragma once
/// \file The one exception type of the edges: unreadable or invalid input (files, options).
#include <stdexcept>
#include <string>

namespace sitenav {

/// Thrown by loaders and parsers; the message names the file (or option) and the fault.
/// The CLI prints it as one line and exits with code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  InputError(const std::string& source, const std::string& what)
      : std::runtime_error(source + ": " + what) {}
};

}  // namespace sitenav
