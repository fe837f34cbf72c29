#include "solver/grid.hpp"

#include <algorithm>
#include <cmath>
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

std::vector<double> build_axis_nodes(const AxisSpec& a, const std::string& axis) {
  validate(a, axis);
  const double length = a.hi - a.lo;
  std::vector<double> nodes;
  if (a.cells > 0) {
    nodes.resize(a.cells + 1);
    for (int i = 0; i <= a.cells; ++i) nodes[i] = a.lo + length * i / a.cells;
    nodes.back() = a.hi;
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
  const int n = std::max(1, static_cast<int>(std::ceil(total - 1e-9)));
  if (n > 1 << 24) axis_error(axis, "needs " + std::to_string(n) + " cells: spacings too small");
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
  return nodes;
}

GridMetric make_grid_metric(const std::vector<double> (&nodes)[3], int ghosts, const std::string& label_prefix) {
  const char* names[3] = {"x", "y", "z"};
  GridMetric m;
  m.ng = ghosts;
  for (int d = 0; d < 3; ++d) {
    const int n = static_cast<int>(nodes[d].size()) - 1;
    m.n[d] = n;
    const int np = n + 2 * ghosts;
    m.face[d] = View1(label_prefix + "face_" + names[d], np + 1);
    m.centre[d] = View1(label_prefix + "centre_" + names[d], np);
    m.width[d] = View1(label_prefix + "width_" + names[d], np);
    auto face = Kokkos::create_mirror_view(m.face[d]);
    auto centre = Kokkos::create_mirror_view(m.centre[d]);
    auto width = Kokkos::create_mirror_view(m.width[d]);
    for (int i = 0; i <= n; ++i) face(ghosts + i) = nodes[d][i];
    for (int g = 1; g <= ghosts; ++g) {
      face(ghosts - g) = 2 * nodes[d][0] - nodes[d][std::min(g, n)];
      face(ghosts + n + g) = 2 * nodes[d][n] - nodes[d][std::max(n - g, 0)];
    }
    for (int i = 0; i < np; ++i) {
      width(i) = face(i + 1) - face(i);
      centre(i) = 0.5 * (face(i) + face(i + 1));
    }
    Kokkos::deep_copy(m.face[d], face);
    Kokkos::deep_copy(m.centre[d], centre);
    Kokkos::deep_copy(m.width[d], width);
  }
  return m;
}

Grid::Grid(const AxisSpec& x, const AxisSpec& y, const AxisSpec& z) {
  const AxisSpec* specs[3] = {&x, &y, &z};
  const char* names[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d) nodes_[d] = build_axis_nodes(*specs[d], names[d]);
  metric_ = make_grid_metric(nodes_, ghosts, "grid::");
}

IndexBox Grid::range(Range r) const {
  IndexBox box;
  const int g = ghosts;
  for (int d = 0; d < 3; ++d) {
    box.begin[d] = g;
    box.end[d] = g + metric_.n[d];
  }
  switch (r) {
    case Range::interior:
      break;
    case Range::with_ghosts:
      for (int d = 0; d < 3; ++d) {
        box.begin[d] = 0;
        box.end[d] = metric_.n[d] + 2 * g;
      }
      break;
    case Range::x_faces:
    case Range::y_faces:
    case Range::z_faces:
      box.end[static_cast<int>(r) - static_cast<int>(Range::x_faces)] += 1;
      break;
  }
  return box;
}

CellField Grid::make_cell_field(const std::string& label) const {
  return CellField(label, padded_cells(0), padded_cells(1), padded_cells(2));
}

FaceField Grid::make_face_field(const std::string& label) const {
  FaceField f;
  f.x = View3(label + "_x", padded_cells(0) + 1, padded_cells(1), padded_cells(2));
  f.y = View3(label + "_y", padded_cells(0), padded_cells(1) + 1, padded_cells(2));
  f.z = View3(label + "_z", padded_cells(0), padded_cells(1), padded_cells(2) + 1);
  return f;
}

}  // namespace plunge::solver
