#include "solver/grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace plunge::solver {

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
