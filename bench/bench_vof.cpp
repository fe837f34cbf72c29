// Micro-benchmarks of the VOF sub-step kernels (kernels/vof.hpp, kernels/green_gauss.hpp) on a
// 2D grid (256 x 1 x 256) and a 3D grid (64^3), with a disk / sphere of water of radius 0.3
// whose interface is smeared over a few cells, carried diagonally at a cell Courant number 0.3.
//
// Bytes counted (each array read or written once, 8 bytes per value; N_c interior cells, N_d
// faces normal to axis d):
//   hric_flux:      per axis with more than one cell: flux and antidiffusive flux (2 N_d) plus
//                   alpha, outflow rate and three gradient components (5 N_c); an axis with one
//                   cell (y in 2D) has only boundary faces: 2 N_d.
//   plic_flux:      as hric_flux plus the fluid fraction (6 N_c per axis with more than one cell);
//                   the plane fit (Newton on the box-plane cut) is compute, not bytes.
//   update:         alpha read and written, fluid fraction (3 N_c), face flux and limited water
//                   flux on every face (2 sum N_d).
//   green_gauss:    alpha (N_c), node values written then read (2 N_nodes), gradient (3 N_c).
//   flux_limiter:   alpha, fluid fraction, r+ and r- (4 N_c), flux and antidiffusive flux
//                   (2 sum N_d).
#include "bench/bench_common.hpp"
#include "kernels/green_gauss.hpp"
#include "kernels/plic.hpp"
#include "kernels/vof.hpp"
#include "solver/grid.hpp"

#include <cmath>

namespace plunge::bench {

namespace {

// The benchmark case: grid, fields with a smeared interface, diagonal face fluxes, gradients.
struct VofCase {
  solver::Grid grid;
  CellField alpha, fluid_fraction, outflow_rate, r_plus, r_minus;
  FaceField flux, water;
  View3 nodes;
  kernels::CellVector grad;
  IndexBox cells;
  Real dt = 0;
  double n_cells = 0, n_faces[3] = {0, 0, 0}, n_nodes = 0;

  static solver::Grid make_grid(bool three_d, int n) {
    solver::AxisSpec a, y;
    a.cells = n;
    y.cells = three_d ? n : 1;
    y.hi = three_d ? 1.0 : 1.0 / n;
    return solver::Grid(a, y, a);
  }

  VofCase(bool three_d, int n) : grid(make_grid(three_d, n)) {
    alpha = grid.make_cell_field("bench::alpha");
    fluid_fraction = grid.make_cell_field("bench::fluid_fraction");
    outflow_rate = grid.make_cell_field("bench::outflow_rate");
    r_plus = grid.make_cell_field("bench::r_plus");
    r_minus = grid.make_cell_field("bench::r_minus");
    flux = grid.make_face_field("bench::flux");
    water = grid.make_face_field("bench::water");
    nodes = kernels::make_node_field("bench::nodes", grid.metric());
    grad = {grid.make_cell_field("bench::gx"), grid.make_cell_field("bench::gy"), grid.make_cell_field("bench::gz")};
    cells = grid.range(solver::Range::interior);
    Kokkos::deep_copy(fluid_fraction, 1.0);

    const double h = 1.0 / n;
    auto a = Kokkos::create_mirror_view(alpha);
    for (size_t i = 0; i < a.extent(0); ++i)
      for (size_t j = 0; j < a.extent(1); ++j)
        for (size_t k = 0; k < a.extent(2); ++k) {
          const double x = (static_cast<double>(i) - 1.5) * h - 0.5, z = (static_cast<double>(k) - 1.5) * h - 0.5;
          const double y = three_d ? (static_cast<double>(j) - 1.5) * h - 0.5 : 0.0;
          a(i, j, k) = 0.5 * (1 - std::tanh((std::sqrt(x * x + y * y + z * z) - 0.3) / (1.5 * h)));
        }
    Kokkos::deep_copy(alpha, a);

    const double vel[3] = {1, three_d ? 1.0 : 0.0, 1};
    const double dy = grid.extent(1) / grid.cells(1);
    for (int d = 0; d < 3; ++d) {
      const double area = d == 1 ? h * h : h * dy;
      Kokkos::deep_copy(flux[d], vel[d] * area);
      const IndexBox f = grid.faces(d);
      n_faces[d] = static_cast<double>(f.size());
    }
    n_cells = static_cast<double>(cells.size());
    const IndexBox nb = kernels::green_gauss_node_box(grid.metric());
    n_nodes = static_cast<double>(nb.size());
    const Real max_rate = kernels::vof_courant_rates(cells, grid.metric(), flux, fluid_fraction, outflow_rate);
    dt = 0.3 / max_rate;
    kernels::green_gauss_gradient(cells, grid.metric(), alpha, nodes, grad);
    hric_all();
    kernels::fct_limiter_factors(cells, grid.metric(), alpha, flux, water, fluid_fraction, dt, true, r_plus, r_minus);
    for (int d = 0; d < 3; ++d)
      kernels::limit_flux(d, grid.faces(d), alpha, flux[d], water[d], r_plus, r_minus, dt, water[d]);
    Kokkos::fence();
  }

  void hric_all() {
    const kernels::HricParams p;
    for (int d = 0; d < 3; ++d)
      kernels::hric_flux(d, grid.faces(d), grid.metric(), alpha, flux[d], outflow_rate, grad, dt, p, water[d]);
  }

  void plic_all() {
    const kernels::HricParams p;
    for (int d = 0; d < 3; ++d)
      kernels::plic_flux(d, grid.faces(d), grid.metric(), alpha, flux[d], outflow_rate, grad, fluid_fraction, dt, 1e-6,
                         p, water[d]);
  }

  double plic_bytes() const {
    double b = 0;
    for (int d = 0; d < 3; ++d) b += 2 * n_faces[d] + (grid.cells(d) > 1 ? 6 * n_cells : 0.0);
    return b * sizeof(Real);
  }

  double hric_bytes() const {
    double b = 0;
    for (int d = 0; d < 3; ++d) b += 2 * n_faces[d] + (grid.cells(d) > 1 ? 5 * n_cells : 0.0);
    return b * sizeof(Real);
  }
  double face_sum() const { return n_faces[0] + n_faces[1] + n_faces[2]; }
};

void set_label(benchmark::State& state) { state.SetLabel(state.range(0) == 3 ? "64^3" : "256^2 (2D)"); }

VofCase make_case(const benchmark::State& state) {
  return state.range(0) == 3 ? VofCase(true, 64) : VofCase(false, 256);
}

void BM_VofHricFlux(benchmark::State& state) {
  VofCase c = make_case(state);
  for (auto _ : state) time_kernel(state, [&] { c.hric_all(); });
  report_bandwidth(state, c.hric_bytes());
  set_label(state);
}
BENCHMARK(BM_VofHricFlux)->Arg(2)->Arg(3)->UseManualTime()->Unit(benchmark::kMicrosecond);

void BM_VofPlicFlux(benchmark::State& state) {
  VofCase c = make_case(state);
  for (auto _ : state) time_kernel(state, [&] { c.plic_all(); });
  report_bandwidth(state, c.plic_bytes());
  set_label(state);
}
BENCHMARK(BM_VofPlicFlux)->Arg(2)->Arg(3)->UseManualTime()->Unit(benchmark::kMicrosecond);

void BM_VofUpdate(benchmark::State& state) {
  VofCase c = make_case(state);
  // The update changes alpha in place; the traffic and work per call do not depend on its values.
  for (auto _ : state)
    time_kernel(state, [&] {
      kernels::vof_update(c.cells, c.grid.metric(), c.alpha, c.flux, c.water, c.fluid_fraction, c.dt, true);
    });
  report_bandwidth(state, (3 * c.n_cells + 2 * c.face_sum()) * sizeof(Real));
  set_label(state);
}
BENCHMARK(BM_VofUpdate)->Arg(2)->Arg(3)->UseManualTime()->Unit(benchmark::kMicrosecond);

void BM_VofGreenGauss(benchmark::State& state) {
  VofCase c = make_case(state);
  for (auto _ : state)
    time_kernel(state, [&] { kernels::green_gauss_gradient(c.cells, c.grid.metric(), c.alpha, c.nodes, c.grad); });
  report_bandwidth(state, (4 * c.n_cells + 2 * c.n_nodes) * sizeof(Real));
  set_label(state);
}
BENCHMARK(BM_VofGreenGauss)->Arg(2)->Arg(3)->UseManualTime()->Unit(benchmark::kMicrosecond);

void BM_VofFluxLimiter(benchmark::State& state) {
  VofCase c = make_case(state);
  for (auto _ : state)
    time_kernel(state, [&] {
      kernels::fct_limiter_factors(c.cells, c.grid.metric(), c.alpha, c.flux, c.water, c.fluid_fraction, c.dt, true,
                                   c.r_plus, c.r_minus);
    });
  report_bandwidth(state, (4 * c.n_cells + 2 * c.face_sum()) * sizeof(Real));
  set_label(state);
}
BENCHMARK(BM_VofFluxLimiter)->Arg(2)->Arg(3)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace plunge::bench
