// Exact cut-cell geometry of a 2D cell (a rectangle in x-z) under a half-plane, the reference of
// the tests of the cut cells' centroids (test_bodies.cpp) and of the scalar transport
// (test_scalar_transport.cpp): the fluid side is eta(x, z) > 0 for an affine eta.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

namespace plunge::testing {

using Eta = std::function<double(double, double)>;

// Centroid of the part of [x0, x1] x [z0, z1] where eta > 0: the rectangle clipped by the line
// (Sutherland-Hodgman), then the polygon's centroid, in coordinates relative to (xc, zc) so that
// a tiny polygon keeps its digits. A rectangle with no fluid gives (xc, zc).
inline void half_plane_centroid(const Eta& eta, double x0, double x1, double z0, double z1, double xc, double zc,
                                double& cx, double& cz) {
  const double px[4] = {x0, x1, x1, x0}, pz[4] = {z0, z0, z1, z1};
  std::vector<double> qx, qz;
  for (int m = 0; m < 4; ++m) {
    const int n = (m + 1) % 4;
    const double em = eta(px[m], pz[m]), en = eta(px[n], pz[n]);
    if (em > 0) qx.push_back(px[m]), qz.push_back(pz[m]);
    if ((em > 0) != (en > 0)) {
      const double t = em / (em - en);
      qx.push_back(px[m] + t * (px[n] - px[m]));
      qz.push_back(pz[m] + t * (pz[n] - pz[m]));
    }
  }
  double area = 0, sx = 0, sz = 0;
  for (size_t m = 0; m < qx.size(); ++m) {
    const size_t n = (m + 1) % qx.size();
    const double ax = qx[m] - xc, az = qz[m] - zc, bx = qx[n] - xc, bz = qz[n] - zc;
    const double cross = ax * bz - bx * az;
    area += cross;
    sx += (ax + bx) * cross;
    sz += (az + bz) * cross;
  }
  if (qx.size() < 3 || area == 0) {
    cx = xc, cz = zc;
    return;
  }
  cx = xc + sx / (3 * area);
  cz = zc + sz / (3 * area);
}

// The open fraction of the segment from (x0, z0) to (x1, z1) (eta is linear along it) and the
// parameter in [0, 1] of its open part's midpoint.
inline double half_plane_segment(const Eta& eta, double x0, double z0, double x1, double z1, double& middle) {
  const double e0 = eta(x0, z0), e1 = eta(x1, z1);
  middle = 0.5;
  if (e0 >= 0 && e1 >= 0) return 1;
  if (e0 <= 0 && e1 <= 0) return 0;
  const double t = e0 / (e0 - e1);  // where eta = 0
  middle = e0 > 0 ? 0.5 * t : 0.5 * (1 + t);
  return e0 > 0 ? t : 1 - t;
}

}  // namespace plunge::testing
