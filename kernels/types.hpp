// The types every kernel shares: the real type, execution and memory spaces, view aliases,
// the MAC face-field struct and the index boxes that become execution policies.
#pragma once

#include "kernels/compat.hpp"

namespace plunge {

using Real = double;
using ExecSpace = Kokkos::DefaultExecutionSpace;
using MemSpace = ExecSpace::memory_space;
using HostSpace = Kokkos::HostSpace;

using View1 = Kokkos::View<Real*, Kokkos::LayoutRight, MemSpace>;
using View3 = Kokkos::View<Real***, Kokkos::LayoutRight, MemSpace>;
using IntView3 = Kokkos::View<int***, Kokkos::LayoutRight, MemSpace>;

// Lists of cells and of vectors (one row per entry), e.g. the embedded surface of a body.
using IndexList3 = Kokkos::View<int* [3], Kokkos::LayoutRight, MemSpace>;
using VectorList = Kokkos::View<Real* [3], Kokkos::LayoutRight, MemSpace>;

// Rigid motion of the grid (the global moving mesh, docs/architecture.md section 3), in grid axes: the
// grid point r moves with velocity + angular_velocity x r.
struct Frame {
  Real velocity[3] = {0, 0, 0};          // velocity of the grid origin [m/s]
  Real angular_velocity[3] = {0, 0, 0};  // [rad/s]
  KOKKOS_INLINE_FUNCTION Real velocity_at(const Real r[3], int a) const {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    return velocity[a] + angular_velocity[b] * r[c] - angular_velocity[c] * r[b];
  }
};

// Cell-centred scalar with ghost layers: extent (nx + 2g, ny + 2g, nz + 2g).
using CellField = View3;

// MAC face field: component d lives on the faces normal to axis d, so its view is one longer
// along d than a cell field (AthenaK's DvceFaceFld4D has the same shape).
struct FaceField {
  View3 x, y, z;
  KOKKOS_INLINE_FUNCTION const View3& operator[](int d) const { return d == 0 ? x : (d == 1 ? y : z); }
};

// Half-open box [begin, end) of padded indices.
struct IndexBox {
  int begin[3] = {0, 0, 0};
  int end[3] = {0, 0, 0};
  long size() const {
    return static_cast<long>(end[0] - begin[0]) * (end[1] - begin[1]) * (end[2] - begin[2]);
  }
};

// Views are LayoutRight (k fastest), so every MDRange iterates Right, outer and inner: on CUDA the
// default is Left, which would give adjacent threads cells a whole k-column apart. OpenMP's
// default is already Right, so this choice changes no result on the host.
using Policy3 = Kokkos::MDRangePolicy<ExecSpace, Kokkos::Rank<3, Kokkos::Iterate::Right, Kokkos::Iterate::Right>>;
using Policy2 = Kokkos::MDRangePolicy<ExecSpace, Kokkos::Rank<2, Kokkos::Iterate::Right, Kokkos::Iterate::Right>>;

// The one helper that turns a named index box into an execution policy.
inline Policy3 policy(const IndexBox& box, const ExecSpace& space = ExecSpace()) {
  return Policy3(space, {box.begin[0], box.begin[1], box.begin[2]},
                 {box.end[0], box.end[1], box.end[2]});
}

}  // namespace plunge
