// Non-uniform tensor-product Cartesian grid (docs/architecture.md section 2).
//
// Each axis is either uniform (a number of cells) or built from refined zones: inside a zone the
// spacing is the zone's, outside it grows geometrically by at most the stretching ratio per cell,
// up to an optional maximum spacing. The spacing law h(x) = min over zones of
// (h_zone + ln(r) * distance to the zone) gives h_{i+1}/h_i = r when marched cell by cell; the
// nodes are then placed at equal steps of s(x) = integral dx / h(x), with the cell count rounded
// up, so every spacing is at most the requested one and every neighbour ratio at most r, while the
// last node lands exactly on the domain end.
#pragma once

#include "kernels/grid_metric.hpp"
#include "kernels/types.hpp"

#include <string>
#include <vector>

namespace plunge::solver {

struct RefinedZone {
  double lo = 0, hi = 0;  // [m]
  double spacing = 0;     // [m]
};

struct AxisSpec {
  double lo = 0, hi = 1;  // domain extent [m]
  int cells = 0;          // > 0: uniform with this many cells; 0: built from zones
  std::vector<RefinedZone> zones;
  double stretch_ratio = 1.1;  // largest ratio of neighbouring spacings outside zones
  double max_spacing = 0;      // [m]; 0: no cap
};

// Nodes (faces) of one axis, from lo to hi inclusive. Throws std::invalid_argument on a bad spec.
std::vector<double> build_axis_nodes(const AxisSpec& spec, const std::string& axis_name = "axis");

// The GridMetric of the interior faces `nodes` (n + 1 per axis) with `ghosts` ghost layers each
// side; ghost cells mirror the boundary cells, so a symmetry plane sees the same spacing each side.
// Grid builds its metric with it, and the multigrid hierarchy its coarse levels' (solver/multigrid.cpp).
// Views are labelled label_prefix + "face_x" and so on.
GridMetric make_grid_metric(const std::vector<double> (&nodes)[3], int ghosts, const std::string& label_prefix);

enum class Range { interior, with_ghosts, x_faces, y_faces, z_faces };

class Grid {
 public:
  static constexpr int ghosts = 2;  // second-order upwind reaches two cells upstream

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
