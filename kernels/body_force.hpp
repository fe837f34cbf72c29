// Fluid loads on a body embedded in the grid (docs/architecture.md section 5): the pressure force
//   F = - sum over the cut cells of p S,     S = integral of n dA (n out of the body),
// and its moment about a point c, M = sum (x_S - c) x (-p S), in grid axes. The pressure is the
// cut cell's own (cell-centred, first order on the surface).
//
// The viscous force is the wall shear mu du_t / d over |S|, with du_t the tangential velocity of
// the fluid relative to the wall and d its distance from the wall (viscous_loads below). At impact
// the loads are pressure-dominated, and at the paper's spacings (first-cell y+ of order 1000) this
// laminar estimate does not resolve a boundary layer: it is reported apart, so that one can see
// how small it is, and added to the total.
#pragma once

#include "kernels/grid_metric.hpp"
#include "kernels/reductions.hpp"
#include "kernels/types.hpp"

namespace plunge::kernels {

struct BodyLoads {
  Real force[3] = {0, 0, 0};   // N (N/m in 2D once divided by the span)
  Real moment[3] = {0, 0, 0};  // N m, about the given point
};

// Adds force f acting at arm r (from the moment's point) to the six sums (force, moment).
KOKKOS_INLINE_FUNCTION void add_load(const Real f[3], const Real r[3], Sums<6>& acc) {
  acc[0] += f[0];
  acc[1] += f[1];
  acc[2] += f[2];
  acc[3] += r[1] * f[2] - r[2] * f[1];
  acc[4] += r[2] * f[0] - r[0] * f[2];
  acc[5] += r[0] * f[1] - r[1] * f[0];
}

inline BodyLoads to_loads(const Sums<6>& sums) {
  BodyLoads out;
  for (int a = 0; a < 3; ++a) {
    out.force[a] = sums[a];
    out.moment[a] = sums[3 + a];
  }
  return out;
}

inline BodyLoads pressure_loads(int count, const IndexList3& cells, const VectorList& area_vector,
                                const VectorList& centroid, const CellField& p, const Real about[3]) {
  if (count == 0) return {};
  const Real cx = about[0], cy = about[1], cz = about[2];
  Sums<6> sums;
  Kokkos::parallel_reduce(
      "body::pressure_loads", Kokkos::RangePolicy<ExecSpace>(0, count),
      KOKKOS_LAMBDA(int n, Sums<6>& acc) {
        const Real pn = p(cells(n, 0), cells(n, 1), cells(n, 2));
        const Real f[3] = {-pn * area_vector(n, 0), -pn * area_vector(n, 1), -pn * area_vector(n, 2)};
        const Real r[3] = {centroid(n, 0) - cx, centroid(n, 1) - cy, centroid(n, 2) - cz};
        add_load(f, r, acc);
      },
      Kokkos::Sum<Sums<6>>(sums));
  return to_loads(sums);
}

// Fluid velocity at the centre of cell (i, j, k): the mean of its two faces per axis.
KOKKOS_INLINE_FUNCTION void cell_centre_velocity(const FaceField& u, int i, int j, int k, int is_2d, Real out[3]) {
  out[0] = 0.5 * (u.x(i, j, k) + u.x(i + 1, j, k));
  out[1] = is_2d ? Real(0) : 0.5 * (u.y(i, j, k) + u.y(i, j + 1, k));
  out[2] = 0.5 * (u.z(i, j, k) + u.z(i, j, k + 1));
}

// The fluid's velocity in cell (i, j, k) from its open faces: per axis the aperture-weighted
// mean of its two faces (a closed face holds the body's velocity, not the fluid's); with both
// faces closed, their mean. Without apertures, cell_centre_velocity.
KOKKOS_INLINE_FUNCTION void open_cell_velocity(const FaceField& u, const FaceField& aperture, int i, int j, int k,
                                               int is_2d, Real out[3]) {
  cell_centre_velocity(u, i, j, k, is_2d, out);
  if (!aperture.x.data()) return;
  for (int a = 0; a < 3; ++a) {
    if (is_2d && a == 1) continue;
    const int ai = (a == 0), aj = (a == 1), ak = (a == 2);
    const Real lo = aperture[a](i, j, k), hi = aperture[a](i + ai, j + aj, k + ak);
    if (lo + hi > 0) out[a] = (lo * u[a](i, j, k) + hi * u[a](i + ai, j + aj, k + ak)) / (lo + hi);
  }
}

// The velocity of cell idx relative to the wall at xs (moving as the frame), less its part along
// the unit normal n.
KOKKOS_INLINE_FUNCTION void tangential_velocity(const FaceField& u, const FaceField& aperture, const int idx[3],
                                                const Real xs[3], const Real n[3], const Frame& fr, int is_2d,
                                                Real du_t[3]) {
  Real uc[3];
  open_cell_velocity(u, aperture, idx[0], idx[1], idx[2], is_2d, uc);
  Real du[3], dn = 0;
  for (int a = 0; a < 3; ++a) {
    du[a] = uc[a] - fr.velocity_at(xs, a);
    dn += du[a] * n[a];
  }
  for (int a = 0; a < 3; ++a) du_t[a] = du[a] - dn * n[a];
}

// Viscous force and moment of the wall shear tau = mu du_t / d on each piece of the embedded
// surface (S, its centroid x_S, its cut cell). The fluid sample is the cut cell's centre when it
// lies at least a quarter of the cell width out of the wall along n = S / |S|; otherwise (a cell
// mostly solid, whose face velocities are mostly the body's) the neighbour across the cell face
// that n points through most. du_t is the sample's velocity relative to the wall (the body is
// fixed in the grid, so its velocity at x_S is the frame's) less its normal part, d the sample's
// distance from the wall along n, and mu the sample's mixture viscosity. First order in d.
// The fluid sample of a surface piece n for its wall shear (viscous_loads, and the k-omega
// model's wall function, kernels/wall_function.hpp): the cell `idx`, its distance d from the
// wall along n, and its velocity relative to the wall less the normal part, du_t. False where the
// piece has no area or no sample lies out of the wall.
struct WallSample {
  int idx[3];
  Real d;
  Real du_t[3];
  Real normal[3];  // n = S / |S|, out of the body
  Real area;       // |S|
};
KOKKOS_INLINE_FUNCTION bool wall_sample(const GridMetric& g, const IndexList3& cells, const VectorList& area_vector,
                                        const VectorList& centroid, const FaceField& u, const Frame& fr, int is_2d,
                                        int n, WallSample& w, const FaceField& aperture = FaceField()) {
  const Real s[3] = {area_vector(n, 0), area_vector(n, 1), area_vector(n, 2)};
  w.area = kmath::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  if (!(w.area > 0)) return false;
  for (int a = 0; a < 3; ++a) w.normal[a] = s[a] / w.area;
  const Real* nn = w.normal;
  const Real xs[3] = {centroid(n, 0), centroid(n, 1), centroid(n, 2)};
  int* idx = w.idx;
  for (int a = 0; a < 3; ++a) idx[a] = cells(n, a);
  Real d = 0, hmin = 1e300;
  for (int a = 0; a < 3; ++a) {
    if (is_2d && a == 1) continue;
    d += (g.centre[a](idx[a]) - xs[a]) * nn[a];
    hmin = kmath::fmin(hmin, g.width[a](idx[a]));
  }
  if (d < Real(0.25) * hmin) {
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (kmath::abs(nn[a]) > kmath::abs(nn[axis])) axis = a;
    idx[axis] += nn[axis] > 0 ? 1 : -1;
    d = 0;
    for (int a = 0; a < 3; ++a)
      if (!(is_2d && a == 1)) d += (g.centre[a](idx[a]) - xs[a]) * nn[a];
  }
  if (!(d > 0)) return false;
  w.d = d;
  tangential_velocity(u, aperture, idx, xs, nn, fr, is_2d, w.du_t);
  return true;
}

// `wall_viscosity`, when given, replaces mu at each piece's sample: the k-omega model's wall
// function, mu_w = rho u*^2 d / |du_t|, so that the wall shear is rho u*^2; its samples' velocity
// is then their open faces' (the apertures given, kernels/wall_function.hpp).
inline BodyLoads viscous_loads(const GridMetric& metric, int count, const IndexList3& cells,
                               const VectorList& area_vector, const VectorList& centroid, const FaceField& u,
                               const CellField& mu, const Frame& frame, int is_2d, const Real about[3],
                               const View1& wall_viscosity = View1(), const FaceField& aperture = FaceField()) {
  if (count == 0) return {};
  const GridMetric g = metric;
  const Frame fr = frame;
  const Real cx = about[0], cy = about[1], cz = about[2];
  const bool given = wall_viscosity.data() != nullptr;
  Sums<6> sums;
  Kokkos::parallel_reduce(
      "body::viscous_loads", Kokkos::RangePolicy<ExecSpace>(0, count),
      KOKKOS_LAMBDA(int n, Sums<6>& acc) {
        WallSample w;
        if (!wall_sample(g, cells, area_vector, centroid, u, fr, is_2d, n, w, aperture)) return;
        const Real mu_w = given ? wall_viscosity(n) : mu(w.idx[0], w.idx[1], w.idx[2]);
        const Real k_wall = mu_w * w.area / w.d;
        // The fluid drags the wall along its relative tangential motion.
        const Real f[3] = {k_wall * w.du_t[0], k_wall * w.du_t[1], k_wall * w.du_t[2]};
        const Real r[3] = {centroid(n, 0) - cx, centroid(n, 1) - cy, centroid(n, 2) - cz};
        add_load(f, r, acc);
      },
      Kokkos::Sum<Sums<6>>(sums));
  return to_loads(sums);
}

// Pressure of the cut cell of each probe (a surface entry picked once at start): one kernel for
// all probes, into `values`.
inline void probe_pressures(const Kokkos::View<int*, MemSpace>& entries, const IndexList3& cells, const CellField& p,
                            const Kokkos::View<Real*, MemSpace>& values) {
  Kokkos::parallel_for(
      "body::probe_pressures", Kokkos::RangePolicy<ExecSpace>(0, entries.extent(0)), KOKKOS_LAMBDA(int m) {
        const int n = entries(m);
        values(m) = p(cells(n, 0), cells(n, 1), cells(n, 2));
      });
}

}  // namespace plunge::kernels
