#include "solver/axis_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace plunge::solver {

namespace {

[[noreturn]] void axis_error(const std::string& axis, const std::string& what) {
  throw std::invalid_argument("grid." + axis + ": " + what);
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void validate(const AxisSpec& a, const std::string& axis) {
  if (!(std::isfinite(a.lo) && std::isfinite(a.hi)) || !(a.hi > a.lo))
    axis_error(axis, "hi = " + num(a.hi) + " must be greater than lo = " + num(a.lo));
  if (a.cells < 0) axis_error(axis, "cells = " + std::to_string(a.cells) + " must be positive");
  if (a.cells > max_axis_cells)
    axis_error(axis, "cells = " + std::to_string(a.cells) + " is more than the " + std::to_string(max_axis_cells) +
                         " cells an axis may have");
  if (a.cells > 0) return;
  if (a.zones.empty() && !(a.max_spacing > 0))
    axis_error(axis, "give either cells, or refined zones and/or max_spacing");
  if (!(a.stretch_ratio >= 1.0 && a.stretch_ratio <= 2.0))
    axis_error(axis, "stretch_ratio = " + num(a.stretch_ratio) + " is outside [1, 2]");
  for (const auto& z : a.zones) {
    if (!(z.spacing > 0)) axis_error(axis, "zone spacing = " + num(z.spacing) + " must be positive");
    if (!(z.hi > z.lo)) axis_error(axis, "zone hi = " + num(z.hi) + " must exceed lo = " + num(z.lo));
    if (z.lo < a.lo - 1e-12 * (a.hi - a.lo) || z.hi > a.hi + 1e-12 * (a.hi - a.lo))
      axis_error(axis, "zone [" + num(z.lo) + ", " + num(z.hi) + "] lies outside the domain [" +
                           num(a.lo) + ", " + num(a.hi) + "]");
    if (a.max_spacing > 0 && a.max_spacing < z.spacing)
      axis_error(axis, "max_spacing = " + num(a.max_spacing) + " is below a zone spacing " + num(z.spacing));
  }
}

// Target spacing at x: grows by a factor r per cell away from the nearest zone.
double target_spacing(const AxisSpec& a, double x) {
  const double growth = std::log(a.stretch_ratio);
  double h = a.max_spacing > 0 ? a.max_spacing : std::numeric_limits<double>::infinity();
  for (const auto& z : a.zones) {
    const double dist = x < z.lo ? z.lo - x : (x > z.hi ? x - z.hi : 0.0);
    h = std::min(h, z.spacing + growth * dist);
  }
  return h;
}

}  // namespace

namespace {
// Nodes must increase strictly: an extent of a few rounding steps of lo shared by several cells
// gives cells of zero width (found by fuzz/fuzz_case.cpp: lo = 1, hi = 1.0000000000000002, 4 cells).
void check_increasing(const std::vector<double>& nodes, const AxisSpec& a, const std::string& axis) {
  for (size_t i = 1; i < nodes.size(); ++i)
    if (!(nodes[i] > nodes[i - 1])) {
      char range[64];
      std::snprintf(range, sizeof range, "[%.17g, %.17g]", a.lo, a.hi);
      axis_error(axis, std::string(range) + " is too short for " + std::to_string(nodes.size() - 1) + " cells: cell " +
                           std::to_string(i) + " has no width in double precision");
    }
}
}  // namespace

std::vector<double> build_axis_nodes(const AxisSpec& a, const std::string& axis) {
  validate(a, axis);
  const double length = a.hi - a.lo;
  std::vector<double> nodes;
  if (a.cells > 0) {
    nodes.resize(a.cells + 1);
    for (int i = 0; i <= a.cells; ++i) nodes[i] = a.lo + length * i / a.cells;
    nodes.back() = a.hi;
    check_increasing(nodes, a, axis);
    return nodes;
  }
  // s(x) = integral of 1/h by the trapezoid rule on a fine mesh; h is piecewise linear, so this
  // fine table is accurate to well below a cell.
  const int fine = 200000;
  std::vector<double> s(fine + 1, 0.0);
  double inv_prev = 1.0 / target_spacing(a, a.lo);
  for (int m = 1; m <= fine; ++m) {
    const double inv = 1.0 / target_spacing(a, a.lo + length * m / fine);
    s[m] = s[m - 1] + 0.5 * (inv_prev + inv) * length / fine;
    inv_prev = inv;
  }
  const double total = s.back();
  // Checked as a double before the cast: a count beyond INT_MAX is undefined behaviour in the cast.
  if (!(total <= max_axis_cells)) {
    double smallest = a.max_spacing > 0 ? a.max_spacing : std::numeric_limits<double>::infinity();
    std::string key = "max_spacing";
    for (const auto& z : a.zones)
      if (z.spacing < smallest) smallest = z.spacing, key = "zones' spacing";
    axis_error(axis, key + " = " + num(smallest) + " on [" + num(a.lo) + ", " + num(a.hi) + "] needs " +
                         num(std::ceil(total)) + " cells, more than the " + std::to_string(max_axis_cells) +
                         " an axis may have: give a larger spacing");
  }
  const int n = std::max(1, static_cast<int>(std::ceil(total - 1e-9)));
  nodes.resize(n + 1);
  nodes[0] = a.lo;
  int m = 0;
  for (int i = 1; i < n; ++i) {
    const double target = total * i / n;
    while (s[m + 1] < target) ++m;
    const double w = (target - s[m]) / (s[m + 1] - s[m]);
    nodes[i] = a.lo + length * (m + w) / fine;
  }
  nodes[n] = a.hi;
  check_increasing(nodes, a, axis);
  return nodes;
}

}  // namespace plunge::solver
