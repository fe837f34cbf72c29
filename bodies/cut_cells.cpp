// The cut-cell driver (cut_cells.hpp): the loops over faces, cells and the embedded surface that
// call the point functions, once at start.
#include "bodies/cut_cells.hpp"

#include "bodies/stl_surface.hpp"
#include "kernels/boundary_fill.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace plunge::bodies {

// A named namespace, not an anonymous one: nvcc's extended lambdas need an enclosing function with
// external linkage (kokkos/kokkos#1547: lambdas in an anonymous namespace fail on CUDA).
namespace cut_cells_detail {

const char* const axis_name[3] = {"x", "y", "z"};

IndexBox cells_with_ghosts(const GridMetric& g) {
  IndexBox b;
  for (int d = 0; d < 3; ++d) b.end[d] = g.n[d] + 2 * g.ng;
  return b;
}

IndexBox faces_with_ghosts(const GridMetric& g, int d) {
  IndexBox b = cells_with_ghosts(g);
  b.end[d] += 1;
  return b;
}

IndexBox interior_cells(const GridMetric& g) {
  IndexBox b;
  for (int d = 0; d < 3; ++d) {
    b.begin[d] = g.ng;
    b.end[d] = g.ng + g.n[d];
  }
  return b;
}

std::string extents(const View3& v) {
  return "(" + std::to_string(v.extent(0)) + ", " + std::to_string(v.extent(1)) + ", " + std::to_string(v.extent(2)) +
         ")";
}

void check_arguments(const GridMetric& g, const CellField& fluid_fraction, const FaceField& aperture,
                     const CutCellOptions& opt) {
  const int np[3] = {g.n[0] + 2 * g.ng, g.n[1] + 2 * g.ng, g.n[2] + 2 * g.ng};
  for (int d = 0; d < 3; ++d)
    if (static_cast<int>(fluid_fraction.extent(d)) != np[d])
      throw std::invalid_argument("compute_cut_cells: fluid_fraction has extents " + extents(fluid_fraction) +
                                  ", expected the padded cell extents (" + std::to_string(np[0]) + ", " +
                                  std::to_string(np[1]) + ", " + std::to_string(np[2]) + ")");
  for (int d = 0; d < 3; ++d)
    for (int e = 0; e < 3; ++e)
      if (static_cast<int>(aperture[d].extent(e)) != np[e] + (e == d))
        throw std::invalid_argument(std::string("compute_cut_cells: aperture.") + axis_name[d] + " has extents " +
                                    extents(aperture[d]) + ", expected a padded face field (one longer along " +
                                    axis_name[d] + ")");
  if (opt.subdivisions < 1 || opt.subdivisions > kMaxSubdivisions)
    throw std::invalid_argument("compute_cut_cells: subdivisions = " + std::to_string(opt.subdivisions) +
                                " is outside [1, " + std::to_string(kMaxSubdivisions) + "]");
  if (!(opt.small_cell_threshold >= 0 && opt.small_cell_threshold < 1))
    throw std::invalid_argument("compute_cut_cells: small_cell_threshold = " +
                                std::to_string(opt.small_cell_threshold) + " is outside [0, 1)");
}

// phi at the grid's nodes (the lattice points at cell corners), once per node: the cell and face
// kernels test their corners from it, so an uncut cell costs one evaluation instead of twenty.
template <class Sampler>
View3 node_values(const Sampler& sampler, const GridMetric& metric) {
  const Sampler f = sampler;
  const int s = f.lattice.s;
  IndexBox nodes;
  for (int d = 0; d < 3; ++d) nodes.end[d] = metric.n[d] + 2 * metric.ng + 1;
  View3 phi("bodies::node_phi", nodes.end[0], nodes.end[1], nodes.end[2]);
  Kokkos::parallel_for(
      "bodies::node_phi", policy(nodes), KOKKOS_LAMBDA(int i, int j, int k) { phi(i, j, k) = f(s * i, s * j, s * k); });
  return phi;
}

template <class Sampler>
void fill_apertures(const Sampler& sampler, const GridMetric& metric, const View3& node_phi, const FaceField& aperture) {
  for (int d = 0; d < 3; ++d) {
    const Sampler f = sampler;
    const View3 a = aperture[d];
    const int axis = d;
    Kokkos::parallel_for(
        "bodies::face_aperture", policy(faces_with_ghosts(metric, d)), KOKKOS_LAMBDA(int i, int j, int k) {
          int a1, a2;
          cut::face_axes(axis, a1, a2);
          Real corners[4];
          for (int c = 0; c < 4; ++c) {
            int n[3] = {i, j, k};
            n[a1] += c & 1;
            n[a2] += c >> 1;
            corners[c] = node_phi(n[0], n[1], n[2]);
          }
          a(i, j, k) = face_aperture(f, corners, axis, i, j, k);
        });
  }
}

// Whether every face of cell (i, j, k) is closed: fluid enclosed there cannot exchange anything
// with the flow, and counts as solid.
KOKKOS_INLINE_FUNCTION bool all_faces_closed(const FaceField& a, int i, int j, int k) {
  return a.x(i, j, k) == 0 && a.x(i + 1, j, k) == 0 && a.y(i, j, k) == 0 && a.y(i, j + 1, k) == 0 &&
         a.z(i, j, k) == 0 && a.z(i, j, k + 1) == 0;
}

template <class Sampler>
void fill_fractions(const Sampler& sampler, const GridMetric& metric, const View3& node_phi,
                    const CellField& fluid_fraction, const FaceField& aperture, const IntView3& has_surface) {
  const Sampler f = sampler;
  const FaceField apertures = aperture;  // captured by value
  const IndexBox inner = interior_cells(metric);
  const int lo0 = inner.begin[0], lo1 = inner.begin[1], lo2 = inner.begin[2];
  const int hi0 = inner.end[0], hi1 = inner.end[1], hi2 = inner.end[2];
  Kokkos::parallel_for(
      "bodies::fluid_fraction", policy(cells_with_ghosts(metric)), KOKKOS_LAMBDA(int i, int j, int k) {
        Real corners[8];
        for (int c = 0; c < 8; ++c) corners[c] = node_phi(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2));
        bool surface = false;
        Real v = cell_fluid_fraction(f, corners, i, j, k, surface);
        // Fluid enclosed inside the cell with every face closed cannot exchange anything with the
        // flow: count it as solid (its surface encloses it, so its area vector is zero anyway).
        if (v > 0 && all_faces_closed(apertures, i, j, k)) {
          v = 0;
          surface = false;
        }
        fluid_fraction(i, j, k) = kmath::fmin(kmath::fmax(v, Real(0)), Real(1));
        const bool inside = i >= lo0 && i < hi0 && j >= lo1 && j < hi1 && k >= lo2 && k < hi2;
        has_surface(i, j, k) = (surface && inside) ? 1 : 0;
      });
}

// The number of fluid parts of every padded cell (0 solid, 1 whole, > 1 divided: cut_cells.hpp).
// Returns how many cells are divided, ghosts included.
template <class Sampler>
long count_fluid_parts(const Sampler& sampler, const GridMetric& metric, const View3& node_phi, const IntView3& parts) {
  const Sampler f = sampler;
  const GridMetric g = metric;
  long divided = 0;
  Kokkos::parallel_reduce(
      "bodies::fluid_parts", policy(cells_with_ghosts(metric)),
      KOKKOS_LAMBDA(int i, int j, int k, long& acc) {
        Real corners[8];
        for (int c = 0; c < 8; ++c) corners[c] = node_phi(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2));
        const Real w0 = g.width[0](i), w1 = g.width[1](j), w2 = g.width[2](k);
        bool fluid_side = false;
        if (cut::uniform(corners, 8, kmath::sqrt(w0 * w0 + w1 * w1 + w2 * w2), fluid_side)) {
          parts(i, j, k) = fluid_side ? 1 : 0;
          return;
        }
        FluidParts p;
        label_fluid_parts(f, i, j, k, p);
        parts(i, j, k) = p.parts;
        acc += p.parts > 1 ? 1 : 0;
      },
      divided);
  return divided;
}

// The faces next to divided cells keep only the openings both sides keep.
template <class Sampler>
void keep_parts_apertures(const Sampler& sampler, const GridMetric& metric, const IntView3& parts,
                          const FaceField& aperture) {
  for (int d = 0; d < 3; ++d) {
    const Sampler f = sampler;
    const View3 a = aperture[d];
    const int axis = d;
    const int np = metric.n[d] + 2 * metric.ng;
    Kokkos::parallel_for(
        "bodies::kept_apertures", policy(faces_with_ghosts(metric, d)), KOKKOS_LAMBDA(int i, int j, int k) {
          const int idx[3] = {i, j, k};
          const bool lo_divided = idx[axis] > 0 && parts(i - (axis == 0), j - (axis == 1), k - (axis == 2)) > 1;
          const bool hi_divided = idx[axis] < np && parts(i, j, k) > 1;
          if (!lo_divided && !hi_divided) return;
          FluidParts lo, hi;
          if (lo_divided) label_fluid_parts(f, i - (axis == 0), j - (axis == 1), k - (axis == 2), lo);
          if (hi_divided) label_fluid_parts(f, i, j, k, hi);
          a(i, j, k) = kept_face_aperture(f, axis, i, j, k, lo_divided ? &lo : nullptr, hi_divided ? &hi : nullptr);
        });
  }
}

// A divided cell's fraction is its kept part's; it and its neighbours hold a surface where their
// kept parts meet the body or a closed opening. Then the rule of fill_fractions for pockets.
// Returns the fluid volume that the interior divided cells gave up [m^3].
template <class Sampler>
double keep_parts_fractions(const Sampler& sampler, const GridMetric& metric, const IntView3& parts,
                            const CellField& fluid_fraction, const FaceField& aperture, const IntView3& has_surface) {
  const Sampler f = sampler;
  const GridMetric g = metric;
  const FaceField apertures = aperture;  // captured by value
  const IndexBox inner = interior_cells(metric);
  const int lo0 = inner.begin[0], lo1 = inner.begin[1], lo2 = inner.begin[2];
  const int hi0 = inner.end[0], hi1 = inner.end[1], hi2 = inner.end[2];
  double dropped = 0;
  Kokkos::parallel_reduce(
      "bodies::kept_fractions", policy(cells_with_ghosts(metric)), KOKKOS_LAMBDA(int i, int j, int k, double& acc) {
        if (!next_to_divided(parts, i, j, k)) return;
        const bool inside = i >= lo0 && i < hi0 && j >= lo1 && j < hi1 && k >= lo2 && k < hi2;
        FluidParts own, scratch;
        Real v = fluid_fraction(i, j, k);
        if (parts(i, j, k) > 1) {
          label_fluid_parts(f, i, j, k, own);
          const Real whole = v;
          v = own.kept_fraction;
          if (inside) acc += (whole - v) * g.volume(i, j, k);
        }
        bool surface = kept_cell_surface(f, parts, i, j, k, own, scratch).area > 0;
        if (v > 0 && all_faces_closed(apertures, i, j, k)) {
          v = 0;
          surface = false;
        }
        fluid_fraction(i, j, k) = kmath::fmin(kmath::fmax(v, Real(0)), Real(1));
        has_surface(i, j, k) = (surface && inside) ? 1 : 0;
      },
      dropped);
  return dropped;
}

// Compacts the flagged interior cells into the surface list, in lexicographic (i, j, k) order.
EmbeddedSurface compact_surface(const GridMetric& metric, const IntView3& has_surface, const IntView3& index) {
  const int n1 = metric.n[1], n2 = metric.n[2], ng = metric.ng;
  const long total = static_cast<long>(metric.n[0]) * n1 * n2;
  using LongRange = Kokkos::RangePolicy<ExecSpace, Kokkos::IndexType<long>>;
  int count = 0;
  Kokkos::parallel_reduce(
      "bodies::surface_count", LongRange(0, total),
      KOKKOS_LAMBDA(long m, int& acc) {
        const int i = ng + static_cast<int>(m / (static_cast<long>(n1) * n2));
        const int j = ng + static_cast<int>((m / n2) % n1), k = ng + static_cast<int>(m % n2);
        acc += has_surface(i, j, k);
      },
      count);
  EmbeddedSurface s;
  s.size = count;
  s.cell = IndexList3("bodies::surface_cell", count);
  s.area_vector = VectorList("bodies::surface_area_vector", count);
  s.area = View1("bodies::surface_area", count);
  s.centroid = VectorList("bodies::surface_centroid", count);
  s.merge_target = IndexList3("bodies::surface_merge_target", count);
  Kokkos::deep_copy(index, -1);
  const IndexList3 cell = s.cell;
  Kokkos::parallel_scan(
      "bodies::surface_compact", LongRange(0, total), KOKKOS_LAMBDA(long m, int& update, bool final) {
        const int i = ng + static_cast<int>(m / (static_cast<long>(n1) * n2));
        const int j = ng + static_cast<int>((m / n2) % n1), k = ng + static_cast<int>(m % n2);
        const int flag = has_surface(i, j, k);
        if (final && flag) {
          index(i, j, k) = update;
          cell(update, 0) = i;
          cell(update, 1) = j;
          cell(update, 2) = k;
        }
        update += flag;
      });
  return s;
}

// parts: empty when no cell is divided.
template <class Sampler>
void fill_surface(const Sampler& sampler, const EmbeddedSurface& s, const IntView3& parts) {
  const Sampler f = sampler;
  const IndexList3 cell = s.cell;
  const VectorList av = s.area_vector, ce = s.centroid;
  const View1 ar = s.area;
  const bool any_divided = parts.data() != nullptr;
  Kokkos::parallel_for(
      "bodies::embedded_surface", Kokkos::RangePolicy<ExecSpace>(0, s.size), KOKKOS_LAMBDA(int m) {
        const int i = cell(m, 0), j = cell(m, 1), k = cell(m, 2);
        CellSurface c;
        if (any_divided && next_to_divided(parts, i, j, k)) {
          FluidParts own, scratch;
          c = kept_cell_surface(f, parts, i, j, k, own, scratch);
        } else {
          c = cell_surface(f, i, j, k);
        }
        for (int e = 0; e < 3; ++e) {
          av(m, e) = c.area_vector[e];
          ce(m, e) = c.centroid[e];
        }
        ar(m) = c.area;
      });
}

// A small cell's merge partner: of its 26 neighbours with a fluid fraction at or above the
// threshold, the one most nearly along the body's outward normal (into the fluid); if none
// qualifies, the neighbour with the largest fluid fraction.
void fill_merge_targets(const GridMetric& metric, const CellField& fluid_fraction, const EmbeddedSurface& s,
                        Real threshold) {
  const GridMetric g = metric;
  const IndexList3 cell = s.cell, target = s.merge_target;
  const VectorList av = s.area_vector;
  const int np0 = g.n[0] + 2 * g.ng, np1 = g.n[1] + 2 * g.ng, np2 = g.n[2] + 2 * g.ng;
  Kokkos::parallel_for(
      "bodies::merge_targets", Kokkos::RangePolicy<ExecSpace>(0, s.size), KOKKOS_LAMBDA(int m) {
        const int i = cell(m, 0), j = cell(m, 1), k = cell(m, 2);
        int best[3] = {i, j, k};
        const Real f = fluid_fraction(i, j, k);
        if (f > 0 && f < threshold) {
          const Real sx = av(m, 0), sy = av(m, 1), sz = av(m, 2);
          const Real smag = kmath::sqrt(sx * sx + sy * sy + sz * sz);
          Real best_score = -3, best_f = -1;
          int fallback[3] = {i, j, k};
          for (int di = -1; di <= 1; ++di)
            for (int dj = -1; dj <= 1; ++dj)
              for (int dk = -1; dk <= 1; ++dk) {
                const int a = i + di, b = j + dj, c = k + dk;
                if ((di == 0 && dj == 0 && dk == 0) || a < 0 || b < 0 || c < 0 || a >= np0 || b >= np1 || c >= np2)
                  continue;
                const Real fn = fluid_fraction(a, b, c);
                if (fn > best_f) {
                  best_f = fn;
                  fallback[0] = a;
                  fallback[1] = b;
                  fallback[2] = c;
                }
                if (fn < threshold) continue;
                const Real dx = g.centre[0](a) - g.centre[0](i), dy = g.centre[1](b) - g.centre[1](j);
                const Real dz = g.centre[2](c) - g.centre[2](k);
                const Real dmag = kmath::sqrt(dx * dx + dy * dy + dz * dz);
                const Real score = smag > 0 ? (sx * dx + sy * dy + sz * dz) / (smag * dmag) : -dmag;
                if (score > best_score) {
                  best_score = score;
                  best[0] = a;
                  best[1] = b;
                  best[2] = c;
                }
              }
          if (best_score == -3)
            for (int e = 0; e < 3; ++e) best[e] = fallback[e];
        }
        for (int e = 0; e < 3; ++e) target(m, e) = best[e];
      });
}

// The fluid centroid of each padded cell with 0 < f < 1 (the sum of its Kuhn tetrahedra's fluid
// moments over their fluid volume), the centre of the others; and the open part's centroid of
// each face with 0 < aperture < 1 (its sub-faces' triangles), the centre of the others.
template <class Sampler>
void fill_centroids(const Sampler& sampler, const GridMetric& metric, const CellField& fluid_fraction,
                    const FaceField& aperture, const kernels::CutCentroids& out) {
  const Sampler f = sampler;
  const GridMetric g = metric;
  const kernels::CutCentroids c = out;
  Kokkos::parallel_for(
      "bodies::cell_centroids", policy(cells_with_ghosts(metric)), KOKKOS_LAMBDA(int i, int j, int k) {
        const int idx[3] = {i, j, k};
        Real centroid[3];
        for (int b = 0; b < 3; ++b) centroid[b] = g.centre[b](idx[b]);
        const Real ff = fluid_fraction(i, j, k);
        if (ff > 0 && ff < 1) {
          const int s = f.lattice.s;
          Real volume = 0, moment[3] = {0, 0, 0};
          for_each_kuhn_tet(f, i, j, k, [&](int a, int b, int cc, const int* v, const Real* p) {
            Real x[4][3];
            for (int m = 0; m < 4; ++m) {
              x[m][0] = f.lattice.coord(0, s * i + a + (v[m] & 1));
              x[m][1] = f.lattice.coord(1, s * j + b + ((v[m] >> 1) & 1));
              x[m][2] = f.lattice.coord(2, s * k + cc + (v[m] >> 2));
            }
            cut::add_tet_side_moment(x, p, true, volume, moment);
          });
          if (volume > 0)
            for (int b = 0; b < 3; ++b) centroid[b] = moment[b] / volume;
        }
        for (int b = 0; b < 3; ++b) c.cell[b](i, j, k) = centroid[b];
      });
  for (int d = 0; d < 3; ++d) {
    const int axis = d;
    int a1, a2;
    cut::face_axes(axis, a1, a2);
    const View3 open = aperture[d], out1 = out.face[d][a1], out2 = out.face[d][a2];
    Kokkos::parallel_for(
        "bodies::face_centroids", policy(faces_with_ghosts(metric, d)), KOKKOS_LAMBDA(int i, int j, int k) {
          const int idx[3] = {i, j, k};
          Real centroid[2] = {g.centre[a1](idx[a1]), g.centre[a2](idx[a2])};
          const Real ap = open(i, j, k);
          if (ap > 0 && ap < 1) {
            const int s = f.lattice.s;
            int lat[3] = {s * i, s * j, s * k};
            const int b1 = lat[a1], b2 = lat[a2];
            Real area = 0, moment[2] = {0, 0};
            for (int u = 0; u < s; ++u)
              for (int v = 0; v < s; ++v) {
                Real phi[4], x[4][2];  // (0,0), (1,0), (0,1), (1,1) in (a1, a2)
                for (int m = 0; m < 4; ++m) {
                  lat[a1] = b1 + u + (m & 1);
                  lat[a2] = b2 + v + (m >> 1);
                  phi[m] = f(lat[0], lat[1], lat[2]);
                  x[m][0] = f.lattice.coord(a1, lat[a1]);
                  x[m][1] = f.lattice.coord(a2, lat[a2]);
                }
                const Real t1[3][2] = {{x[0][0], x[0][1]}, {x[1][0], x[1][1]}, {x[3][0], x[3][1]}};
                const Real p1[3] = {phi[0], phi[1], phi[3]};
                const Real t2[3][2] = {{x[0][0], x[0][1]}, {x[2][0], x[2][1]}, {x[3][0], x[3][1]}};
                const Real p2[3] = {phi[0], phi[2], phi[3]};
                cut::add_triangle_fluid_moment(t1, p1, area, moment);
                cut::add_triangle_fluid_moment(t2, p2, area, moment);
              }
            if (area > 0) centroid[0] = moment[0] / area, centroid[1] = moment[1] / area;
          }
          out1(i, j, k) = centroid[0];
          out2(i, j, k) = centroid[1];
        });
  }
}

template <class Sampler>
CutCellGeometry compute(const GridMetric& metric, const Sampler& sampler, const CellField& fluid_fraction,
                        const FaceField& aperture, const CutCellOptions& opt) {
  ProfilingRegion region("bodies::cut_cells");
  check_arguments(metric, fluid_fraction, aperture, opt);
  const int np[3] = {metric.n[0] + 2 * metric.ng, metric.n[1] + 2 * metric.ng, metric.n[2] + 2 * metric.ng};
  CutCellGeometry geo;
  geo.small_cell_threshold = opt.small_cell_threshold;
  geo.subdivisions = sampler.lattice.s;

  IntView3 parts;  // allocated only when some cell is divided
  {
    const View3 node_phi = node_values(sampler, metric);
    fill_apertures(sampler, metric, node_phi, aperture);
    IntView3 has_surface("bodies::has_surface", np[0], np[1], np[2]);
    fill_fractions(sampler, metric, node_phi, fluid_fraction, aperture, has_surface);
    IntView3 counted("bodies::fluid_parts", np[0], np[1], np[2]);
    if (count_fluid_parts(sampler, metric, node_phi, counted) > 0) {
      parts = counted;
      keep_parts_apertures(sampler, metric, parts, aperture);
      geo.dropped_volume = keep_parts_fractions(sampler, metric, parts, fluid_fraction, aperture, has_surface);
    }
    geo.surface_index = IntView3("bodies::surface_index", np[0], np[1], np[2]);
    geo.surface = compact_surface(metric, has_surface, geo.surface_index);
  }
  fill_surface(sampler, geo.surface, parts);
  if (opt.centroids) {
    for (int b = 0; b < 3; ++b) {
      geo.centroids.cell.v[b] = CellField("bodies::fluid_centroid", np[0], np[1], np[2]);
      for (int a = 0; a < 3; ++a)
        if (a != b)
          geo.centroids.face[a][b] = View3("bodies::face_centroid", np[0] + (a == 0), np[1] + (a == 1), np[2] + (a == 2));
    }
    fill_centroids(sampler, metric, fluid_fraction, aperture, geo.centroids);
  }
  const Real threshold = opt.small_cell_threshold;
  fill_merge_targets(metric, fluid_fraction, geo.surface, threshold);

  // The floored fraction for the explicit VOF update (docs/bodies.md): solid stays solid.
  geo.vof_fraction = CellField("bodies::vof_fraction", np[0], np[1], np[2]);
  const CellField vf = geo.vof_fraction;
  Kokkos::parallel_for(
      "bodies::vof_fraction", policy(cells_with_ghosts(metric)), KOKKOS_LAMBDA(int i, int j, int k) {
        const Real f = fluid_fraction(i, j, k);
        vf(i, j, k) = f > 0 ? kmath::fmax(f, threshold) : Real(0);
      });

  const GridMetric g = metric;
  Real volume = 0;
  Kokkos::parallel_reduce(
      "bodies::body_volume", policy(interior_cells(metric)),
      KOKKOS_LAMBDA(int i, int j, int k, Real& acc) { acc += (1 - fluid_fraction(i, j, k)) * g.volume(i, j, k); },
      volume);
  geo.body_volume = volume;
  long counts[3] = {0, 0, 0};
  Kokkos::parallel_reduce(
      "bodies::cut_count", policy(interior_cells(metric)),
      KOKKOS_LAMBDA(int i, int j, int k, long& acc) {
        const Real f = fluid_fraction(i, j, k);
        acc += (f > 0 && f < 1) ? 1 : 0;
      },
      counts[0]);
  Kokkos::parallel_reduce(
      "bodies::small_count", policy(interior_cells(metric)),
      KOKKOS_LAMBDA(int i, int j, int k, long& acc) {
        const Real f = fluid_fraction(i, j, k);
        acc += (f > 0 && f < threshold) ? 1 : 0;
      },
      counts[1]);
  Kokkos::parallel_reduce(
      "bodies::solid_count", policy(interior_cells(metric)),
      KOKKOS_LAMBDA(int i, int j, int k, long& acc) { acc += fluid_fraction(i, j, k) == 0 ? 1 : 0; }, counts[2]);
  if (parts.data()) {
    const IntView3 pc = parts;
    Kokkos::parallel_reduce(
        "bodies::divided_count", policy(interior_cells(metric)),
        KOKKOS_LAMBDA(int i, int j, int k, long& acc) { acc += pc(i, j, k) > 1 ? 1 : 0; }, geo.divided_cells);
  }
  geo.cut_cells = counts[0];
  geo.small_cells = counts[1];
  geo.solid_cells = counts[2];

  auto area = Kokkos::create_mirror_view_and_copy(HostSpace(), geo.surface.area);
  auto av = Kokkos::create_mirror_view_and_copy(HostSpace(), geo.surface.area_vector);
  for (int m = 0; m < geo.surface.size; ++m) {
    geo.surface_area += area(m);
    for (int e = 0; e < 3; ++e) geo.total_area_vector[e] += av(m, e);
  }
  return geo;
}

// Max |f(r) - f(wrapped r)| over the box, r's index along `axis` wrapped onto the n cells
// (or n + 1 faces) from `first`.
double largest_wrap_difference(const View3& f, const IndexBox& box, int axis, int first, int n) {
  double m = 0;
  Kokkos::parallel_reduce(
      "bodies::periodic_mismatch", policy(box),
      KOKKOS_LAMBDA(int i, int j, int k, double& acc) {
        int idx[3] = {i, j, k};
        idx[axis] = first + kernels::periodic_index(idx[axis] - first, n);
        const double d = kmath::abs(f(i, j, k) - f(idx[0], idx[1], idx[2]));
        acc = d > acc ? d : acc;
      },
      Kokkos::Max<double>(m));
  return m;
}

}  // namespace cut_cells_detail

using cut_cells_detail::check_arguments;
using cut_cells_detail::compute;
using cut_cells_detail::extents;

CutCellGeometry compute_cut_cells(const GridMetric& metric, const BodyShape& shape, const CellField& fluid_fraction,
                                  const FaceField& aperture, const CutCellOptions& options) {
  check_arguments(metric, fluid_fraction, aperture, options);
  if (shape.primitive_count < 1) throw std::invalid_argument("compute_cut_cells: the shape has no primitives");
  ShapeSampler sampler;
  sampler.shape = shape;
  sampler.lattice.g = metric;
  sampler.lattice.s = options.subdivisions;
  return compute(metric, sampler, fluid_fraction, aperture, options);
}

CutCellGeometry compute_cut_cells(const GridMetric& metric, const LatticeSampler& sampler,
                                  const CellField& fluid_fraction, const FaceField& aperture,
                                  const CutCellOptions& options) {
  check_arguments(metric, fluid_fraction, aperture, options);
  const int s = sampler.lattice.s;
  if (s != options.subdivisions)
    throw std::invalid_argument("compute_cut_cells: the lattice has " + std::to_string(s) +
                                " subdivisions, the options " + std::to_string(options.subdivisions));
  for (int d = 0; d < 3; ++d)
    if (static_cast<int>(sampler.phi.extent(d)) != s * (metric.n[d] + 2 * metric.ng) + 1)
      throw std::invalid_argument("compute_cut_cells: the lattice's phi has extents " + extents(sampler.phi) +
                                  ", expected s (n + 2 ghosts) + 1 per axis");
  return compute(metric, sampler, fluid_fraction, aperture, options);
}

double periodic_mismatch(const GridMetric& metric, int axis, const CellField& fluid_fraction, const FaceField& aperture) {
  using namespace cut_cells_detail;
  const int ng = metric.ng, n = metric.n[axis];
  double m = largest_wrap_difference(fluid_fraction, cells_with_ghosts(metric), axis, ng, n);
  for (int d = 0; d < 3; ++d) m = std::max(m, largest_wrap_difference(aperture[d], faces_with_ghosts(metric, d), axis, ng, n));
  return m;
}

CutCellGeometry compute_cut_cells(const GridMetric& metric, const TriangleMesh& mesh, const CellField& fluid_fraction,
                                  const FaceField& aperture, const CutCellOptions& options) {
  check_arguments(metric, fluid_fraction, aperture, options);
  return compute_cut_cells(metric, mesh_lattice_sdf(mesh, metric, options.subdivisions), fluid_fraction, aperture,
                           options);
}

}  // namespace plunge::bodies
