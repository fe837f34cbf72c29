// A triangulated body surface read from an STL file (ASCII or binary), on the host; what the
// cut cells make of it is bodies/stl_surface.hpp. Includes no Kokkos header: stl_reader.cpp is
// built by the host compiler in a CUDA build too, and a fuzzer can link it alone.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace plunge::bodies {

// A malformed, unreadable or open STL file; the message names the file.
class StlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TriangleMesh {
  std::string source;                           // where it came from, for messages
  std::vector<std::array<double, 3>> vertices;  // welded
  std::vector<std::array<int, 3>> triangles;    // indices into vertices, in file order
  long dropped_degenerate = 0;                  // triangles with two equal vertices, left out
};

// Reads an ASCII or a binary STL file (binary when the size is 84 + 50 n bytes for the n in its
// header, ASCII when it starts with "solid" otherwise), welds it and checks that it is closed.
// Throws StlError naming the file (and the line, for ASCII syntax errors).
TriangleMesh read_stl(const std::string& path);

// Throws StlError "<source>: the surface is not closed: ..." unless every edge is shared by
// exactly two triangles.
void require_closed(const TriangleMesh& mesh);

// Volume enclosed by a closed mesh by the divergence theorem, sum of v0 . (v1 x v2) / 6:
// positive when the triangles are counter-clockwise seen from outside.
double enclosed_volume(const TriangleMesh& mesh);

// Host reference: distance from point p to triangle (a, b, c) (Ericson, Real-Time Collision
// Detection, 5.1.5).
double point_triangle_distance(const std::array<double, 3>& p, const std::array<double, 3>& a,
                               const std::array<double, 3>& b, const std::array<double, 3>& c);

}  // namespace plunge::bodies
