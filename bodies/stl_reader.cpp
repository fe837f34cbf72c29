// STL reading, welding and the closedness check (stl_reader.hpp). Host-only: includes no Kokkos
// header, so the host compiler builds it in a CUDA build too.
#include "bodies/stl_reader.hpp"

#include "solver/printable.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace plunge::bodies {

namespace {

using Vec = std::array<double, 3>;

Vec sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

std::string point_text(const Vec& v) {
  std::ostringstream s;
  s.precision(9);
  s << "(" << v[0] << ", " << v[1] << ", " << v[2] << ")";
  return s.str();
}

// Builds the welded mesh from raw triangles.
class Welder {
 public:
  explicit Welder(TriangleMesh& mesh) : mesh_(mesh) {}
  void add(const Vec (&v)[3]) {
    std::array<int, 3> t;
    for (int m = 0; m < 3; ++m) {
      auto it = index_.find(v[m]);
      if (it == index_.end()) {
        it = index_.emplace(v[m], static_cast<int>(mesh_.vertices.size())).first;
        mesh_.vertices.push_back(v[m]);
      }
      t[m] = it->second;
    }
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
      ++mesh_.dropped_degenerate;
    else
      mesh_.triangles.push_back(t);
  }

 private:
  TriangleMesh& mesh_;
  std::map<Vec, int> index_;
};

void parse_binary(const std::string& bytes, const std::string& path, TriangleMesh& mesh) {
  const bool little = [] {
    const std::uint32_t one = 1;
    unsigned char c;
    std::memcpy(&c, &one, 1);
    return c == 1;
  }();
  auto read_u32 = [&](std::size_t at) {
    unsigned char b[4];
    std::memcpy(b, bytes.data() + at, 4);
    if (!little) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
    std::uint32_t u;
    std::memcpy(&u, b, 4);
    return u;
  };
  const std::uint32_t n = read_u32(80);
  Welder weld(mesh);
  for (std::uint32_t t = 0; t < n; ++t) {
    const std::size_t rec = 84 + 50 * static_cast<std::size_t>(t);
    Vec v[3];
    for (int m = 0; m < 3; ++m)
      for (int a = 0; a < 3; ++a) {
        const std::uint32_t u = read_u32(rec + 12 + 12 * m + 4 * a);  // after the 12-byte normal
        float f;
        std::memcpy(&f, &u, 4);
        if (!std::isfinite(f))
          throw StlError(path + ": triangle " + std::to_string(t) + " has a non-finite coordinate");
        v[m][a] = f;
      }
    weld.add(v);
  }
}

void parse_ascii(const std::string& text, const std::string& path, TriangleMesh& mesh) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0, nvert = 0;
  bool in_facet = false, ended = false;
  Vec v[3];
  Welder weld(mesh);
  auto fail = [&](const std::string& what) -> void {
    throw StlError(path + ":" + std::to_string(line_no) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string word;
    if (!(ls >> word)) continue;
    if (word == "endsolid") {
      if (in_facet) fail("'endsolid' inside a facet (missing 'endfacet')");
      ended = true;
      continue;
    }
    if (word == "solid") {
      ended = false;  // a file may hold several solids, each closed by its endsolid
      continue;
    }
    if (ended) fail("'" + printable(word) + "' after 'endsolid'");
    if (word == "outer" || word == "endloop") continue;
    if (word == "facet") {
      if (in_facet) fail("'facet' inside a facet (missing 'endfacet')");
      in_facet = true;
      nvert = 0;
    } else if (word == "vertex") {
      if (!in_facet) fail("'vertex' outside a facet");
      if (nvert == 3) fail("a facet with more than 3 vertices (only triangles are STL)");
      for (int a = 0; a < 3; ++a) {
        std::string tok;
        if (!(ls >> tok)) fail("'vertex' needs 3 coordinates");
        char* end = nullptr;
        const double x = std::strtod(tok.c_str(), &end);
        if (end == tok.c_str() || *end != '\0' || !std::isfinite(x))
          fail("'" + printable(tok) + "' is not a finite number");
        v[nvert][a] = x;
      }
      ++nvert;
    } else if (word == "endfacet") {
      if (!in_facet) fail("'endfacet' without 'facet'");
      if (nvert != 3) fail("a facet with " + std::to_string(nvert) + " vertices, expected 3");
      weld.add(v);
      in_facet = false;
    } else {
      fail("unexpected '" + printable(word) + "' (expected solid, facet, outer loop, vertex, endloop, endfacet, endsolid)");
    }
  }
  if (in_facet) fail("the file ends inside a facet");
  if (!ended) fail("the file ends without 'endsolid' (a truncated file?)");
}

}  // namespace

TriangleMesh read_stl(const std::string& path) {
  std::error_code ec;
  // An ifstream opens a folder on Linux and fails on the first read ("basic_filebuf::underflow").
  if (std::filesystem::is_directory(path, ec)) throw StlError(path + ": is a folder, not an STL file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw StlError(path + ": cannot open the STL file");
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  TriangleMesh mesh;
  mesh.source = path;
  if (bytes.empty()) throw StlError(path + ": the STL file is empty");
  bool binary = false;
  std::uint32_t n = 0;
  if (bytes.size() >= 84) {
    const unsigned char* b = reinterpret_cast<const unsigned char*>(bytes.data() + 80);
    n = std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24;
    binary = bytes.size() == 84 + 50 * static_cast<std::size_t>(n);
  }
  // An ASCII STL is text: a byte that no text holds (a NUL, a control character other than
  // white space) means binary data, whatever the 80-byte header says. Many exporters start that
  // header with "solid", so the word alone does not make a file ASCII.
  std::size_t first_binary = std::string::npos;
  for (std::size_t m = 0; m < bytes.size() && first_binary == std::string::npos; ++m) {
    const unsigned char c = static_cast<unsigned char>(bytes[m]);
    if ((c < 0x20 && c != '\n' && c != '\r' && c != '\t' && c != '\f' && c != '\v') || c == 0x7f) first_binary = m;
  }
  if (binary) {
    parse_binary(bytes, path, mesh);
  } else if (first_binary != std::string::npos) {
    const std::string size = std::to_string(bytes.size()) + " bytes";
    if (bytes.size() < 84)
      throw StlError(path + ": not an STL file: binary data (byte " + std::to_string(first_binary) +
                     ") in " + size + ", shorter than a binary STL's 84-byte header");
    const std::size_t expected = 84 + 50 * static_cast<std::size_t>(n);
    throw StlError(path + ": a binary STL whose size does not match its header: " + std::to_string(n) +
                   " triangles need 84 + 50 x " + std::to_string(n) + " = " + std::to_string(expected) + " bytes, the file has " +
                   size + (bytes.size() < expected ? " (truncated?)" : " (trailing data?)") + "; header \"" +
                   printable(bytes.substr(0, 80)) + "\"");
  } else {
    std::istringstream in(bytes);
    std::string first;
    in >> first;
    if (first != "solid")
      throw StlError(path + ": not an STL file: neither ASCII (starting with 'solid', not '" + printable(first) +
                     "') nor binary (84 + 50 n bytes, " + std::to_string(bytes.size()) + " bytes here)");
    parse_ascii(bytes, path, mesh);
  }
  if (mesh.triangles.empty())
    throw StlError(path + ": the STL file has no (non-degenerate) triangles" +
                   (mesh.dropped_degenerate ? " (" + std::to_string(mesh.dropped_degenerate) +
                                                  " had two equal vertices and were left out)"
                                            : std::string()));
  require_closed(mesh);
  return mesh;
}

void require_closed(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : mesh.triangles)
    for (int m = 0; m < 3; ++m) {
      const int a = t[m], b = t[(m + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  long bad = 0;
  std::pair<int, int> example{-1, -1};
  int example_uses = 0;
  for (const auto& [edge, count] : uses)
    if (count != 2) {
      if (bad++ == 0) {
        example = edge;
        example_uses = count;
      }
    }
  if (bad > 0)
    throw StlError(mesh.source + ": the surface is not closed: " + std::to_string(bad) +
                   " edge(s) are not shared by exactly two triangles, e.g. the edge " +
                   point_text(mesh.vertices[example.first]) + " - " + point_text(mesh.vertices[example.second]) +
                   " belongs to " + std::to_string(example_uses) +
                   " triangle(s); a body needs a closed surface to have an inside");
}

double enclosed_volume(const TriangleMesh& mesh) {
  double v = 0;
  for (const auto& t : mesh.triangles)
    v += dot(mesh.vertices[t[0]], cross(mesh.vertices[t[1]], mesh.vertices[t[2]]));
  return v / 6;
}

double point_triangle_distance(const Vec& p, const Vec& a, const Vec& b, const Vec& c) {
  // Voronoi regions of the vertices, then the edges, then the face (Ericson 5.1.5).
  const Vec ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  auto dist_to = [&](const Vec& q) { const Vec d = sub(p, q); return std::sqrt(dot(d, d)); };
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return dist_to(a);
  const Vec bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return dist_to(b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return dist_to({a[0] + v * ab[0], a[1] + v * ab[1], a[2] + v * ab[2]});
  }
  const Vec cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return dist_to(c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return dist_to({a[0] + w * ac[0], a[1] + w * ac[1], a[2] + w * ac[2]});
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return dist_to({b[0] + w * (c[0] - b[0]), b[1] + w * (c[1] - b[1]), b[2] + w * (c[2] - b[2])});
  }
  const double denom = 1 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return dist_to({a[0] + ab[0] * v + ac[0] * w, a[1] + ab[1] * v + ac[1] * w, a[2] + ab[2] * v + ac[2] * w});
}

}  // namespace plunge::bodies
