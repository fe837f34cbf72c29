// The channel flow of the k-omega validation (issue 18), shared by the default suite
// (tests/unit/test_channel.cpp) and the finer grids (tests/long/test_channel_long.cpp).
//
// Units: the half height delta = 1 m, u_tau = 1 m/s, rho = 1 kg/m^3 and nu = 1 / Re_tau, so a
// length in m times Re_tau is in wall units and a speed in m/s is U+. The half channel: a no-slip
// wall at z = 0, a symmetry plane at z = delta (the centreline). In the steady state the wall
// shear balances the driving gradient, tau_w = G delta, so G = 1 Pa/m gives u_tau = 1 exactly.
// x has 2 cells of 2 m (periodic; the flow does not vary along x, and the seam is crossed).
// The flow starts from rest with k = 0.5 m^2/s^2 and omega = 5 1/s everywhere (mu_t = 100 mu):
// it spins up in about 100 delta / u_tau.
#pragma once

#include "solver/simulation.hpp"

#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace plunge::validation {

struct ChannelSetup {
  double re_tau = 1000;
  // The wall-normal axis: uniform with `cells`, or a zone of `wall_spacing` at the wall stretched
  // by `stretch` up to `max_spacing`.
  int cells = 0;
  double wall_spacing = 0, stretch = 1, max_spacing = 0;
  double end = 150;   // s: the spin-up
  double dt = 0.1;    // s
  int sweeps = 50;    // momentum sweeps a predictor (the stretched axis' diffusion is stiff)
};

inline std::string channel_case(const ChannelSetup& s) {
  std::ostringstream c;
  c << std::setprecision(17);
  c << "[case]\nname = \"channel\"\n"
    << "[grid.x]\nlo = 0.0\nhi = 4.0\ncells = 2\n"
    << "[grid.y]\nlo = 0.0\nhi = 0.1\ncells = 1\n"
    << "[grid.z]\nlo = 0.0\nhi = 1.0\n";
  if (s.cells > 0)
    c << "cells = " << s.cells << "\n";
  else
    c << "stretch_ratio = " << s.stretch << "\nmax_spacing = " << s.max_spacing << "\n[[grid.z.zones]]\nlo = 0.0\nhi = "
      << s.wall_spacing << "\nspacing = " << s.wall_spacing << "\n";
  const double nu = 1 / s.re_tau;
  c << "[fluids]\nwater_density = 1.0\nair_density = 1.0\nwater_viscosity = " << nu << "\nair_viscosity = " << nu
    << "\ngravity = 0.0\n"
    << "[water]\nlevel = 10.0\n"
    << "[boundary]\nx_lo = \"periodic\"\nx_hi = \"periodic\"\nz_lo = \"wall_no_slip\"\nz_hi = \"symmetry\"\n"
    << "mean_pressure_gradient = [-1.0, 0.0, 0.0]\n"
    << "[time]\nend = " << s.end << "\ndt = " << s.dt << "\n"
    << "[solver]\nmomentum_sweeps = " << s.sweeps << "\nmax_outer = 3\nvelocity_scale = 1.0\n"
    << "[turbulence]\nmodel = \"k_omega\"\nk = 0.5\nomega = 5.0\n";
  return c.str();
}

struct ChannelResult {
  std::vector<double> y_plus, u_plus;  // cell centres
  double bulk = 0;                     // U_b+
  double bulk_change = 0;              // |U_b+ change| over the last 10 s, relative
  double wall_shear = 0;               // tau_w / (rho u_tau^2) from the wall function's viscosity
  double first_y_plus = 0;             // the first cell centre's y+ (the exact u_tau)
  // U+ at y+ by linear interpolation in ln y+ between the cell centres (the log layer's shape).
  double u_at(double y) const {
    for (size_t m = 0; m + 1 < y_plus.size(); ++m)
      if (y_plus[m] <= y && y <= y_plus[m + 1]) {
        const double t = std::log(y / y_plus[m]) / std::log(y_plus[m + 1] / y_plus[m]);
        return u_plus[m] + t * (u_plus[m + 1] - u_plus[m]);
      }
    return std::nan("");
  }
};

inline double bulk_velocity(const solver::Simulation& sim) {
  const solver::Grid& grid = sim.grid();
  const int g = solver::Grid::ghosts;
  auto u = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.fields().velocity[0]);
  double sum = 0;
  for (int k = g; k < g + grid.cells(2); ++k) sum += u(g, g, k) * (grid.nodes(2)[k - g + 1] - grid.nodes(2)[k - g]);
  return sum / grid.extent(2);
}

inline ChannelResult run_channel(const ChannelSetup& s) {
  solver::Simulation sim(solver::parse_case(channel_case(s), "channel.toml"));
  std::ostringstream log;
  double bulk_before = 0;
  sim.run("", log, [&](const solver::Simulation& run, const solver::StepStats&) {
    if (std::abs(run.time() - (s.end - 10)) < 0.5 * s.dt) bulk_before = bulk_velocity(run);
  });
  const solver::Grid& grid = sim.grid();
  const int g = solver::Grid::ghosts;
  auto u = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.fields().velocity[0]);
  ChannelResult r;
  for (int k = g; k < g + grid.cells(2); ++k) {
    const double z = 0.5 * (grid.nodes(2)[k - g] + grid.nodes(2)[k - g + 1]);
    r.y_plus.push_back(z * s.re_tau);
    r.u_plus.push_back(0.5 * (u(g, g, k) + u(g + 1, g, k)));
  }
  r.bulk = bulk_velocity(sim);
  r.bulk_change = std::abs(r.bulk / bulk_before - 1);
  r.first_y_plus = r.y_plus[0];
  // tau_w = mu_w u_P / y_P with the wall viscosity the momentum used (kernels/wall_function.hpp).
  auto mu_w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.flow_solver().turbulence()->domain_walls().viscosity);
  r.wall_shear = mu_w(g, g, g - 1) * r.u_plus[0] / (r.y_plus[0] / s.re_tau);
  return r;
}

// The same channel with its walls as a body (cut cells, kernels/wall_function.hpp's wall
// friction), at Re_tau = 1000 on cells of about 0.1 delta (the wall function's y+ of 30 to 120):
//  - aligned: the half channel over a slab z < 0 whose face lies 0.3 of a cell above a grid line
//    (z_lo = -0.3 h, 11 cells up to the centreline z = delta = 1: h = 1 / 10.7), x periodic as
//    above;
//  - rotated: the whole channel (two walls, 2 delta = 2) between slabs at an angle theta to x,
//    in a box periodic in x and z. The pattern (channel, slab) repeats every P across the flow;
//    it is periodic in z with P / cos(theta) = nz h and in x with P / sin(theta) = nx h, so
//    tan(theta) = nz / nx: 24 / 136 gives theta = 10.008 deg, h = 0.1, P = 2.3635 (slabs 0.3635
//    thick). The driving gradient lies along the channel, G = (cos, sin) theta.
// The bulk velocity is the volume flux across a vertical line (the same on every line, the flow
// being periodic and incompressible) over the channel's height, averaged over the lines.
struct BodyChannelSetup {
  bool rotated = false;
  int cells = 10;  // per delta (the wall function's channel: 10 or 5)
  double pad = 10;  // m: how far the body's slabs reach beyond the domain (its ghosts: 4 m along x)
  double end = 150, dt = 0.1;
  int sweeps = 50;
  std::string stl;  // where to write the body's surface
};

struct BodyChannelGeometry {
  double h, x_hi, z_lo, z_hi, angle_deg, period, height;  // height: the channel's across the flow
  int nx, nz;
};
inline BodyChannelGeometry body_channel_geometry(const BodyChannelSetup& s) {
  BodyChannelGeometry g;
  if (!s.rotated) {
    g.h = 1 / (s.cells + 0.7), g.nx = 2, g.nz = s.cells + 1, g.x_hi = 4, g.z_lo = -0.3 * g.h, g.z_hi = 1;
    g.angle_deg = 0, g.period = 0, g.height = 1;
  } else {
    const int m = 10 / s.cells;  // 1 or 2
    g.h = 0.1 * m, g.nx = 136 / m, g.nz = 24 / m, g.x_hi = g.nx * g.h, g.z_lo = 0, g.z_hi = g.nz * g.h;
    const double theta = std::atan2(double(g.nz), double(g.nx));
    g.angle_deg = theta * 180 / M_PI;
    g.period = g.z_hi * std::cos(theta), g.height = 2;
  }
  return g;
}

// An ASCII STL of prisms along y, each a closed solid with its normals out: quadrilaterals
// p0..p3 in the x-z plane, counter-clockwise as drawn with x to the right and z up (which is
// clockwise seen from +y: the order p0, p1, p2 has the normal -y), extruded from y0 to y1.
inline void write_prisms_stl(const std::string& path, const std::vector<std::array<double, 8>>& quads, double y0,
                             double y1) {
  std::ofstream f(path);
  f << std::setprecision(17) << "solid slabs\n";
  auto tri = [&](const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c) {
    f << "facet normal 0 0 0\nouter loop\n";
    for (const auto* v : {&a, &b, &c}) f << "vertex " << (*v)[0] << " " << (*v)[1] << " " << (*v)[2] << "\n";
    f << "endloop\nendfacet\n";
  };
  for (const auto& q : quads) {
    std::array<double, 3> lo[4], hi[4];
    for (int m = 0; m < 4; ++m) lo[m] = {q[2 * m], y0, q[2 * m + 1]}, hi[m] = {q[2 * m], y1, q[2 * m + 1]};
    // The y1 face (+y) reversed, the y0 face (-y) as given; the sides (the edge m -> m + 1's
    // outward normal in x-z is (dz, -dx)).
    tri(hi[0], hi[3], hi[2]), tri(hi[0], hi[2], hi[1]);
    tri(lo[0], lo[1], lo[2]), tri(lo[0], lo[2], lo[3]);
    for (int m = 0; m < 4; ++m) {
      const int n = (m + 1) % 4;
      tri(lo[m], hi[m], hi[n]), tri(lo[m], hi[n], lo[n]);
    }
  }
  f << "endsolid slabs\n";
}

inline std::string body_channel_case(const BodyChannelSetup& s) {
  const BodyChannelGeometry g = body_channel_geometry(s);
  std::vector<std::array<double, 8>> quads;
  const double pad = s.pad;
  if (!s.rotated) {
    quads.push_back({-pad, -pad, g.x_hi + pad, -pad, g.x_hi + pad, 0, -pad, 0});
  } else {
    const double t = std::tan(g.angle_deg * M_PI / 180), dz = g.z_hi;  // the pattern's period in z
    const double slab = (g.period - g.height) / std::cos(g.angle_deg * M_PI / 180);  // vertical thickness
    for (int m = -2; m <= 1; ++m) {
      const double c = m * dz;  // the slab's lower face z = x tan(theta) + c
      const double xa = -pad, xb = g.x_hi + pad;
      quads.push_back({xa, xa * t + c, xb, xb * t + c, xb, xb * t + c + slab, xa, xa * t + c + slab});
    }
  }
  write_prisms_stl(s.stl, quads, -pad, 0.1 + pad);
  const double theta = g.angle_deg * M_PI / 180;
  std::ostringstream c;
  c << std::setprecision(17);
  c << "[case]\nname = \"body_channel\"\n"
    << "[grid.x]\nlo = 0.0\nhi = " << g.x_hi << "\ncells = " << g.nx << "\n"
    << "[grid.y]\nlo = 0.0\nhi = 0.1\ncells = 1\n"
    << "[grid.z]\nlo = " << g.z_lo << "\nhi = " << g.z_hi << "\ncells = " << g.nz << "\n";
  const double nu = 1e-3;
  c << "[fluids]\nwater_density = 1.0\nair_density = 1.0\nwater_viscosity = " << nu << "\nair_viscosity = " << nu
    << "\ngravity = 0.0\n"
    << "[water]\nlevel = 100.0\n"
    << "[body]\ntype = \"stl\"\nfile = \"" << s.stl << "\"\nmass = 1.0\n"
    << "[boundary]\nx_lo = \"periodic\"\nx_hi = \"periodic\"\n"
    << (s.rotated ? "z_lo = \"periodic\"\nz_hi = \"periodic\"\n" : "z_lo = \"symmetry\"\nz_hi = \"symmetry\"\n")
    << "mean_pressure_gradient = [" << -std::cos(theta) << ", 0.0, " << -std::sin(theta) << "]\n"
    << "[time]\nend = " << s.end << "\ndt = " << s.dt << "\n"
    << "[solver]\nmomentum_sweeps = " << s.sweeps << "\nmax_outer = 3\nvelocity_scale = 1.0\n"
    // The rotated channel's 0.1 m cells along the flow (the domain-wall channel's are 2 m) put
    // the Courant number near 20 at dt = 0.1 s: only the steady state is compared, and the
    // implicit steps keep it (the check is a divergence guard).
    << (s.rotated ? "max_courant_abort = 100.0\n" : "")
    // One fluid: no interface to transport (the VOF would sub-step to its own Courant limit).
    << "vof = \"undisturbed\"\n"
    << "[turbulence]\nmodel = \"k_omega\"\nk = 0.5\nomega = 5.0\n";
  return c.str();
}

// U_b+ of a body channel: the volume flux across the vertical lines of u_x faces over the
// channel's height (across the flow: the vertical line crosses the rotated channel over
// height / cos(theta), where the flux is U_b height).
inline double body_channel_bulk(const solver::Simulation& sim, const BodyChannelGeometry& geo) {
  const solver::Grid& grid = sim.grid();
  const int g = solver::Grid::ghosts;
  auto u = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.fields().velocity[0]);
  auto ap = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.fields().aperture[0]);
  double flux = 0;
  for (int i = g; i < g + grid.cells(0); ++i)
    for (int k = g; k < g + grid.cells(2); ++k) flux += u(i, g, k) * ap(i, g, k) * (grid.nodes(2)[k - g + 1] - grid.nodes(2)[k - g]);
  return flux / grid.cells(0) / geo.height;
}

struct BodyChannelResult {
  double bulk = 0, bulk_change = 0;
};

inline BodyChannelResult run_body_channel(const BodyChannelSetup& s) {
  const BodyChannelGeometry geo = body_channel_geometry(s);
  solver::Simulation sim(solver::parse_case(body_channel_case(s), "body_channel.toml"));
  std::ostringstream log;
  double bulk_before = 0;
  sim.run("", log, [&](const solver::Simulation& run, const solver::StepStats&) {
    if (std::abs(run.time() - (s.end - 10)) < 0.5 * s.dt) bulk_before = body_channel_bulk(run, geo);
  });
  BodyChannelResult r;
  r.bulk = body_channel_bulk(sim, geo);
  r.bulk_change = std::abs(r.bulk / bulk_before - 1);
  return r;
}

inline void report_body_channel(const char* name, const BodyChannelResult& r, const ChannelResult& reference) {
  std::cout << "[ channel ] cut-cell walls, " << name << ": U_b+ " << r.bulk << " (domain walls " << reference.bulk
            << ", " << std::showpos << 100 * (r.bulk / reference.bulk - 1) << std::noshowpos
            << "%), its change over the last 10 s " << r.bulk_change << "\n";
}

// Lee and Moser (2015), Re_tau = 1000: U+ at y+ (the table) and U_b+.
inline const double lm_y[] = {30, 50, 100, 200, 300};
inline const double lm_u[] = {13.45, 14.84, 16.45, 18.20, 19.32};
constexpr double lm_bulk = 19.99;

inline void report(const char* name, const ChannelResult& r) {
  std::cout << "[ channel ] " << name << ": first cell y+ " << r.first_y_plus << ", " << r.y_plus.size()
            << " cells; U_b+ " << r.bulk << " (DNS " << lm_bulk << ", " << std::showpos
            << 100 * (r.bulk / lm_bulk - 1) << std::noshowpos << "%), its change over the last 10 s "
            << r.bulk_change << "; tau_w " << r.wall_shear << "\n             U+";
  for (int m = 0; m < 5; ++m)
    std::cout << "  y+ " << lm_y[m] << ": " << r.u_at(lm_y[m]) << " (" << std::showpos
              << 100 * (r.u_at(lm_y[m]) / lm_u[m] - 1) << std::noshowpos << "%)";
  std::cout << "\n";
}


}  // namespace plunge::validation
