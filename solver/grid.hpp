// Non-uniform tensor-product Cartesian grid (docs/architecture.md section 2); its axes are built
// by solver/axis_spec.hpp.
#pragma once

#include "kernels/grid_metric.hpp"
#include "kernels/types.hpp"
#include "solver/axis_spec.hpp"

#include <string>
#include <vector>

namespace plunge::solver {

// The GridMetric of the interior faces `nodes` (n + 1 per axis) with `ghosts` ghost layers each
// side; ghost cells mirror the boundary cells, so a symmetry plane sees the same spacing each side.
// Grid builds its metric with it, and the multigrid hierarchy its coarse levels' (solver/multigrid.cpp).
// Views are labelled label_prefix + "face_x" and so on.
GridMetric make_grid_metric(const std::vector<double> (&nodes)[3], int ghosts, const std::string& label_prefix);

enum class Range { interior, with_ghosts, x_faces, y_faces, z_faces };

class Grid {
 public:
  static constexpr int ghosts = grid_ghost_layers;  // second-order upwind reaches two cells upstream

  Grid(const AxisSpec& x, const AxisSpec& y, const AxisSpec& z);

  const GridMetric& metric() const { return metric_; }
  int cells(int d) const { return metric_.n[d]; }
  int padded_cells(int d) const { return metric_.n[d] + 2 * ghosts; }
  long interior_cells() const { return static_cast<long>(cells(0)) * cells(1) * cells(2); }
  bool is_2d() const { return cells(1) == 1; }
  // Interior face coordinates of axis d (n + 1 values), on the host.
  const std::vector<double>& nodes(int d) const { return nodes_[d]; }
  double extent(int d) const { return nodes_[d].back() - nodes_[d].front(); }

  IndexBox range(Range r) const;
  IndexBox faces(int d) const { return range(static_cast<Range>(static_cast<int>(Range::x_faces) + d)); }

  CellField make_cell_field(const std::string& label) const;
  FaceField make_face_field(const std::string& label) const;

 private:
  GridMetric metric_;
  std::vector<double> nodes_[3];
};

}  // namespace plunge::solver
