// The cell-centred scalar transport that k and omega share (kernels/scalar_transport.hpp, issue
// 18): a manufactured solution on a moving, rotating grid cut by a plane wall, and a passive
// scalar's conservation in the same grid.
//
// The geometry: a 2D unit square cut by the plane wall eta = n . (x - x0) = 0 (fluid where
// eta > 0), tilted 20 degrees to the grid, with the fluid fractions and face apertures of the
// exact cut. The flow relative to the grid is uniform and along the wall, U t; the absolute
// velocity adds the grid's own (a translation and a rotation), so the kernel sees u - u_grid.
// With exact apertures the relative fluxes are divergence-free to round-off in every cut cell
// (the wall segment carries none).
#include "kernels/bdf.hpp"
#include "kernels/plane_cut.hpp"
#include "kernels/projection.hpp"
#include "solver/grid.hpp"
#include "solver/scalar_transport.hpp"
#include "tests/unit/half_plane.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <vector>

using namespace plunge;
using namespace plunge::solver;

namespace {

constexpr double kTilt = 20.0 * M_PI / 180.0;
const double kNormal[2] = {-std::sin(kTilt), std::cos(kTilt)};   // (x, z) components, into the fluid
const double kTangent[2] = {std::cos(kTilt), std::sin(kTilt)};   // along the wall
const double kOrigin[2] = {0.5, 0.3};                            // a point of the wall
constexpr double kSpeed = 1.0;                                    // U [m/s], relative to the grid

double eta(double x, double z) { return kNormal[0] * (x - kOrigin[0]) + kNormal[1] * (z - kOrigin[1]); }
double xi(double x, double z) { return kTangent[0] * x + kTangent[1] * z; }

Frame moving_frame() {
  Frame f;
  f.velocity[0] = 0.3;
  f.velocity[2] = -0.7;
  f.angular_velocity[1] = 0.8;
  return f;
}

struct CutSquare {
  Grid grid;
  CellField fluid_fraction;
  FaceField aperture, velocity, flux;
  kernels::CutCentroids centroids;  // fluid centroids of the cells, open-part centroids of the faces
  std::vector<double> centroid_x, centroid_z;  // of each padded cell's fluid part (flat k-fastest index)

  static AxisSpec axis(double lo, double hi, int n) {
    AxisSpec a;
    a.lo = lo, a.hi = hi, a.cells = n;
    return a;
  }
  explicit CutSquare(int n)
      : grid(axis(0, 1, n), axis(0, 1.0 / n, 1), axis(0, 1, n)),
        fluid_fraction(grid.make_cell_field("test::ff")),
        aperture(grid.make_face_field("test::aperture")),
        velocity(grid.make_face_field("test::u")),
        flux(grid.make_face_field("test::flux")) {
    const GridMetric& g = grid.metric();
    auto xf = Kokkos::create_mirror_view_and_copy(HostSpace(), g.face[0]);
    auto zf = Kokkos::create_mirror_view_and_copy(HostSpace(), g.face[2]);
    auto xc = Kokkos::create_mirror_view_and_copy(HostSpace(), g.centre[0]);
    auto zc = Kokkos::create_mirror_view_and_copy(HostSpace(), g.centre[2]);
    auto yc = Kokkos::create_mirror_view_and_copy(HostSpace(), g.centre[1]);
    auto ff = Kokkos::create_mirror_view(fluid_fraction);
    const int ni = ff.extent(0), nj = ff.extent(1), nk = ff.extent(2);
    centroid_x.assign(ni * nj * nk, 0);
    centroid_z.assign(ni * nj * nk, 0);
    const Real n3[3] = {kNormal[0], 0, kNormal[1]};
    for (int i = 0; i < ni; ++i)
      for (int j = 0; j < nj; ++j)
        for (int k = 0; k < nk; ++k) {
          const double w[3] = {xf(i + 1) - xf(i), 1, zf(k + 1) - zf(k)};
          const Real ww[3] = {w[0], w[1], w[2]};
          // Fraction of the cell with eta > 0: one minus the part below the plane through x0.
          const Real dist = eta(xc(i), zc(k));
          ff(i, j, k) = 1 - kernels::box_fraction_below_plane(-dist, n3, ww);
          const int flat = (i * nj + j) * nk + k;
          plunge::testing::half_plane_centroid(eta, xf(i), xf(i + 1), zf(k), zf(k + 1), xc(i), zc(k), centroid_x[flat], centroid_z[flat]);
        }
    Kokkos::deep_copy(fluid_fraction, ff);
    for (int b = 0; b < 3; ++b) {
      centroids.cell.v[b] = grid.make_cell_field("test::centroid");
      auto h = Kokkos::create_mirror_view(centroids.cell.v[b]);
      for (int i = 0; i < ni; ++i)
        for (int j = 0; j < nj; ++j)
          for (int k = 0; k < nk; ++k) {
            const int flat = (i * nj + j) * nk + k;
            h(i, j, k) = b == 0 ? centroid_x[flat] : (b == 2 ? centroid_z[flat] : yc(j));
          }
      Kokkos::deep_copy(centroids.cell.v[b], h);
    }
    const Frame frame = moving_frame();
    for (int c = 0; c < 3; ++c) {
      auto ap = Kokkos::create_mirror_view(aperture[c]);
      auto u = Kokkos::create_mirror_view(velocity[c]);
      const int t = c == 0 ? 2 : 0;  // the tangential coordinate of an x or z face in the plane
      plunge::View3 centre_view(std::string("test::face_centroid"), ap.extent(0), ap.extent(1), ap.extent(2));
      auto fc = Kokkos::create_mirror_view(centre_view);
      for (int i = 0; i < int(ap.extent(0)); ++i)
        for (int j = 0; j < int(ap.extent(1)); ++j)
          for (int k = 0; k < int(ap.extent(2)); ++k) {
            double x0, z0, x1, z1, r[3];
            if (c == 0) {
              x0 = x1 = xf(i), z0 = zf(k), z1 = zf(k + 1);
              r[0] = xf(i), r[1] = yc(j), r[2] = zc(k);
            } else if (c == 2) {
              z0 = z1 = zf(k), x0 = xf(i), x1 = xf(i + 1);
              r[0] = xc(i), r[1] = yc(j), r[2] = zf(k);
            } else {
              x0 = xf(i), x1 = xf(i + 1), z0 = z1 = zc(k);  // a y face: its x extent at mid-height
              r[0] = xc(i), r[1] = 0, r[2] = zc(k);
            }
            double middle = 0.5;
            ap(i, j, k) = c == 1 ? ff(i, 0, k) : plunge::testing::half_plane_segment(eta, x0, z0, x1, z1, middle);
            fc(i, j, k) = t == 2 ? z0 + middle * (z1 - z0) : x0 + middle * (x1 - x0);
            const double rel = c == 0 ? kSpeed * kTangent[0] : (c == 2 ? kSpeed * kTangent[1] : 0.0);
            u(i, j, k) = frame.velocity_at(r, c) + rel;
          }
      Kokkos::deep_copy(aperture[c], ap);
      if (c != 1) {
        Kokkos::deep_copy(centre_view, fc);
        centroids.face[c][t] = centre_view;
      }
      Kokkos::deep_copy(velocity[c], u);
      kernels::face_volume_flux(g, grid.faces(c), c, velocity[c], aperture[c], frame, flux[c]);
    }
  }

  // phi = f(centroid) on every padded cell (interior, or ghosts only).
  void set(const CellField& phi, const std::function<double(double, double)>& f, bool ghosts_only) const {
    auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), phi);
    const int ni = h.extent(0), nj = h.extent(1), nk = h.extent(2), g = grid.metric().ng;
    for (int i = 0; i < ni; ++i)
      for (int j = 0; j < nj; ++j)
        for (int k = 0; k < nk; ++k) {
          const bool ghost = i < g || i >= ni - g || k < g || k >= nk - g;
          if (ghosts_only && !ghost) continue;
          const int flat = (i * nj + j) * nk + k;
          h(i, j, k) = f(centroid_x[flat], centroid_z[flat]);
        }
    Kokkos::deep_copy(phi, h);
  }

  // Largest |phi - f(centroid)| over the interior fluid cells.
  double max_error(const CellField& phi, const std::function<double(double, double)>& f) const {
    auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), phi);
    auto ff = Kokkos::create_mirror_view_and_copy(HostSpace(), fluid_fraction);
    const int ni = h.extent(0), nj = h.extent(1), nk = h.extent(2), g = grid.metric().ng;
    double worst = 0;
    for (int i = g; i < ni - g; ++i)
      for (int k = g; k < nk - g; ++k) {
        const int j = g;  // 2D: the one interior cell in y
        if (ff(i, j, k) <= 0) continue;
        const int flat = (i * nj + j) * nk + k;
        worst = std::fmax(worst, std::fabs(h(i, j, k) - f(centroid_x[flat], centroid_z[flat])));
      }
    return worst;
  }
};

// The manufactured solution: phi = exp(-t) (cos(a xi) + cos(b eta)) + 2, with zero normal
// gradient on the wall (d/d eta of cos(b eta) vanishes at eta = 0), and its source
// S = d phi/dt + U d phi/d xi - Gamma laplacian(phi).
constexpr double kA = 2 * M_PI, kB = 1.5 * M_PI, kGamma = 0.01;
double exact(double x, double z, double t) {
  return std::exp(-t) * (std::cos(kA * xi(x, z)) + std::cos(kB * eta(x, z))) + 2;
}
double source(double x, double z, double t) {
  const double e = std::exp(-t), ca = std::cos(kA * xi(x, z)), cb = std::cos(kB * eta(x, z));
  return -e * (ca + cb) - kSpeed * e * kA * std::sin(kA * xi(x, z)) + kGamma * e * (kA * kA * ca + kB * kB * cb);
}

// phi with its two history levels, a uniform Gamma and the transport's inputs on the cut square.
struct CutTransport {
  CellField phi, phi_n, phi_nm1, gamma;
  kernels::ScalarInputs in;
  CutTransport(const CutSquare& s, double diffusivity)
      : phi(s.grid.make_cell_field("test::phi")),
        phi_n(s.grid.make_cell_field("test::phi_n")),
        phi_nm1(s.grid.make_cell_field("test::phi_nm1")),
        gamma(s.grid.make_cell_field("test::gamma")) {
    Kokkos::deep_copy(gamma, diffusivity);
    in.g = s.grid.metric();
    in.phi_n = phi_n, in.phi_nm1 = phi_nm1;
    in.flux = s.flux, in.aperture = s.aperture, in.fluid_fraction = s.fluid_fraction, in.centroids = s.centroids;
    in.diffusivity = gamma;
    in.is_2d = 1;
  }
  // Step m of a constant dt: its BDF coefficients (BDF1 first) and the history moved on by one.
  void begin_step(int m, double dt) {
    kernels::set_time_step(in, kernels::BdfCoefficients::for_step(dt, dt, m == 0), dt);
    Kokkos::deep_copy(phi_nm1, phi_n);
    Kokkos::deep_copy(phi_n, phi);
  }
};

// Max-norm error at t_end on n^2 cells, steps at a Courant number of 0.5.
double manufactured_error(int n, double t_end) {
  CutSquare s(n);
  CutTransport run(s, kGamma);
  const CellField su = s.grid.make_cell_field("test::su");
  run.in.source_u = su;
  ScalarTransport::Options opt;
  opt.tolerance = 1e-12;
  opt.max_passes = 500;
  ScalarTransport transport(s.grid, "test::mms", opt);
  const int steps = static_cast<int>(std::ceil(t_end / (0.5 / n / kSpeed)));
  const double dt = t_end / steps;
  s.set(run.phi, [](double x, double z) { return exact(x, z, 0); }, false);
  Kokkos::deep_copy(run.phi_n, run.phi);
  for (int m = 0; m < steps; ++m) {
    const double t = (m + 1) * dt;
    run.begin_step(m, dt);
    s.set(su, [t](double x, double z) { return source(x, z, t); }, false);
    const ScalarSolveStats st = transport.solve(run.in, run.phi, [&](const CellField& f) {
      s.set(f, [t](double x, double z) { return exact(x, z, t); }, true);
    });
    EXPECT_TRUE(st.converged) << "step " << m << ": residual " << st.residual;
  }
  return s.max_error(run.phi, [t_end](double x, double z) { return exact(x, z, t_end); });
}

}  // namespace

TEST(ScalarTransport, ManufacturedSolutionOnAMovingCutCellGrid) {
  // 64^2 to 256^2 cells to t = 0.125 s (16 to 64 steps; the flow carries the solution 8 to 32
  // cells along the wall). The wall cuts each grid differently, so the error's ratio wanders:
  // from 32^2 to 64^2 to 128^2 (to t = 0.25 s) it gave 1.93 and 1.71. Without the cut cells'
  // centroids (their values at the cell centres, the faces' at the face centres) the order is
  // 0.6: the cells at the wall hold their inflow faces' values.
  const double t_end = 0.125;
  const double e1 = manufactured_error(64, t_end), e2 = manufactured_error(128, t_end), e3 = manufactured_error(256, t_end);
  const double order_12 = std::log2(e1 / e2), order_23 = std::log2(e2 / e3);
  std::cout << "[ scalar ] manufactured solution, max-norm error on 64^2, 128^2, 256^2: " << e1 << ", " << e2 << ", "
            << e3 << "; order " << order_12 << ", " << order_23 << "\n";
  EXPECT_GE(order_23, 1.7);  // issue 18: second-order upwind and central diffusion, order >= 1.7 in the max norm
}

TEST(ScalarTransport, PassiveScalarIsConservedInAMovingCutCellGrid) {
  // A Gaussian blob carried along the wall past the cut cells and diffused (Gamma = 1e-3 m^2/s:
  // after the 20 steps its tail at the domain's sides is below 1e-28 of its peak, so nothing
  // crosses them; with the manufactured case's 1e-2 it reaches them at 1e-10), in the flux form:
  // sum phi V_f must stay what it was to round-off (the solve's tolerance is 1e-15).
  CutSquare s(64);
  CutTransport run(s, 1e-3);
  run.in.conservative = 1;
  ScalarTransport::Options opt;
  opt.tolerance = 1e-15;
  opt.max_passes = 2000;
  ScalarTransport transport(s.grid, "test::blob", opt);
  auto blob = [](double x, double z) { return std::exp(-(std::pow(x - 0.45, 2) + std::pow(z - 0.35, 2)) / 0.0025); };
  s.set(run.phi, blob, false);
  Kokkos::deep_copy(run.phi_n, run.phi);
  const IndexBox cells = s.grid.range(Range::interior);
  auto total = [&] { return kernels::scalar_total(cells, s.grid.metric(), run.phi, s.fluid_fraction); };
  const double q0 = total();
  const double dt = 0.5 / 64;
  double worst = 0;
  for (int m = 0; m < 20; ++m) {
    run.begin_step(m, dt);
    const ScalarSolveStats st =
        transport.solve(run.in, run.phi, [&](const CellField& f) { s.set(f, [](double, double) { return 0.0; }, true); });
    EXPECT_TRUE(st.converged) << "step " << m << ": residual " << st.residual;
    worst = std::fmax(worst, std::fabs(total() - q0) / q0);
  }
  std::cout << "[ scalar ] passive scalar over 20 steps: largest relative change of sum phi V_f " << worst << "\n";
  EXPECT_LT(worst, 1e-12);
}
