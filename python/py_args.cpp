#include "py_args.hpp"

#include <cmath>
#include <limits>

#include "sitenav/io/error.hpp"
#include "sitenav/io/map_io.hpp"
#include "sitenav/io/numbers.hpp"

namespace sitenav::py_args {

namespace {

std::string typeName(const py::handle& o) {
  return py::str(py::type::of(o).attr("__name__")).cast<std::string>();
}

std::string reprOf(const py::handle& o) {
  std::string r = py::repr(o).cast<std::string>();
  return r.size() > 40 ? r.substr(0, 40) + "..." : r;
}

bool isBool(const py::handle& o) {
  return py::isinstance<py::bool_>(o) ||
         py::isinstance(o, py::module_::import("numpy").attr("bool_"));
}

}  // namespace

std::optional<std::string> pathOf(const py::handle& o) {
  if (py::isinstance<py::str>(o)) return o.cast<std::string>();
  if (py::hasattr(o, "__fspath__"))
    return py::module_::import("os").attr("fspath")(o).cast<std::string>();
  return std::nullopt;
}

std::string pathArg(const char* name, const py::handle& o) {
  if (auto p = pathOf(o)) return *p;
  throw InputError(name, "must be a file name (str or os.PathLike)");
}

double numberArg(const std::string& name, const py::handle& o) {
  const py::module_ numbers = py::module_::import("numbers");
  if (isBool(o) || !py::isinstance(o, numbers.attr("Real")))
    throw py::type_error(name + " must be a number (int or float), got " + typeName(o) + " " +
                         reprOf(o));
  const double v = o.cast<double>();
  if (!std::isfinite(v)) throw InputError(name, "must be a finite number, got " + reprOf(o));
  return v;
}

std::int64_t integerArg(const std::string& name, const py::handle& o, std::int64_t lo,
                        std::int64_t hi) {
  const py::module_ numbers = py::module_::import("numbers");
  if (isBool(o) || !py::isinstance(o, numbers.attr("Integral")))
    throw py::type_error(name + " must be an integer, got " + typeName(o) + " " + reprOf(o));
  const py::int_ big(py::reinterpret_borrow<py::object>(o));
  if (big < py::int_(lo) || big > py::int_(hi))
    throw InputError(name, "must be an integer in [" + std::to_string(lo) + ", " +
                               std::to_string(hi) + "], got " + reprOf(o));
  return big.cast<std::int64_t>();
}

Pose2 poseArg(const char* name, const py::handle& o) {
  if (py::isinstance<py::str>(o) || !py::isinstance<py::sequence>(o) || py::len(o) != 3)
    throw py::type_error(std::string(name) + " must be (x [m], y [m], yaw [rad]), got " +
                         typeName(o) + " " + reprOf(o));
  const py::sequence s = py::reinterpret_borrow<py::sequence>(o);
  double v[3];
  for (std::size_t i = 0; i < 3; ++i)
    v[i] = numberArg(std::string(name) + "[" + std::to_string(i) + "]", s[i]);
  for (std::size_t i = 0; i < 2; ++i)
    if (!(std::abs(v[i]) <= pose_limits::kMaxCoordinate))
      throw InputError(name, std::string(i == 0 ? "x" : "y") + " must be within +-1e7 m");
  if (!(std::abs(v[2]) <= deg2rad(pose_limits::kMaxYawDeg)))
    throw InputError(name, "yaw must be radians in [-2 pi, 2 pi]");
  return {v[0], v[1], normalizeAngle(v[2])};
}

namespace {

// The 2-D array of `occupied`, its shape checked against the map limits (no cell read yet).
py::array checkedArray(const py::handle& occupied) {
  const py::module_ np = py::module_::import("numpy");
  if (!py::isinstance<py::array>(occupied) && !py::isinstance<py::sequence>(occupied))
    throw py::type_error("occupied must be a 2-D numpy array [row, col], got " +
                         typeName(occupied));
  const py::array a = py::isinstance<py::array>(occupied)
                          ? py::reinterpret_borrow<py::array>(occupied)
                          : py::array(np.attr("asarray")(occupied));
  if (a.ndim() != 2)
    throw InputError("occupied", "must be a 2-D array [row, col], got " + std::to_string(a.ndim()) +
                                     " dimension(s)");
  const MapLoadOptions limits;
  const auto rows = static_cast<std::size_t>(a.shape(0)),
             cols = static_cast<std::size_t>(a.shape(1));
  if (rows == 0 || cols == 0) throw InputError("occupied", "is empty");
  // Before any cell is touched: a broadcast 10^10-cell array is refused without a copy.
  if (rows > limits.max_side || cols > limits.max_side || rows > limits.max_cells / cols)
    throw InputError("occupied", "of " + std::to_string(rows) + " x " + std::to_string(cols) +
                                     " cells is too large (at most " +
                                     std::to_string(limits.max_side) + " cells a side and " +
                                     std::to_string(limits.max_cells) + " cells)");
  return a;
}

// A real array and its threshold as a bool array (occupied where value >= threshold).
py::array thresholded(const py::array& a, const py::handle& threshold) {
  const py::module_ np = py::module_::import("numpy");
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b')
    throw py::type_error("occupied: threshold= needs a real array, got dtype " +
                         py::str(a.dtype()).cast<std::string>());
  const double t = numberArg("threshold", threshold);
  if (kind == 'f') {
    const py::array bad = np.attr("argwhere")(np.attr("logical_not")(np.attr("isfinite")(a)));
    if (bad.shape(0) > 0) {
      const auto at = bad.attr("__getitem__")(0).cast<std::pair<long, long>>();
      throw InputError("occupied", "NaN or infinite value at [" + std::to_string(at.first) + ", " +
                                       std::to_string(at.second) + "]");
    }
  }
  return np.attr("greater_equal")(a, t);
}

}  // namespace

GridMap gridFromArray(const py::handle& occupied, const py::handle& resolution,
                      const py::handle& origin, const py::handle& threshold) {
  py::array a = checkedArray(occupied);
  const double res = numberArg("resolution", resolution);
  if (!(res >= map_limits::kMinResolution && res <= map_limits::kMaxResolution))
    throw InputError("resolution", "must be in [0.001, 100] m, got " + std::to_string(res));
  if (py::isinstance<py::str>(origin) || !py::isinstance<py::sequence>(origin) ||
      py::len(origin) != 2)
    throw py::type_error("origin must be (x [m], y [m]), got " + typeName(origin));
  const py::sequence os = py::reinterpret_borrow<py::sequence>(origin);
  const double ox = numberArg("origin[0]", os[0]), oy = numberArg("origin[1]", os[1]);
  if (!(std::abs(ox) <= map_limits::kMaxOriginAbs && std::abs(oy) <= map_limits::kMaxOriginAbs))
    throw InputError("origin", "x and y must be within +-1e7 m");
  if (!threshold.is_none()) a = thresholded(a, threshold);
  const char kind = a.dtype().kind();
  const bool u8 = kind == 'u' && a.dtype().itemsize() == 1;
  if (kind != 'b' && !u8)
    throw py::type_error("occupied must be a bool array, or uint8 of 0 and 1 (got dtype " +
                         py::str(a.dtype()).cast<std::string>() +
                         "); for other images give threshold= (occupied where value >= it)");
  const auto rows = static_cast<int>(a.shape(0)), cols = static_cast<int>(a.shape(1));
  GridMap m(cols, rows, res, Vec2(ox, oy));
  const auto* base = static_cast<const std::uint8_t*>(a.data());  // one byte a cell, any strides
  const py::ssize_t s0 = a.strides(0), s1 = a.strides(1);
  for (int r = 0; r < rows; ++r)  // row 0 = bottom, as the grid's own rows
    for (int c = 0; c < cols; ++c) {
      const std::uint8_t* p = base + r * s0 + c * s1;
      if (*p > 1)
        throw InputError("occupied", "uint8 values must be 0 or 1, got " + std::to_string(*p) +
                                         " at [" + std::to_string(r) + ", " + std::to_string(c) +
                                         "] (or give threshold=)");
      m.set(c, r, *p != 0);
    }
  return m;
}

}  // namespace sitenav::py_args
