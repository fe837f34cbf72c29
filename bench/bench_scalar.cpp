// The scalar transport that k and omega share (kernels/scalar_transport.hpp): one red-black
// Gauss-Seidel sweep (both colours, rows recomputed) and the k-omega sources
// (kernels/k_omega.hpp), at two grid sizes in 2D and 3D, each against the run's STREAM triad; the
// model's cell-wise helpers of the step (the ambient omega, the positive floor, the largest
// viscosity ratio) and the wall function on a body's surface pieces (kernels/wall_function.hpp).
#include "bench/bench_common.hpp"
#include "kernels/k_omega.hpp"
#include "kernels/scalar_transport.hpp"
#include "kernels/wall_function.hpp"
#include "solver/grid.hpp"

namespace plunge::bench {

namespace {
struct ScalarSetup {
  solver::Grid grid;
  CellField phi, phi_k, phi_n, phi_nm1, gamma, rho, su, sp;
  FaceField flux, velocity;
  kernels::ScalarInputs in;
  ScalarSetup(int n, bool is_2d)
      : grid(unit_axis(n), is_2d ? unit_axis(1) : unit_axis(n), unit_axis(n)),
        phi(grid.make_cell_field("bench::phi")),
        phi_k(grid.make_cell_field("bench::phi_k")),
        phi_n(grid.make_cell_field("bench::phi_n")),
        phi_nm1(grid.make_cell_field("bench::phi_nm1")),
        gamma(grid.make_cell_field("bench::gamma")),
        rho(grid.make_cell_field("bench::rho")),
        su(grid.make_cell_field("bench::su")),
        sp(grid.make_cell_field("bench::sp")),
        flux(grid.make_face_field("bench::flux")),
        velocity(grid.make_face_field("bench::u")) {
    Kokkos::deep_copy(phi, 1.0);
    Kokkos::deep_copy(phi_k, 1.0);
    Kokkos::deep_copy(phi_n, 1.0);
    Kokkos::deep_copy(phi_nm1, 1.0);
    Kokkos::deep_copy(gamma, 1e-3);
    Kokkos::deep_copy(rho, 998.2);
    Kokkos::deep_copy(sp, -1.0);
    for (int c = 0; c < 3; ++c) {
      Kokkos::deep_copy(flux[c], 1e-6);
      Kokkos::deep_copy(velocity[c], 0.1);
    }
    in.g = grid.metric();
    in.phi_k = phi_k, in.phi_n = phi_n, in.phi_nm1 = phi_nm1, in.flux = flux;
    in.diffusivity = gamma, in.capacity = rho, in.source_u = su, in.source_p = sp;
    in.c0 = 1.5, in.c1 = -2, in.c2 = 0.5, in.inv_dt = 1e3, in.is_2d = is_2d;
  }
};

// Minimum traffic of one row: phi read and written, phi_k, phi^n, phi^{n-1}, the fluxes (two
// in 2D, three in 3D), Gamma, rho, S_u and S_p once each.
void BM_ScalarSweep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool is_2d = state.range(1) != 0;
  ScalarSetup s(n, is_2d);
  const IndexBox box = s.grid.range(solver::Range::interior);
  for (auto _ : state)
    time_kernel(state, [&] {
      kernels::scalar_sweep(s.in, box, s.phi, 0);
      kernels::scalar_sweep(s.in, box, s.phi, 1);
    });
  report_bandwidth(state, (is_2d ? 11.0 : 12.0) * sizeof(Real) * box.size());
  state.counters["cells"] = double(box.size());
}
BENCHMARK(BM_ScalarSweep)->Args({512, 1})->Args({1024, 1})->Args({64, 0})->Args({128, 0})
    ->UseManualTime()->Unit(benchmark::kMillisecond);

// Minimum traffic: the velocity components (two in 2D), k, omega, rho, mu_t read, the four
// source fields written.
void BM_KOmegaSources(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool is_2d = state.range(1) != 0;
  ScalarSetup s(n, is_2d);
  const IndexBox box = s.grid.range(solver::Range::interior);
  kernels::KOmegaInputs model;
  model.g = s.grid.metric();
  model.velocity = s.velocity;
  model.k = s.phi, model.omega = s.phi_n, model.rho = s.rho, model.mu_t = s.gamma;
  model.is_2d = is_2d;
  const kernels::KOmegaSources out{s.phi_k, s.phi_nm1, s.su, s.sp};
  for (auto _ : state) time_kernel(state, [&] { kernels::k_omega_sources(model, box, out); });
  report_bandwidth(state, (is_2d ? 10.0 : 11.0) * sizeof(Real) * box.size());
  state.counters["cells"] = double(box.size());
}
BENCHMARK(BM_KOmegaSources)->Args({512, 1})->Args({1024, 1})->Args({64, 0})->Args({128, 0})
    ->UseManualTime()->Unit(benchmark::kMillisecond);
// The step's pointwise k-omega kernels (solver/turbulence.cpp): 0 "k_omega::ambient_omega" (rho,
// mu read, omega written), 1 "k_omega::floor" (k, omega, the floor field, the fluid fraction
// read), 2 "k_omega::max_ratio" (mu_t, mu, alpha, the fluid fraction read, twice: water and all).
void BM_KOmegaPointwise(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool is_2d = state.range(1) != 0;
  const int which = static_cast<int>(state.range(2));
  ScalarSetup s(n, is_2d);
  const IndexBox box = s.grid.range(solver::Range::interior);
  const double traffic[3] = {3, 4, 8};
  for (auto _ : state)
    time_kernel(state, [&] {
      if (which == 0) kernels::ambient_omega(box, 0.1, 10, 0, s.rho, s.gamma, s.phi_k);
      if (which == 1) kernels::floor_turbulence(box, s.phi, s.phi_n, s.phi_nm1, 1e-3, s.phi_k, 1e-10);
      if (which == 2) kernels::max_viscosity_ratios(box, s.gamma, s.rho, s.phi, s.phi_n);
    });
  report_bandwidth(state, traffic[which] * sizeof(Real) * box.size());
  state.counters["cells"] = double(box.size());
}
BENCHMARK(BM_KOmegaPointwise)->Args({1024, 1, 0})->Args({1024, 1, 1})->Args({1024, 1, 2})
    ->Args({128, 0, 0})->Args({128, 0, 1})->Args({128, 0, 2})->UseManualTime()->Unit(benchmark::kMillisecond);

// "wall::cut_cells" on a body's surface in 2D: one piece per cell of a diagonal of an n x n grid
// (the cells a wedge's side cuts), each reading its piece (6 values), the sample's six face
// velocities, rho, mu, alpha and writing four values, and the wall cells' six.
void BM_CutWallValues(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  ScalarSetup s(n, true);
  const int g = s.grid.metric().ng;
  IndexList3 cells("bench::pieces", n);
  VectorList area("bench::area", n), centroid("bench::centroid", n);
  auto hc = Kokkos::create_mirror_view(cells);
  auto ha = Kokkos::create_mirror_view(area);
  auto hx = Kokkos::create_mirror_view(centroid);
  const double h = 1.0 / n;
  for (int m = 0; m < n; ++m) {
    hc(m, 0) = g + m, hc(m, 1) = g, hc(m, 2) = g + m;
    ha(m, 0) = -h, ha(m, 1) = 0, ha(m, 2) = h;  // the wall x = z, fluid above it
    hx(m, 0) = (m + 0.75) * h, hx(m, 1) = 0.5, hx(m, 2) = (m + 0.75) * h;
  }
  Kokkos::deep_copy(cells, hc);
  Kokkos::deep_copy(area, ha);
  Kokkos::deep_copy(centroid, hx);
  kernels::CutWallValues out{View1("bench::u_star", n), View1("bench::y_plus", n), View1("bench::mu_w", n),
                             View1("bench::wetted", n)};
  // The wall cells' values too, as the k-omega model asks them (omega, production, friction).
  kernels::CutWallCells wall_cells;
  wall_cells.omega = s.grid.make_cell_field("bench::wall_omega");
  wall_cells.production = s.grid.make_cell_field("bench::wall_production");
  wall_cells.friction.coefficient = s.grid.make_cell_field("bench::wall_friction");
  for (int a = 0; a < 3; ++a) wall_cells.friction.normal[a] = s.grid.make_cell_field("bench::wall_friction_normal");
  for (auto _ : state)
    time_kernel(state, [&] {
      kernels::cut_cell_wall_values(s.grid.metric(), n, cells, area, centroid, s.velocity, FaceField(), s.rho, s.gamma, s.phi,
                                    Frame(), 1, kernels::WallLaw(), 0.072, 0.09, out, wall_cells);
    });
  // Reads: the piece (6), six face velocities, rho, mu, alpha; writes: 4 per piece and 6 atomic
  // read-modify-writes of the sample cell (12).
  report_bandwidth(state, 31.0 * sizeof(Real) * n);
  state.counters["pieces"] = double(n);
}
BENCHMARK(BM_CutWallValues)->Arg(1024)->Arg(4096)->UseManualTime()->Unit(benchmark::kMillisecond);
}  // namespace

}  // namespace plunge::bench
