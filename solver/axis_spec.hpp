// One axis of the non-uniform tensor-product Cartesian grid (docs/architecture.md section 2).
// Host-only, with no Kokkos header: the case reader (solver/case.hpp) holds these specs and is
// compiled by the host compiler in a CUDA build.
//
// Each axis is either uniform (a number of cells) or built from refined zones: inside a zone the
// spacing is the zone's, outside it grows geometrically by at most the stretching ratio per cell,
// up to an optional maximum spacing. The spacing law h(x) = min over zones of
// (h_zone + ln(r) * distance to the zone) gives h_{i+1}/h_i = r when marched cell by cell; the
// nodes are then placed at equal steps of s(x) = integral dx / h(x), with the cell count rounded
// up, so every spacing is at most the requested one and every neighbour ratio at most r, while the
// last node lands exactly on the domain end.
#pragma once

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

// The most cells one axis may have, and the whole grid with its ghost layers: far above any case
// that fits a machine (100000 cells per axis is 10 um cells on a 1 m axis), and low enough that
// a cell count, a padded extent and a flat cell index all fit the int the kernels index with
// (2^31 - 1). A spacing that would need more is a mistake in the case (max_spacing = 1e-12 on a
// 0.1 m axis asked for 1e11 cells, which overflowed the int and ran a 1-cell grid).
constexpr int max_axis_cells = 100000;
constexpr int grid_ghost_layers = 2;  // Grid::ghosts (solver/grid.hpp): second-order upwind reaches two cells
constexpr long long max_grid_cells = (1LL << 31) - 1;

// Nodes (faces) of one axis, from lo to hi inclusive. Throws std::invalid_argument on a bad spec,
// naming the axis and the key ("grid.x: max_spacing = 1e-12 ... needs 1e+11 cells ...").
std::vector<double> build_axis_nodes(const AxisSpec& spec, const std::string& axis_name = "axis");

}  // namespace plunge::solver
