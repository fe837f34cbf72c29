// Case texts shared by the two-phase validation tests (default suite and `long`).
#pragma once

#include "solver/case.hpp"
#include "solver/simulation.hpp"

#include <chrono>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace plunge::validation {

// Martin and Moyce (1952), Phil. Trans. R. Soc. A 244, 312-324: surge-front position of the
// collapsing column, n^2 = 2, a = 2.25 in, T = t sqrt(2 g / a), Z = x / a (their Tables 2 and 6 as
// tabulated in the VOF/SPH validation literature; the same points appear in PySPH's
// dam-break reference data for this series).
inline const std::vector<double>& martin_moyce_T() {
  static const std::vector<double> v{0.41, 0.84, 1.19, 1.43, 1.63, 1.83, 1.98, 2.20,
                                     2.32, 2.51, 2.65, 2.83, 2.98, 3.11, 3.33};
  return v;
}
inline const std::vector<double>& martin_moyce_Z() {
  static const std::vector<double> v{1.11, 1.22, 1.44, 1.67, 1.89, 2.11, 2.33, 2.56,
                                     2.78, 3.00, 3.22, 3.44, 3.67, 3.89, 4.11};
  return v;
}

constexpr double dam_break_a = 0.05715;  // 2.25 in [m]

// The dam-break tank: the column [0, a] x [0, 2a] in a 5a x 3a box with a no-slip floor (the
// tank's), free-slip side walls (they see no flow along them before T = 3.4) and an open top.
// `transport`: the momentum transport ("mass", the default, or "volume"; docs/validation.md);
// `model`: the turbulence model, "laminar" or "k_omega" (the ambient turbulence 5% of the front's
// speed scale sqrt(2 g a), 1.06 m/s: the water starts at rest and has no speed of its own).
inline std::string dam_break_case(int cells_per_a, double end_T, const std::string& transport = "mass",
                                  const std::string& model = "laminar") {
  const double a = dam_break_a;
  const double t_end = end_T / std::sqrt(2 * 9.81 / a);
  std::ostringstream s;
  s.precision(17);
  s << "[case]\nname = \"dam_break_test\"\n"
    << "[grid.x]\nlo = 0.0\nhi = " << 5 * a << "\ncells = " << 5 * cells_per_a << "\n"
    << "[grid.y]\nlo = 0.0\nhi = 0.01\ncells = 1\n"
    << "[grid.z]\nlo = 0.0\nhi = " << 3 * a << "\ncells = " << 3 * cells_per_a << "\n"
    << "[[water.boxes]]\nx = [0.0, " << a << "]\nz = [0.0, " << 2 * a << "]\n"
    << "[boundary]\nx_lo = \"wall_free_slip\"\nx_hi = \"wall_free_slip\"\nz_lo = \"wall_no_slip\"\n"
    << "z_hi = \"pressure_outlet\"\n"
    << "[time]\nend = " << t_end << "\ndt = 1e-4\nadaptive = true\nmax_courant = 0.25\ndt_max = 1e-3\n"
    << "max_interface_courant = 0.25\n"
    << "[solver]\nmax_outer = 2\nmomentum_transport = \"" << transport << "\"\n"
    << "[turbulence]\nmodel = \"" << model << "\"\n";
  if (model != "laminar") s << "reference_velocity = " << std::sqrt(2 * 9.81 * a) << "\n";
  return s.str();
}

// The surge front: the largest x at which a row of alpha within `band` of the floor crosses 1/2
// (interpolated between cell centres); band 0 takes the bottom row alone.
//  - The bottom row is issue 4's measure (dam_break_max_error, the first tests below).
//  - The leading edge within a/4 of the floor is issue 18's (dam_break_shifted_error): over the
//    no-slip floor the surge's toe rides up, and the first row, half a cell above the floor, lags
//    it by more as the grid is refined. After the time shift, the bottom row runs 5.1, 5.5, 5.9
//    and 6.0% behind the data at a/12, a/16, a/24, a/32, the leading edge 4.2, 4.4, 3.8 and 3.4%;
//    bands of a/8 and a/2 find the same edge at a/32. Martin and Moyce recorded the surge's
//    leading edge. Unshifted, at T = 1.19, the leading edge of the volume transport's run is 12.8%
//    ahead at a/16 where its bottom row is 9.2% (the mass transport's: 14.8% both).
inline double surge_front(const solver::Simulation& sim, double band = 0) {
  const auto& grid = sim.grid();
  auto alpha = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.fields().alpha);
  auto xc = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grid.metric().centre[0]);
  auto zc = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grid.metric().centre[2]);
  const int g = solver::Grid::ghosts, nx = grid.cells(0);
  double front = grid.nodes(0).front();
  for (int k = g; k < g + grid.cells(2) && (k == g || zc(k) < band); ++k)
    for (int i = g; i < g + nx; ++i) {
      const double a0 = alpha(i, g, k);
      if (a0 < 0.5) continue;
      if (i + 1 < g + nx && alpha(i + 1, g, k) < 0.5) {
        const double a1 = alpha(i + 1, g, k);
        front = std::max(front, xc(i) + (a0 - 0.5) / (a0 - a1) * (xc(i + 1) - xc(i)));
      } else if (i + 1 == g + nx) {
        front = grid.nodes(0).back();
      }
    }
  return front;
}

// The computed surge front against the dimensionless time: T = t sqrt(2 g / a), Z = x / a.
struct FrontHistory {
  std::vector<double> T, Z;
  double wall_seconds = 0;
  double max_ratio_water = 0;  // the largest mu_t / mu in the water over the run (k-omega)
  // Z at T, interpolated between the steps.
  double at(double t) const {
    size_t n = 1;
    while (n + 1 < T.size() && T[n] < t) ++n;
    const double w = (t - T[n - 1]) / (T[n] - T[n - 1]);
    return (1 - w) * Z[n - 1] + w * Z[n];
  }
  // The first T at which the front reaches z, interpolated.
  double time_of(double z) const {
    for (size_t n = 1; n < T.size(); ++n)
      if (Z[n] >= z) return T[n - 1] + (z - Z[n - 1]) / (Z[n] - Z[n - 1]) * (T[n] - T[n - 1]);
    return T.back();
  }
};

// `band`: surge_front's, in units of a.
inline FrontHistory dam_break_front(int cells_per_a, double band, const std::string& transport = "mass",
                                    double end_T = 3.4, const std::string& model = "laminar") {
  const solver::Case c = solver::parse_case(dam_break_case(cells_per_a, end_T, transport, model), "dam_break_test");
  solver::Simulation sim(c);
  const double tscale = std::sqrt(2 * 9.81 / dam_break_a);
  FrontHistory h;
  h.T.push_back(0);
  h.Z.push_back(1);
  std::ostringstream log;
  const auto t0 = std::chrono::steady_clock::now();
  sim.run("", log, [&](const solver::Simulation& s, const solver::StepStats& st) {
    h.max_ratio_water = std::max(h.max_ratio_water, st.turbulence.max_ratio_water);
    h.T.push_back(s.time() * tscale);
    h.Z.push_back(surge_front(s, band * dam_break_a) / dam_break_a);
  });
  h.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return h;
}

// The signed relative errors on Z at the measured times T >= 1 (> 0: ahead of the data), the
// computed time as it is; returns the largest magnitude.
inline double dam_break_max_error(const FrontHistory& h, std::vector<double>* errors) {
  double worst = 0;
  for (size_t m = 0; m < martin_moyce_T().size(); ++m) {
    const double T = martin_moyce_T()[m];
    if (T < 1.0) continue;
    const double err = (h.at(T) - martin_moyce_Z()[m]) / martin_moyce_Z()[m];
    if (errors) errors->push_back(err);
    worst = std::max(worst, std::abs(err));
  }
  return worst;
}

// Runs the dam break and returns the largest relative error on Z at the measured times T >= 1
// (the gate opening slows the experiment's first instants); `errors` gets every point.
inline double dam_break_max_error(int cells_per_a, std::vector<double>* errors, double* wall_seconds,
                                  const std::string& transport = "mass") {
  const FrontHistory h = dam_break_front(cells_per_a, 0.0, transport);
  if (wall_seconds) *wall_seconds = h.wall_seconds;
  return dam_break_max_error(h, errors);
}

// The experiment's own time origin: Martin and Moyce could not time the release of their gate, so
// they fixed each run's origin such that the front passed Z = 1.44 at T = 1.19 (n^2 = 2). The
// computed time is shifted the same way, T' = T + (1.19 - T(Z = 1.44)), and the later measured
// points (T > 1.19) are compared at T'. `shift` gets the shift in T (> 0: the computed front
// reached Z = 1.44 early). Returns the largest magnitude of the signed errors put in `errors`.
inline double dam_break_shifted_error(const FrontHistory& h, std::vector<double>* errors, double* shift) {
  const double s = 1.19 - h.time_of(1.44);
  if (shift) *shift = s;
  double worst = 0;
  for (size_t m = 0; m < martin_moyce_T().size(); ++m) {
    const double T = martin_moyce_T()[m];
    if (!(T > 1.19)) continue;
    const double err = (h.at(T - s) - martin_moyce_Z()[m]) / martin_moyce_Z()[m];
    if (errors) errors->push_back(err);
    worst = std::max(worst, std::abs(err));
  }
  return worst;
}

}  // namespace plunge::validation
