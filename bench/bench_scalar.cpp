// The scalar transport that k and omega share (kernels/scalar_transport.hpp): one red-black
// Gauss-Seidel sweep (both colours, rows recomputed) and the k-omega sources
// (kernels/k_omega.hpp), at two grid sizes in 2D and 3D, each against the run's STREAM triad.
#include "bench/bench_common.hpp"
#include "kernels/k_omega.hpp"
#include "kernels/scalar_transport.hpp"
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
}  // namespace

}  // namespace plunge::bench
