// Triangulated body surfaces from STL files (ASCII or binary), read on the host
// (bodies/stl_reader.hpp, which includes no Kokkos header).
//
// Vertices are welded where their coordinates are equal (bit for bit after conversion to
// double: STL repeats each vertex per triangle, and exporters write shared vertices identically),
// and the surface must be closed: every edge shared by exactly two triangles, which is what makes
// inside/outside well defined. The cut-cell geometry needs phi on the sampling lattice
// (cut_cells.hpp); for a mesh it is computed here once at start, on the host:
//   sign:      ray parity along +z for every lattice column (x, y), with the column shifted by an
//              infinitesimal (e, e^2) (simulation of simplicity) so that a column through an edge or
//              a vertex of the projected mesh is counted in exactly one of the triangles sharing it;
//   magnitude: the exact distance to the nearest triangle for lattice points within s lattice
//              steps of a triangle's bounding box (every corner of a cut cell), a large value
//              elsewhere (only the sign matters there).
// Costs: O(lattice columns touched by each triangle's shadow + lattice points in each
// triangle's expanded box), serial; a one-off at start.
#pragma once

#include "bodies/cut_cells.hpp"
#include "bodies/geometry.hpp"
#include "bodies/stl_reader.hpp"

#include <string>

namespace plunge::bodies {

// The mesh with every vertex mapped by t (body frame -> grid frame, for example).
TriangleMesh transformed(const TriangleMesh& mesh, const RigidTransform& t);

// phi of the mesh (given in grid coordinates) on the sampling lattice with s sub-cells per cell
// (cut_cells.hpp), computed on the host and copied to the device. Throws StlError when a lattice
// column crosses the surface an odd number of times (a surface that is not watertight).
LatticeSampler mesh_lattice_sdf(const TriangleMesh& mesh, const GridMetric& metric, int subdivisions);

}  // namespace plunge::bodies
