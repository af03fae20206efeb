#pragma once
// The Python module's arguments, checked the way the CLI checks its options: numbers must be
// numbers (int or float, never str or bool; TypeError naming the argument), finite and in range
// (ValueError naming it); maps from numpy arrays without a copy before their size is known.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "sitenav/core/pose.hpp"
#include "sitenav/grid/grid_map.hpp"

namespace sitenav::py_args {

namespace py = pybind11;

/// A str or os.PathLike (pathlib.Path) as a file name; nullopt for anything else.
std::optional<std::string> pathOf(const py::handle& o);
/// A file name argument. \throws InputError (ValueError) naming `name` for anything else.
std::string pathArg(const char* name, const py::handle& o);

/// A real number: int, float or a numpy number, not bool and not str. \throws py::type_error
/// naming `name` for another type, InputError (ValueError) for NaN or an infinity.
double numberArg(const std::string& name, const py::handle& o);
/// An integer (int or a numpy integer, not bool) in [lo, hi]. \throws py::type_error or
/// InputError naming `name`.
std::int64_t integerArg(const std::string& name, const py::handle& o, std::int64_t lo,
                        std::int64_t hi);
/// A pose (x [m], y [m], yaw [rad]): a sequence of three numbers, |x|, |y| <= 1e7 m, |yaw| <=
/// 2 pi; the yaw normalised. \throws py::type_error or InputError naming `name`.
Pose2 poseArg(const char* name, const py::handle& o);

/// GridMap.from_array: `occupied` a 2-D array [row, col], row 0 = the bottom; bool, or uint8 of
/// 0 / 1 only; with `threshold` any real array (occupied where value >= threshold, NaN
/// refused). Its shape is checked against the map limits before a cell is read or copied.
GridMap gridFromArray(const py::handle& occupied, const py::handle& resolution,
                      const py::handle& origin, const py::handle& threshold);

}  // namespace sitenav::py_args
