// VOF transport with HRIC: kernel parity against plain host loops, boundedness and conservation
// on rough flux fields, and the advection of a disk against its exact translated/rotated shape.
#include "kernels/green_gauss.hpp"
#include "kernels/hric.hpp"
#include "kernels/plic.hpp"
#include "kernels/vof.hpp"
#include "solver/grid.hpp"
#include "solver/vof_transport.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

using namespace plunge;
using namespace plunge::solver;

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr int g = Grid::ghosts;

using HostView3 = Kokkos::View<double***, Kokkos::LayoutRight, Kokkos::HostSpace>;

Grid nonuniform_grid_3d() {
  AxisSpec x, y, z;
  x.lo = 0;
  x.hi = 1;
  x.zones = {{0.4, 0.6, 0.05}};
  x.stretch_ratio = 1.2;
  y.lo = 0;
  y.hi = 0.3;
  y.cells = 5;
  z.lo = -0.5;
  z.hi = 0.5;
  z.zones = {{-0.1, 0.1, 0.04}};
  z.stretch_ratio = 1.15;
  return Grid(x, y, z);
}

Grid nonuniform_grid_2d() {
  AxisSpec x, y, z;
  x.lo = 0;
  x.hi = 1;
  x.zones = {{0.3, 0.5, 0.04}};
  x.stretch_ratio = 1.2;
  y.lo = 0;
  y.hi = 0.01;
  y.cells = 1;
  z.lo = 0;
  z.hi = 1;
  z.zones = {{0.5, 0.7, 0.05}};
  z.stretch_ratio = 1.1;
  return Grid(x, y, z);
}

// The unit square in x-z, one cell of 0.01 in y.
Grid square_grid(int n) {
  AxisSpec x, y, z;
  x.cells = n;
  z.cells = n;
  y.hi = 0.01;
  y.cells = 1;
  return Grid(x, y, z);
}

Grid cube_grid(int n) {
  AxisSpec a;
  a.cells = n;
  return Grid(a, a, a);
}

void fill_random(const View3& v, unsigned seed, double lo, double hi) {
  auto h = Kokkos::create_mirror_view(v);
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> dist(lo, hi);
  for (size_t m = 0; m < h.size(); ++m) h.data()[m] = dist(gen);
  Kokkos::deep_copy(v, h);
}

HostView3 to_host(const View3& v) { return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v); }

}  // namespace

// Not in the anonymous namespace: nvcc rejects an extended __host__ __device__ lambda
// (KOKKOS_LAMBDA) in a function with internal linkage.
namespace plunge::test {
// Zero-gradient ghost layers: each ghost cell copies the nearest interior cell.
void fill_zero_gradient(const IndexBox& interior, const CellField& alpha) {
  const IndexBox in = interior;
  IndexBox all;
  for (int d = 0; d < 3; ++d) all.end[d] = static_cast<int>(alpha.extent(d));
  Kokkos::parallel_for(
      "test::vof_zero_gradient_ghosts", policy(all), KOKKOS_LAMBDA(int i, int j, int k) {
        const int ii = i < in.begin[0] ? in.begin[0] : (i >= in.end[0] ? in.end[0] - 1 : i);
        const int jj = j < in.begin[1] ? in.begin[1] : (j >= in.end[1] ? in.end[1] - 1 : j);
        const int kk = k < in.begin[2] ? in.begin[2] : (k >= in.end[2] ? in.end[2] - 1 : k);
        if (ii != i || jj != j || kk != k) alpha(i, j, k) = alpha(ii, jj, kk);
      });
}
}  // namespace plunge::test

namespace {
using plunge::test::fill_zero_gradient;

std::function<void(const CellField&)> zero_gradient_filler(const Grid& grid) {
  const IndexBox interior = grid.range(Range::interior);
  return [interior](const CellField& a) { fill_zero_gradient(interior, a); };
}

// Host widths of the padded cells (ghosts mirror the boundary cells, as Grid does).
std::vector<double> host_widths(const Grid& grid, int d) {
  auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grid.metric().width[d]);
  return std::vector<double>(w.data(), w.data() + w.size());
}

// ---- exact shapes ----------------------------------------------------------------------------

// Fraction of cell [x0, x1] x [z0, z1] inside the disk, from 16 x 16 sub-samples.
double disk_fraction(double x0, double x1, double z0, double z1, double xc, double zc, double r) {
  constexpr int s = 16;
  int inside = 0;
  for (int a = 0; a < s; ++a)
    for (int b = 0; b < s; ++b) {
      const double x = x0 + (x1 - x0) * (a + 0.5) / s, z = z0 + (z1 - z0) * (b + 0.5) / s;
      inside += (x - xc) * (x - xc) + (z - zc) * (z - zc) < r * r;
    }
  return static_cast<double>(inside) / (s * s);
}

// Fraction of a cube cell inside the sphere, from 8 x 8 x 8 sub-samples.
double sphere_fraction(const double lo[3], const double hi[3], const double c[3], double r) {
  constexpr int s = 8;
  int inside = 0;
  for (int a = 0; a < s; ++a)
    for (int b = 0; b < s; ++b)
      for (int e = 0; e < s; ++e) {
        const double p[3] = {lo[0] + (hi[0] - lo[0]) * (a + 0.5) / s, lo[1] + (hi[1] - lo[1]) * (b + 0.5) / s,
                             lo[2] + (hi[2] - lo[2]) * (e + 0.5) / s};
        double d2 = 0;
        for (int m = 0; m < 3; ++m) d2 += (p[m] - c[m]) * (p[m] - c[m]);
        inside += d2 < r * r;
      }
  return static_cast<double>(inside) / (s * s * s);
}

HostView3 disk_field(const Grid& grid, double xc, double zc, double r) {
  HostView3 a("test::disk", grid.padded_cells(0), grid.padded_cells(1), grid.padded_cells(2));
  const auto& x = grid.nodes(0);
  const auto& z = grid.nodes(2);
  for (int i = 0; i < grid.cells(0); ++i)
    for (int k = 0; k < grid.cells(2); ++k)
      a(g + i, g, g + k) = disk_fraction(x[i], x[i + 1], z[k], z[k + 1], xc, zc, r);
  return a;
}

HostView3 sphere_field(const Grid& grid, const double c[3], double r) {
  HostView3 a("test::sphere", grid.padded_cells(0), grid.padded_cells(1), grid.padded_cells(2));
  for (int i = 0; i < grid.cells(0); ++i)
    for (int j = 0; j < grid.cells(1); ++j)
      for (int k = 0; k < grid.cells(2); ++k) {
        const double lo[3] = {grid.nodes(0)[i], grid.nodes(1)[j], grid.nodes(2)[k]};
        const double hi[3] = {grid.nodes(0)[i + 1], grid.nodes(1)[j + 1], grid.nodes(2)[k + 1]};
        a(g + i, g + j, g + k) = sphere_fraction(lo, hi, c, r);
      }
  return a;
}

// sum |alpha - exact| dV / sum exact dV over the interior (uniform cells: dV cancels).
double shape_error(const Grid& grid, const HostView3& alpha, const HostView3& exact) {
  const IndexBox b = grid.range(Range::interior);
  double err = 0, vol = 0;
  for (int i = b.begin[0]; i < b.end[0]; ++i)
    for (int j = b.begin[1]; j < b.end[1]; ++j)
      for (int k = b.begin[2]; k < b.end[2]; ++k) {
        err += std::abs(alpha(i, j, k) - exact(i, j, k));
        vol += exact(i, j, k);
      }
  return err / vol;
}

// ---- flux fields -----------------------------------------------------------------------------

// Uniform velocity (u, v, w) on every face, the boundary faces included: the domain is open, so
// the field is divergence-free; air comes in through the upstream boundaries (zero-gradient
// ghosts hold alpha = 0 there) and the numerical-diffusion tail of alpha leaves downstream.
FaceField uniform_flux(const Grid& grid, const double vel[3]) {
  FaceField f = grid.make_face_field("test::flux");
  for (int d = 0; d < 3; ++d) {
    auto h = Kokkos::create_mirror_view(f[d]);
    Kokkos::deep_copy(h, 0.0);
    const IndexBox b = grid.faces(d);
    const int e1 = (d + 1) % 3, e2 = (d + 2) % 3;
    for (int i = b.begin[0]; i < b.end[0]; ++i)
      for (int j = b.begin[1]; j < b.end[1]; ++j)
        for (int k = b.begin[2]; k < b.end[2]; ++k) {
          const int idx[3] = {i, j, k};
          const double area = (grid.nodes(e1)[idx[e1] - g + 1] - grid.nodes(e1)[idx[e1] - g]) *
                              (grid.nodes(e2)[idx[e2] - g + 1] - grid.nodes(e2)[idx[e2] - g]);
          h(i, j, k) = vel[d] * area;
        }
    Kokkos::deep_copy(f[d], h);
  }
  return f;
}

// x-z fluxes from a stream function at the nodes: F_x = dy (psi_top - psi_bottom),
// F_z = -dy (psi_right - psi_left); every cell's net flux is then zero to round-off.
FaceField stream_function_flux(const Grid& grid, const std::function<double(double, double)>& psi) {
  FaceField f = grid.make_face_field("test::flux");
  auto hx = Kokkos::create_mirror_view(f.x);
  auto hy = Kokkos::create_mirror_view(f.y);
  auto hz = Kokkos::create_mirror_view(f.z);
  Kokkos::deep_copy(hx, 0.0);
  Kokkos::deep_copy(hy, 0.0);
  Kokkos::deep_copy(hz, 0.0);
  const auto& x = grid.nodes(0);
  const auto& z = grid.nodes(2);
  const double dy = grid.extent(1);
  const int nx = grid.cells(0), nz = grid.cells(2);
  for (int i = 0; i <= nx; ++i)
    for (int k = 0; k < nz; ++k) hx(g + i, g, g + k) = dy * (psi(x[i], z[k + 1]) - psi(x[i], z[k]));
  for (int i = 0; i < nx; ++i)
    for (int k = 0; k <= nz; ++k) hz(g + i, g, g + k) = -dy * (psi(x[i + 1], z[k]) - psi(x[i], z[k]));
  Kokkos::deep_copy(f.x, hx);
  Kokkos::deep_copy(f.y, hy);
  Kokkos::deep_copy(f.z, hz);
  return f;
}

CellField ones(const Grid& grid) {
  CellField f = grid.make_cell_field("test::fluid_fraction");
  Kokkos::deep_copy(f, 1.0);
  return f;
}

struct RunResult {
  double shape_error = 0, min_alpha = 1, max_alpha = 0, relative_mass_error = 0, max_courant = 0, seconds = 0;
  double relative_outflow = 0;  // water that left through the boundary / initial water
  int substeps = 0;
};

// Advances alpha over `steps` calls of advance(dt) and compares with `exact`.
RunResult run(const Grid& grid, const HostView3& initial, const HostView3& exact, const FaceField& flux, double dt,
              int steps, VofTransport::Options opt = VofTransport::Options{}) {
  CellField alpha = grid.make_cell_field("test::alpha");
  Kokkos::deep_copy(alpha, initial);
  CellField ff = ones(grid);
  VofTransport vof(grid, opt);
  const auto filler = zero_gradient_filler(grid);
  RunResult r;
  double mass_error = 0, initial_volume = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) {
    const VofStats st = vof.advance(alpha, flux, ff, dt, filler);
    if (s == 0) initial_volume = st.initial_volume;
    mass_error += st.mass_error;
    r.relative_outflow -= st.boundary_inflow;
    r.min_alpha = std::min(r.min_alpha, st.min_alpha);
    r.max_alpha = std::max(r.max_alpha, st.max_alpha);
    r.max_courant = std::max(r.max_courant, st.max_interface_courant);
    r.substeps += st.substeps;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.relative_mass_error = mass_error / initial_volume;
  r.relative_outflow /= initial_volume;
  r.shape_error = shape_error(grid, to_host(alpha), exact);
  return r;
}

void print(const char* name, const std::string& grid, const RunResult& r) {
  std::printf("[ vof      ] %s %s: shape error %.4f, alpha in [%.3e, 1 + %.3e], relative mass error %.2e, "
              "outflow %.2e, %d sub-steps, max interface Courant %.3f, %.2f s\n",
              name, grid.c_str(), r.shape_error, r.min_alpha, r.max_alpha - 1, r.relative_mass_error, r.relative_outflow,
              r.substeps, r.max_courant, r.seconds);
}

// ---- host references for the kernels --------------------------------------------------------

// HRIC as written in the papers (docs/hric.md), for parity: a plain transcription.
double reference_hric_face_value(double au, double ac, double ad, double co, double cos_theta) {
  if (std::abs(ad - au) <= 1e-12) return ac;
  const double xc = (ac - au) / (ad - au);
  if (xc < 0 || xc > 1) return ac;
  double xf = xc < 0.5 ? 2 * xc : 1.0;
  if (co > 0.7)
    xf = xc;
  else if (co >= 0.3)
    xf = xc + (xf - xc) * (0.7 - co) / (0.7 - 0.3);
  const double s = std::sqrt(std::abs(cos_theta));
  xf = xf * s + xc * (1 - s);
  return au + xf * (ad - au);
}

}  // namespace

// ---- kernels ---------------------------------------------------------------------------------

TEST(VofKernels, HricNvdLimits) {
  using namespace plunge::kernels;
  // The NVD of Muzaferija and Peric: upwind outside [0, 1], 2 xi_C below 0.5, 1 above.
  EXPECT_EQ(hric_nvd(-0.2), -0.2);
  EXPECT_EQ(hric_nvd(1.3), 1.3);
  EXPECT_EQ(hric_nvd(0.0), 0.0);
  EXPECT_EQ(hric_nvd(0.2), 0.4);
  EXPECT_EQ(hric_nvd(0.5), 1.0);
  EXPECT_EQ(hric_nvd(0.8), 1.0);
  EXPECT_EQ(hric_nvd(1.0), 1.0);
  // Courant blend: kept below 0.3, half-way at 0.5, upwind above 0.7.
  EXPECT_EQ(hric_courant_blend(0.8, 0.4, 0.29, 0.3, 0.7), 0.8);
  EXPECT_NEAR(hric_courant_blend(0.8, 0.4, 0.5, 0.3, 0.7), 0.6, 1e-15);
  EXPECT_EQ(hric_courant_blend(0.8, 0.4, 0.71, 0.3, 0.7), 0.4);
  // Angle: interface normal along the face normal keeps the value, across it gives upwind.
  EXPECT_EQ(hric_angle_blend(0.8, 0.4, 1.0), 0.8);
  EXPECT_EQ(hric_angle_blend(0.8, 0.4, 0.0), 0.4);
  EXPECT_NEAR(hric_angle_blend(0.8, 0.4, 0.25), 0.6, 1e-15);
  // Face values: upwind (exactly alpha_C) outside the monotone range and on a flat stencil.
  HricParams p;
  EXPECT_EQ(hric_face_value(0.5, 0.9, 0.2, 0.1, 1.0, p), 0.9);  // xi_C < 0: local maximum
  EXPECT_EQ(hric_face_value(0.0, 1.0, 0.5, 0.1, 1.0, p), 1.0);  // xi_C > 1
  EXPECT_EQ(hric_face_value(0.3, 0.3, 0.3, 0.1, 1.0, p), 0.3);
  // A step: alpha_U = 1, alpha_C = 0.5, alpha_D = 0 -> xi_C = 0.5, face value = alpha_D (downwind).
  EXPECT_NEAR(hric_face_value(1.0, 0.5, 0.0, 0.1, 1.0, p), 0.0, 1e-15);
  EXPECT_NEAR(hric_face_value(1.0, 0.5, 0.0, 0.8, 1.0, p), 0.5, 1e-15);  // Co > 0.7: upwind
  EXPECT_NEAR(hric_face_value(1.0, 0.5, 0.0, 0.1, 0.0, p), 0.5, 1e-15);  // interface along the flow
  p.angle_correction = false;
  EXPECT_NEAR(hric_face_value(1.0, 0.5, 0.0, 0.1, 0.0, p), 0.0, 1e-15);
  // Modified HRIC: ULTIMATE-QUICKEST (6 xi_C + 3)/8 as the blending partner, no Courant blend.
  HricParams m;
  m.variant = HricVariant::modified;
  EXPECT_NEAR(hric_normalised_face_value(0.6, 0.9, 0.0, m), (6 * 0.6 + 3) / 8, 1e-15);
  EXPECT_NEAR(hric_normalised_face_value(0.6, 0.9, 1.0, m), 1.0, 1e-15);
  EXPECT_NEAR(hric_normalised_face_value(0.1, 0.0, 0.0, m), 0.2, 1e-15);  // min(2 xi_C, UQ)
  // Every variant stays in [xi_C, 1] (the face value between alpha_C and alpha_D).
  for (double xc = 0; xc <= 1.0; xc += 0.01)
    for (double co = 0; co <= 1.0; co += 0.05)
      for (double c = 0; c <= 1.0; c += 0.1) {
        for (const HricParams& q : {HricParams{}, m}) {
          const double xf = hric_normalised_face_value(xc, co, c, q);
          ASSERT_GE(xf, xc - 1e-15);
          ASSERT_LE(xf, 1.0 + 1e-15);
        }
      }
}

TEST(VofKernels, HricFaceValueParity) {
  const Grid grid = nonuniform_grid_3d();
  const GridMetric& m = grid.metric();
  CellField alpha = grid.make_cell_field("test::alpha");
  fill_random(alpha, 11, 0.0, 1.0);
  CellField rate = grid.make_cell_field("test::rate");
  const double dt = 0.01;
  fill_random(rate, 12, 0.0, 1.0 / dt);  // Courant numbers across [0, 1]: all three blend regimes
  kernels::CellVector grad{grid.make_cell_field("gx"), grid.make_cell_field("gy"), grid.make_cell_field("gz")};
  fill_random(grad.x, 13, -1, 1);
  fill_random(grad.y, 14, -1, 1);
  fill_random(grad.z, 15, -1, 1);
  FaceField flux = grid.make_face_field("test::flux");
  FaceField anti = grid.make_face_field("test::anti");
  const kernels::HricParams p;
  auto a = to_host(alpha), r = to_host(rate), gx = to_host(grad.x), gy = to_host(grad.y), gz = to_host(grad.z);
  long checked = 0, downwind_biased = 0;
  double max_err = 0;
  for (int d = 0; d < 3; ++d) {
    fill_random(flux[d], 20 + d, -1, 1);
    kernels::hric_flux(d, grid.faces(d), m, alpha, flux[d], rate, grad, dt, p, anti[d]);
    auto f = to_host(flux[d]), A = to_host(anti[d]);
    const IndexBox b = grid.faces(d);
    const int di = d == 0, dj = d == 1, dk = d == 2;
    for (int i = b.begin[0]; i < b.end[0]; ++i)
      for (int j = b.begin[1]; j < b.end[1]; ++j)
        for (int k = b.begin[2]; k < b.end[2]; ++k) {
          const int idx[3] = {i, j, k};
          double ref = 0;
          if (idx[d] != g && idx[d] != g + grid.cells(d)) {
            const bool pos = f(i, j, k) > 0;
            const int ci = pos ? i - di : i, cj = pos ? j - dj : j, ck = pos ? k - dk : k;
            const int di2 = pos ? i : i - di, dj2 = pos ? j : j - dj, dk2 = pos ? k : k - dk;
            const int ui = pos ? i - 2 * di : i + di, uj = pos ? j - 2 * dj : j + dj, uk = pos ? k - 2 * dk : k + dk;
            const double gv[3] = {gx(ci, cj, ck), gy(ci, cj, ck), gz(ci, cj, ck)};
            const double cos_theta = std::abs(gv[d]) / std::sqrt(gv[0] * gv[0] + gv[1] * gv[1] + gv[2] * gv[2]);
            const double af = reference_hric_face_value(a(ui, uj, uk), a(ci, cj, ck), a(di2, dj2, dk2),
                                                        r(ci, cj, ck) * dt, cos_theta);
            ref = f(i, j, k) * dt * (af - a(ci, cj, ck));
            downwind_biased += std::abs(ref) > 1e-6;
          }
          max_err = std::max(max_err, std::abs(A(i, j, k) - ref));
          ++checked;
        }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_GT(downwind_biased, checked / 10);  // the comparison exercised the compressive branch
  // |F dt| <= 0.01 and face values in [0, 1]: different evaluation order costs ~1e-17.
  EXPECT_LT(max_err, 1e-14);
}

namespace {
// Host Green-Gauss node-based gradient of the interior cells, written out plainly.
void reference_green_gauss(const Grid& grid, const HostView3& phi, HostView3& gx, HostView3& gy, HostView3& gz) {
  const std::vector<double> w[3] = {host_widths(grid, 0), host_widths(grid, 1), host_widths(grid, 2)};
  const bool two_d = grid.is_2d();
  auto node = [&](int i, int j, int k) {
    double s = 0, v = 0;
    for (int a = i - 1; a <= i; ++a)
      for (int c = k - 1; c <= k; ++c) {
        if (two_d) {
          s += w[0][a] * w[2][c] * phi(a, g, c);
          v += w[0][a] * w[2][c];
        } else {
          for (int b = j - 1; b <= j; ++b) {
            s += w[0][a] * w[1][b] * w[2][c] * phi(a, b, c);
            v += w[0][a] * w[1][b] * w[2][c];
          }
        }
      }
    return s / v;
  };
  const IndexBox b = grid.range(Range::interior);
  for (int i = b.begin[0]; i < b.end[0]; ++i)
    for (int j = b.begin[1]; j < b.end[1]; ++j)
      for (int k = b.begin[2]; k < b.end[2]; ++k) {
        double face[3][2];
        for (int d = 0; d < 3; ++d)
          for (int side = 0; side < 2; ++side) {
            double s = 0;
            for (int p = 0; p < 2; ++p)
              for (int q = 0; q < 2; ++q) {
                int n[3] = {i, j, k};
                n[d] += side;
                n[(d + 1) % 3] += p;
                n[(d + 2) % 3] += q;
                s += node(n[0], n[1], n[2]);
              }
            face[d][side] = s / 4;
          }
        gx(i, j, k) = (face[0][1] - face[0][0]) / w[0][i];
        gy(i, j, k) = (face[1][1] - face[1][0]) / w[1][j];
        gz(i, j, k) = (face[2][1] - face[2][0]) / w[2][k];
      }
}

double green_gauss_parity_error(const Grid& grid, unsigned seed) {
  CellField phi = grid.make_cell_field("test::phi");
  fill_random(phi, seed, 0, 1);
  View3 nodes = kernels::make_node_field("test::nodes", grid.metric());
  kernels::CellVector grad{grid.make_cell_field("gx"), grid.make_cell_field("gy"), grid.make_cell_field("gz")};
  kernels::green_gauss_gradient(grid.range(Range::interior), grid.metric(), phi, nodes, grad);
  auto h = to_host(phi);
  HostView3 rx("rx", h.extent(0), h.extent(1), h.extent(2)), ry("ry", h.extent(0), h.extent(1), h.extent(2)),
      rz("rz", h.extent(0), h.extent(1), h.extent(2));
  reference_green_gauss(grid, h, rx, ry, rz);
  auto kx = to_host(grad.x), ky = to_host(grad.y), kz = to_host(grad.z);
  const IndexBox b = grid.range(Range::interior);
  double err = 0;
  for (int i = b.begin[0]; i < b.end[0]; ++i)
    for (int j = b.begin[1]; j < b.end[1]; ++j)
      for (int k = b.begin[2]; k < b.end[2]; ++k) {
        const double scale = 1 + std::abs(rx(i, j, k)) + std::abs(ry(i, j, k)) + std::abs(rz(i, j, k));
        err = std::max(err, (std::abs(kx(i, j, k) - rx(i, j, k)) + std::abs(ky(i, j, k) - ry(i, j, k)) +
                             std::abs(kz(i, j, k) - rz(i, j, k))) / scale);
        if (grid.is_2d()) err = std::max(err, std::abs(ky(i, j, k)));  // exactly zero in 2D
      }
  return err;
}
}  // namespace

TEST(VofKernels, GreenGaussGradientParity) {
  // Same sums in a different order: round-off relative to the gradient's size (~1/h ~ 30).
  EXPECT_LT(green_gauss_parity_error(nonuniform_grid_3d(), 31), 1e-12);
  EXPECT_LT(green_gauss_parity_error(nonuniform_grid_2d(), 32), 1e-12);
}

// The PLIC slab (kernels/plic.hpp): the two slabs that split a cell along an axis hold the
// cell's water between them, the whole cell is alpha, and a level plane gives the 1D answer.
TEST(VofKernels, PlicSlabsSplitTheCellsWater) {
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> u(-1, 1), pos(0.2, 2), frac(0.01, 0.99);
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    double m[3] = {u(gen), trial % 2 ? 0.0 : u(gen), u(gen)};
    const double len = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
    for (double& v : m) v /= len;
    const double w[3] = {pos(gen), pos(gen), pos(gen)};
    const double alpha = frac(gen);
    const double s = kernels::settled_plane_offset(alpha, m, w);
    for (int d = 0; d < 3; ++d) {
      const double t = frac(gen) * w[d];
      const double high = kernels::plic_slab_fraction(s, m, w, d, 1, t);
      const double low = kernels::plic_slab_fraction(s, m, w, d, -1, w[d] - t);
      worst = std::max(worst, std::abs(high * t + low * (w[d] - t) - alpha * w[d]));
      worst = std::max(worst, std::abs(kernels::plic_slab_fraction(s, m, w, d, 1, w[d]) - alpha));
    }
  }
  EXPECT_LT(worst, 1e-10);
  // Level water 0.3 deep in a cell 1 high: a top slab 0.8 thick holds 0.1 of water, the bottom
  // slab 0.2 thick is full.
  const double up[3] = {0, 0, 1}, w[3] = {1, 1, 1};
  const double s = kernels::settled_plane_offset(0.3, up, w);
  EXPECT_NEAR(kernels::plic_slab_fraction(s, up, w, 2, 1, 0.8), 0.1 / 0.8, 1e-12);
  EXPECT_NEAR(kernels::plic_slab_fraction(s, up, w, 2, -1, 0.2), 1.0, 1e-12);
}

TEST(VofKernels, GreenGaussExactForLinearFieldOnUniformGrid) {
  // On a uniform grid node averages of a linear field are exact, so is the gradient.
  const Grid grid = cube_grid(8);
  CellField phi = grid.make_cell_field("test::phi");
  auto h = Kokkos::create_mirror_view(phi);
  auto c = [](size_t i) { return (static_cast<double>(i) - g + 0.5) / 8.0; };
  for (size_t i = 0; i < h.extent(0); ++i)
    for (size_t j = 0; j < h.extent(1); ++j)
      for (size_t k = 0; k < h.extent(2); ++k)
        h(i, j, k) = 0.3 + 2.0 * c(i) - 1.5 * c(j) + 0.7 * c(k);
  Kokkos::deep_copy(phi, h);
  View3 nodes = kernels::make_node_field("test::nodes", grid.metric());
  kernels::CellVector grad{grid.make_cell_field("gx"), grid.make_cell_field("gy"), grid.make_cell_field("gz")};
  kernels::green_gauss_gradient(grid.range(Range::interior), grid.metric(), phi, nodes, grad);
  auto gx = to_host(grad.x), gy = to_host(grad.y), gz = to_host(grad.z);
  const IndexBox b = grid.range(Range::interior);
  for (int i = b.begin[0]; i < b.end[0]; ++i)
    for (int j = b.begin[1]; j < b.end[1]; ++j)
      for (int k = b.begin[2]; k < b.end[2]; ++k) {
        ASSERT_NEAR(gx(i, j, k), 2.0, 1e-12);
        ASSERT_NEAR(gy(i, j, k), -1.5, 1e-12);
        ASSERT_NEAR(gz(i, j, k), 0.7, 1e-12);
      }
}

// ---- boundedness and conservation on rough fluxes -------------------------------------------

namespace {
struct RoughResult {
  double min_alpha = 1, max_alpha = 0, conservation_error = 0, divergence_volume = 0;
  int substeps = 0;
};

// `steps` calls of advance(dt) from `initial`, or from random alpha if `initial` is empty.
RoughResult rough_run(const Grid& grid, const FaceField& flux, VofTransport::Options opt, int steps, double dt,
                      unsigned seed, const HostView3& initial = HostView3()) {
  CellField alpha = grid.make_cell_field("test::alpha");
  if (initial.size() > 0) {
    Kokkos::deep_copy(alpha, initial);
  } else {
    // Blocks of pure phases with mixed cells in between: every HRIC branch and the limiter fire.
    auto h = Kokkos::create_mirror_view(alpha);
    std::mt19937 gen(seed);
    std::uniform_real_distribution<double> u(0, 1);
    for (size_t m = 0; m < h.size(); ++m) {
      const double x = u(gen);
      h.data()[m] = x < 0.4 ? 0.0 : (x < 0.8 ? 1.0 : u(gen));
    }
    Kokkos::deep_copy(alpha, h);
  }
  CellField ff = ones(grid);
  VofTransport vof(grid, opt);
  const auto filler = zero_gradient_filler(grid);
  RoughResult r;
  const double total_volume = grid.extent(0) * grid.extent(1) * grid.extent(2);
  for (int s = 0; s < steps; ++s) {
    const VofStats st = vof.advance(alpha, flux, ff, dt, filler);
    r.min_alpha = std::min(r.min_alpha, st.min_alpha);
    r.max_alpha = std::max(r.max_alpha, st.max_alpha);
    r.conservation_error = std::max(r.conservation_error,
                                    std::abs(st.mass_error - st.divergence_volume) / total_volume);
    r.divergence_volume += st.divergence_volume;
    r.substeps += st.substeps;
  }
  return r;
}
}  // namespace

TEST(VofTransport, BoundedAndConservativeOnNonSolenoidalFlux3D) {
  // A sphere in a diagonal flow with +-30 % random noise on every face flux (not divergence-free:
  // a SIMPLE residual far worse than a converged one), walls closed far away. The FCT limiter must
  // keep alpha in [0, 1]; water changes only by the alpha div(F) term, to round-off.
  const Grid grid = cube_grid(24);
  const double centre[3] = {0.4, 0.4, 0.4};
  const HostView3 sphere = sphere_field(grid, centre, 0.2);
  const double vel[3] = {1, 1, 1};
  FaceField flux = uniform_flux(grid, vel);
  std::mt19937 gen(40);
  std::uniform_real_distribution<double> noise(-0.3, 0.3);
  for (int d = 0; d < 3; ++d) {
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), flux[d]);
    for (size_t i = 0; i < h.extent(0); ++i)
      for (size_t j = 0; j < h.extent(1); ++j)
        for (size_t k = 0; k < h.extent(2); ++k) {
          const long idx[3] = {static_cast<long>(i), static_cast<long>(j), static_cast<long>(k)};
          const bool wall = idx[d] == g || idx[d] == g + grid.cells(d);
          h(i, j, k) = wall ? 0.0 : h(i, j, k) * (1 + noise(gen));
        }
    Kokkos::deep_copy(flux[d], h);
  }
  // Default options; then HRIC kept compressive up to Co 0.95 (as in
  // FluxLimiterKeepsOverCompressiveHricBounded), where the limiter has to act: without it the
  // same run must leave [0, 1].
  VofTransport::Options aggressive;
  aggressive.max_interface_courant = 0.9;
  aggressive.courant_lower = 0.95;
  aggressive.courant_upper = 1.0;
  VofTransport::Options unlimited = aggressive;
  unlimited.flux_limiter = false;
  const char* names[3] = {"default", "aggressive", "aggressive, no limiter"};
  const VofTransport::Options options[3] = {VofTransport::Options{}, aggressive, unlimited};
  for (int c = 0; c < 3; ++c) {
    const RoughResult r = rough_run(grid, flux, options[c], 3, 0.05, 7, sphere);
    std::printf("[ vof      ] rough 3D (%s): alpha in [%.3e, 1 + %.3e], conservation error %.2e, %d sub-steps\n",
                names[c], r.min_alpha, r.max_alpha - 1, r.conservation_error, r.substeps);
    EXPECT_GT(r.substeps, 4);  // the Courant limits forced sub-cycling
    EXPECT_NE(r.divergence_volume, 0.0);
    // Round-off of sums over ~10^4 cells of O(cell volume) terms, relative to the domain volume.
    EXPECT_LT(r.conservation_error, 1e-13);
    if (options[c].flux_limiter) {
      EXPECT_GE(r.min_alpha, -1e-6);
      EXPECT_LE(r.max_alpha, 1 + 1e-6);
    } else {
      EXPECT_TRUE(r.min_alpha < -1e-6 || r.max_alpha > 1 + 1e-6);
    }
  }
}

TEST(VofTransport, BoundedAndConservativeOnRoughSolenoidalFlux2D) {
  // A random stream function at the nodes: a divergence-free but very rough field that crosses
  // the domain boundary. Both forms (with and without alpha div(F)) must stay bounded and
  // conserve water to round-off, the boundary fluxes accounted for.
  const Grid grid = nonuniform_grid_2d();
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> table(100000);
  for (auto& t : table) t = u(gen);
  const auto psi = [&](double x, double z) {
    const long key = std::lround(x * 1e4) * 7919 + std::lround(z * 1e4) * 104729;
    return 1e-2 * table[static_cast<size_t>(key % static_cast<long>(table.size()))];
  };
  const FaceField flux = stream_function_flux(grid, psi);
  for (bool correction : {true, false}) {
    VofTransport::Options opt;
    opt.divergence_correction = correction;
    const RoughResult r = rough_run(grid, flux, opt, 3, 0.2, 8);
    std::printf("[ vof      ] rough 2D (correction %d): alpha in [%.3e, 1 + %.3e], conservation error %.2e, "
                "%d sub-steps\n",
                correction, r.min_alpha, r.max_alpha - 1, r.conservation_error, r.substeps);
    EXPECT_GT(r.substeps, 3);
    EXPECT_GE(r.min_alpha, -1e-6);
    EXPECT_LE(r.max_alpha, 1 + 1e-6);
    EXPECT_LT(r.conservation_error, 1e-13);
  }
}

TEST(VofTransport, FluxLimiterKeepsOverCompressiveHricBounded) {
  // HRIC kept compressive up to Co = 0.95 (Courant blend moved up, sub-steps at Co 0.9): past
  // Co = 0.5 the explicit NVD value 2 xi_C overshoots, so without the limiter alpha must leave
  // [0, 1] by more than round-off; with it, alpha must stay inside and water be conserved.
  const Grid grid = square_grid(50);
  const double vel[3] = {1, 0, 1};
  const FaceField flux = uniform_flux(grid, vel);
  const HostView3 disk = disk_field(grid, 0.3, 0.3, 0.15);
  VofTransport::Options opt;
  opt.max_interface_courant = 0.9;
  opt.courant_lower = 0.95;
  opt.courant_upper = 1.0;
  opt.flux_limiter = false;
  const HostView3 moved = disk_field(grid, 0.5, 0.5, 0.15);
  const RunResult off = run(grid, disk, moved, flux, 0.05, 4, opt);
  print("over-compressive, no limiter", "50^2", off);
  EXPECT_TRUE(off.min_alpha < -1e-6 || off.max_alpha > 1 + 1e-6);
  opt.flux_limiter = true;
  const RunResult on = run(grid, disk, moved, flux, 0.05, 4, opt);
  print("over-compressive, limiter", "50^2", on);
  EXPECT_GE(on.min_alpha, -1e-6);
  EXPECT_LE(on.max_alpha, 1 + 1e-6);
  EXPECT_LT(std::abs(on.relative_mass_error), 1e-12);
}

TEST(VofTransport, RejectsBadInput) {
  const Grid grid = square_grid(8);
  CellField alpha = grid.make_cell_field("test::alpha");
  CellField ff = ones(grid);
  FaceField flux = grid.make_face_field("test::flux");
  VofTransport vof(grid, VofTransport::Options{});
  const auto filler = zero_gradient_filler(grid);
  EXPECT_THROW(vof.advance(alpha, flux, ff, -1.0, filler), std::invalid_argument);
  CellField wrong("test::wrong", 3, 3, 3);
  EXPECT_THROW(vof.advance(wrong, flux, ff, 0.1, filler), std::invalid_argument);
  Kokkos::deep_copy(flux.x, std::nan(""));
  EXPECT_THROW(vof.advance(alpha, flux, ff, 0.1, filler), std::runtime_error);
  VofTransport::Options bad;
  bad.max_interface_courant = 1.5;
  EXPECT_THROW((VofTransport{grid, bad}), std::invalid_argument);
}

// ---- validation: advection of a disk ----------------------------------------------------------

namespace {
VofTransport::Options with_scheme(VofTransport::Scheme scheme) {
  VofTransport::Options o;
  o.scheme = scheme;
  return o;
}

RunResult diagonal_disk(int n, VofTransport::Scheme scheme = VofTransport::Scheme::hric) {
  // Disk of radius 0.15 from (0.25, 0.25) to (0.75, 0.75) at u = w = 1 over t = 0.5.
  const Grid grid = square_grid(n);
  const double vel[3] = {1, 0, 1};
  const FaceField flux = uniform_flux(grid, vel);
  return run(grid, disk_field(grid, 0.25, 0.25, 0.15), disk_field(grid, 0.75, 0.75, 0.15), flux, 0.05, 10,
             with_scheme(scheme));
}

RunResult rotating_disk(int n, VofTransport::Scheme scheme = VofTransport::Scheme::hric) {
  // Solid-body rotation about (0.5, 0.5), omega = 2 pi: one revolution in t = 1.
  const Grid grid = square_grid(n);
  const double omega = 2 * pi;
  const FaceField flux = stream_function_flux(grid, [omega](double x, double z) {
    return -0.5 * omega * ((x - 0.5) * (x - 0.5) + (z - 0.5) * (z - 0.5));
  });
  const HostView3 disk = disk_field(grid, 0.5, 0.75, 0.15);
  return run(grid, disk, disk, flux, 0.02, 50, with_scheme(scheme));
}
}  // namespace

// Thresholds fixed before the runs:
//  - bounds [-1e-6, 1 + 1e-6]: the FCT limiter bounds alpha by construction; 1e-6 is far above
//    round-off and far below anything a flow solver would notice.
//  - relative mass change 1e-10: the update is conservative to round-off (~1e-16 per operation,
//    a few thousand sub-steps); the boundary sees only air.
//  - shape error < 0.1 at 100 x 100: a disk 15 cells in radius keeps ~95 % of its shape if HRIC
//    holds the interface within about two cells (perimeter 0.94 x 2 cells x 1/4 mean error / area
//    0.071 ~ 0.07); and the error must fall with the cell size, as the smeared band is a fixed
//    number of cells wide.
TEST(VofAdvection, DiagonalDisk) {
  const RunResult coarse = diagonal_disk(100);
  print("diagonal disk", "100^2", coarse);
  const RunResult fine = diagonal_disk(200);
  print("diagonal disk", "200^2", fine);
  for (const RunResult* r : {&coarse, &fine}) {
    EXPECT_GE(r->min_alpha, -1e-6);
    EXPECT_LE(r->max_alpha, 1 + 1e-6);
    EXPECT_LT(std::abs(r->relative_mass_error), 1e-10);
    EXPECT_LE(r->max_courant, VofTransport::Options{}.max_interface_courant + 1e-12);
  }
  EXPECT_LT(coarse.shape_error, 0.1);
  EXPECT_LT(fine.shape_error, coarse.shape_error);
}

TEST(VofAdvection, RotatingDisk) {
  const RunResult coarse = rotating_disk(100);
  print("rotating disk", "100^2", coarse);
  const RunResult fine = rotating_disk(200);
  print("rotating disk", "200^2", fine);
  for (const RunResult* r : {&coarse, &fine}) {
    EXPECT_GE(r->min_alpha, -1e-6);
    EXPECT_LE(r->max_alpha, 1 + 1e-6);
    EXPECT_LT(std::abs(r->relative_mass_error), 1e-10);
  }
  EXPECT_LT(coarse.shape_error, 0.1);
  EXPECT_LT(fine.shape_error, coarse.shape_error);
}

// The geometric PLIC face value (kernels/plic.hpp) on the same two disks: bounded and
// conservative like HRIC (the same FCT limiter), and sharper, which is why it exists. The
// comparison is the criterion: no number of its own was promised.
TEST(VofAdvection, PlicIsSharperThanHricOnBothDisks) {
  using Scheme = VofTransport::Scheme;
  const RunResult results[4] = {diagonal_disk(100, Scheme::hric), diagonal_disk(100, Scheme::plic),
                                rotating_disk(100, Scheme::hric), rotating_disk(100, Scheme::plic)};
  print("diagonal disk, HRIC", "100^2", results[0]);
  print("diagonal disk, PLIC", "100^2", results[1]);
  print("rotating disk, HRIC", "100^2", results[2]);
  print("rotating disk, PLIC", "100^2", results[3]);
  for (const RunResult& r : results) {
    EXPECT_GE(r.min_alpha, -1e-6);
    EXPECT_LE(r.max_alpha, 1 + 1e-6);
    EXPECT_LT(std::abs(r.relative_mass_error), 1e-10);
  }
  EXPECT_LT(results[1].shape_error, results[0].shape_error);
  EXPECT_LT(results[3].shape_error, results[2].shape_error);
}

// 3D path (8 neighbours in the node average, three flux directions): a sphere of radius 0.2
// (8 cells) carried diagonally on 40^3. Threshold fixed before the run: 0.3, the 2D bound 0.1
// scaled by the surface-to-volume ratio (3/R in 3D against 2/R in 2D) and by the coarser
// resolution (8 cells per radius against 15): 0.1 x 1.5 x 15/8 ~ 0.28.
TEST(VofAdvection, DiagonalSphere3D) {
  const Grid grid = cube_grid(40);
  const double vel[3] = {1, 1, 1};
  const FaceField flux = uniform_flux(grid, vel);
  const double c0[3] = {0.3, 0.3, 0.3}, c1[3] = {0.6, 0.6, 0.6};
  const RunResult r = run(grid, sphere_field(grid, c0, 0.2), sphere_field(grid, c1, 0.2), flux, 0.05, 6);
  print("diagonal sphere", "40^3", r);
  EXPECT_GE(r.min_alpha, -1e-6);
  EXPECT_LE(r.max_alpha, 1 + 1e-6);
  EXPECT_LT(std::abs(r.relative_mass_error), 1e-10);
  EXPECT_LT(r.shape_error, 0.3);
}


