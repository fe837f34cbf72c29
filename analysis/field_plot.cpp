// Field snapshot plots (see field_plot.hpp).
//
// A snapshot (solver/output.cpp, SnapshotWriter) holds cell-centred fields in the grid's frame,
// which is the body's: nodes /grid/x|y|z, fields /cells/<name> as [nz][ny][nx] with x fastest, and
// the grid's pose in root attributes (position: the inertial position of the grid origin;
// quaternion w x y z: grid axes to inertial axes). Every cell centre is mapped through that pose,
// so the undisturbed water surface lies horizontal and the body is where it was at that instant.
// PLplot then shades and contours on the curvilinear grid of mapped centres (pltr2), which also
// holds for a pitched body, where the grid lines are not axis-aligned.
#include "analysis/field_plot.hpp"

#include "analysis/h5_read.hpp"
#include "analysis/plots.hpp"

#include <hdf5.h>
#include <plplot/plstream.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

namespace plunge::analysis {

namespace {

namespace fs = std::filesystem;

// A dataset of doubles ("cells/p"), its shape in dims.
std::vector<double> read_dataset(hid_t file, const std::string& path, const std::string& name,
                                 std::vector<hsize_t>& dims) {
  // H5Lexists needs every link above the last to exist: test "cells" before "cells/p".
  for (std::size_t slash = name.find('/'); ; slash = name.find('/', slash + 1)) {
    const std::string link = name.substr(0, slash);
    if (H5Lexists(file, link.c_str(), H5P_DEFAULT) <= 0)
      throw std::runtime_error(path + ": no dataset /" + name + " (not a plunge field snapshot?)");
    if (slash == std::string::npos) break;
  }
  H5Handle set{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (set.id < 0) throw std::runtime_error(path + ": /" + name + " is not a dataset");
  H5Handle space{H5Dget_space(set.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  if (rank < 1) throw std::runtime_error(path + ": /" + name + " has no extent");
  dims.assign(static_cast<std::size_t>(rank), 0);
  H5Sget_simple_extent_dims(space.id, dims.data(), nullptr);
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  std::vector<double> values(n);
  if (n > 0 && H5Dread(set.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    throw std::runtime_error(path + ": cannot read /" + name + " as numbers");
  return values;
}

// A root attribute of n doubles ("position").
std::vector<double> read_attribute(hid_t file, const std::string& path, const char* name, std::size_t n) {
  if (H5Aexists(file, name) <= 0) throw std::runtime_error(path + ": no root attribute '" + name + "'");
  H5Handle attr{H5Aopen(file, name, H5P_DEFAULT), H5Aclose};
  H5Handle space{H5Aget_space(attr.id), H5Sclose};
  std::vector<double> values(n);
  if (attr.id < 0 || H5Sget_simple_extent_npoints(space.id) != static_cast<hssize_t>(n) ||
      H5Aread(attr.id, H5T_NATIVE_DOUBLE, values.data()) < 0)
    throw std::runtime_error(path + ": root attribute '" + name + "' is not " + std::to_string(n) + " numbers");
  return values;
}

// The one x-z plane of a 2D snapshot, grid frame.
struct Snapshot {
  std::vector<double> x, z;  // nodes [m]
  double y_mid = 0;          // centre of the one cell in y [m]
  std::vector<double> p, alpha, fluid_fraction;  // cell centres, [nz][nx] (x fastest)
  double position[3] = {0, 0, 0};                   // inertial position of the grid origin [m]
  double rotation[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  // grid axes to inertial axes
  int nx() const { return static_cast<int>(x.size()) - 1; }
  int nz() const { return static_cast<int>(z.size()) - 1; }
};

Snapshot read_snapshot(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw std::runtime_error(path + ": no such snapshot file");
  QuietHdf5 quiet;
  H5Handle file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (file.id < 0) throw std::runtime_error(path + ": not a readable HDF5 file");

  Snapshot s;
  std::vector<hsize_t> dims;
  s.x = read_dataset(file.id, path, "grid/x", dims);
  const std::vector<double> y = read_dataset(file.id, path, "grid/y", dims);
  s.z = read_dataset(file.id, path, "grid/z", dims);
  if (s.x.size() < 2 || y.size() < 2 || s.z.size() < 2)
    throw std::runtime_error(path + ": /grid/x, y and z need two nodes or more each");
  if (y.size() != 2)
    throw std::runtime_error(path + ": a 3D snapshot (" + std::to_string(y.size() - 1) +
                             " cells in y); field plots draw 2D snapshots, one cell in y");
  s.y_mid = 0.5 * (y[0] + y[1]);

  const std::vector<hsize_t> cells{hsize_t(s.nz()), 1, hsize_t(s.nx())};
  const auto read_cells = [&](const char* name) {
    std::vector<double> v = read_dataset(file.id, path, std::string("cells/") + name, dims);
    if (dims != cells)
      throw std::runtime_error(path + ": /cells/" + name + " is not " + std::to_string(s.nz()) + " x 1 x " +
                               std::to_string(s.nx()) + " cells (z, y, x) as /grid says");
    return v;
  };
  s.p = read_cells("p");
  s.alpha = read_cells("alpha");
  s.fluid_fraction = read_cells("fluid_fraction");

  const std::vector<double> position = read_attribute(file.id, path, "position", 3);
  std::vector<double> q = read_attribute(file.id, path, "quaternion", 4);
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(norm > 0) || !std::isfinite(norm)) throw std::runtime_error(path + ": the pose's quaternion is not a rotation");
  for (double& c : q) c /= norm;
  std::copy(position.begin(), position.end(), s.position);
  // The rotation matrix of the unit quaternion w x y z, as Pose::to_inertial (solver/fields.cpp).
  const double w = q[0], qx = q[1], qy = q[2], qz = q[3];
  const double r[3][3] = {{1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - w * qz), 2 * (qx * qz + w * qy)},
                          {2 * (qx * qy + w * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - w * qx)},
                          {2 * (qx * qz - w * qy), 2 * (qy * qz + w * qx), 1 - 2 * (qx * qx + qy * qy)}};
  std::copy(&r[0][0], &r[0][0] + 9, &s.rotation[0][0]);
  return s;
}

// The cells PLplot draws: centres in the inertial frame, x-major ([i][k]) as PLplot's matrices are.
struct PlotGrid {
  int nx = 0, nz = 0;
  std::vector<double> x, z;                     // inertial x and z of the centres [m]
  std::vector<double> p_kpa, alpha, fluid_fraction;
  std::vector<char> visible;                    // the centre lies inside the window
  // Grid lines stay parallel to the axes (no pitch): PLplot may then fill whole rectangles of one
  // shade at once, which leaves no hairline seams between the cells of the layers drawn over it.
  bool axis_aligned = false;
  std::size_t at(int i, int k) const { return static_cast<std::size_t>(i) * nz + k; }
};

// Cells overlapping the window, with one more around them so the contours run to its edges.
// With mirror_x, column i < nx of the doubled plane is the mirror of column nx - 1 - i.
PlotGrid crop_to_window(const Snapshot& s, const FieldPlotSpec& spec, const std::string& path) {
  const int nx = s.nx(), nz = s.nz();
  const int columns = spec.mirror_x ? 2 * nx : nx;
  const auto source = [&](int i) { return spec.mirror_x ? (i < nx ? nx - 1 - i : i - nx) : i; };
  const auto sign = [&](int i) { return spec.mirror_x && i < nx ? -1.0 : 1.0; };
  // Inertial x and z of a grid-frame point in the plane y = y_mid.
  const auto to_inertial = [&](double gx, double gz, double& ix, double& iz) {
    ix = s.position[0] + s.rotation[0][0] * gx + s.rotation[0][1] * s.y_mid + s.rotation[0][2] * gz;
    iz = s.position[2] + s.rotation[2][0] * gx + s.rotation[2][1] * s.y_mid + s.rotation[2][2] * gz;
  };

  int i_lo = columns, i_hi = -1, k_lo = nz, k_hi = -1;
  double span_x[2] = {INFINITY, -INFINITY}, span_z[2] = {INFINITY, -INFINITY};
  for (int k = 0; k < nz; ++k) {
    for (int i = 0; i < columns; ++i) {
      const int c = source(i);
      double lo_x = INFINITY, hi_x = -INFINITY, lo_z = INFINITY, hi_z = -INFINITY;
      for (int corner = 0; corner < 4; ++corner) {
        double ix, iz;
        to_inertial(sign(i) * s.x[c + (corner & 1)], s.z[k + (corner >> 1)], ix, iz);
        lo_x = std::min(lo_x, ix), hi_x = std::max(hi_x, ix);
        lo_z = std::min(lo_z, iz), hi_z = std::max(hi_z, iz);
      }
      span_x[0] = std::min(span_x[0], lo_x), span_x[1] = std::max(span_x[1], hi_x);
      span_z[0] = std::min(span_z[0], lo_z), span_z[1] = std::max(span_z[1], hi_z);
      if (std::max(lo_x, spec.x0) < std::min(hi_x, spec.x1) && std::max(lo_z, spec.z0) < std::min(hi_z, spec.z1)) {
        i_lo = std::min(i_lo, i), i_hi = std::max(i_hi, i);
        k_lo = std::min(k_lo, k), k_hi = std::max(k_hi, k);
      }
    }
  }
  if (i_hi < 0) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  ": the window x [%g, %g] m, z [%g, %g] m holds no cells; the grid spans x [%g, %g] m, "
                  "z [%g, %g] m (inertial frame, at this snapshot's pose)",
                  spec.x0, spec.x1, spec.z0, spec.z1, span_x[0], span_x[1], span_z[0], span_z[1]);
    throw std::runtime_error(path + buf);
  }
  i_lo = std::max(i_lo - 1, 0), i_hi = std::min(i_hi + 1, columns - 1);
  k_lo = std::max(k_lo - 1, 0), k_hi = std::min(k_hi + 1, nz - 1);
  if (i_hi == i_lo || k_hi == k_lo)
    throw std::runtime_error(path + ": a field plot needs two cells or more in x and in z around the window");

  PlotGrid g;
  g.nx = i_hi - i_lo + 1;
  g.nz = k_hi - k_lo + 1;
  const std::size_t n = static_cast<std::size_t>(g.nx) * g.nz;
  for (auto* v : {&g.x, &g.z, &g.p_kpa, &g.alpha, &g.fluid_fraction}) v->resize(n);
  g.visible.resize(n);
  g.axis_aligned = std::abs(s.rotation[0][2]) < 1e-12 && std::abs(s.rotation[2][0]) < 1e-12;
  for (int i = 0; i < g.nx; ++i) {
    for (int k = 0; k < g.nz; ++k) {
      const int c = source(i + i_lo), kk = k + k_lo;
      const std::size_t m = g.at(i, k), from = static_cast<std::size_t>(kk) * nx + c;
      to_inertial(sign(i + i_lo) * 0.5 * (s.x[c] + s.x[c + 1]), 0.5 * (s.z[kk] + s.z[kk + 1]), g.x[m], g.z[m]);
      g.p_kpa[m] = 1e-3 * s.p[from];
      g.alpha[m] = s.alpha[from];
      g.fluid_fraction[m] = s.fluid_fraction[from];
      g.visible[m] = g.x[m] >= spec.x0 && g.x[m] <= spec.x1 && g.z[m] >= spec.z0 && g.z[m] <= spec.z1;
    }
  }
  return g;
}

// Solid cells (fluid_fraction 0) carry no pressure or alpha of their own (the solver writes 0
// there). Left so, the contours between a solid centre and its wetted cut-cell neighbour would
// draw a false low-pressure band and a false free surface along the body. Fill them instead from
// their fluid neighbours, ring by ring inwards; the body is drawn over them.
void fill_solid(const PlotGrid& g, std::vector<double>& v) {
  std::vector<char> known(v.size());
  bool any = false;
  for (std::size_t m = 0; m < v.size(); ++m) {
    known[m] = g.fluid_fraction[m] > 0 && std::isfinite(v[m]);
    any = any || known[m];
  }
  if (!any) {
    std::fill(v.begin(), v.end(), 0.0);
    return;
  }
  const int di[4] = {1, -1, 0, 0}, dk[4] = {0, 0, 1, -1};
  std::vector<std::size_t> ring;
  for (bool grew = true; grew;) {
    ring.clear();
    for (int i = 0; i < g.nx; ++i) {
      for (int k = 0; k < g.nz; ++k) {
        const std::size_t m = g.at(i, k);
        if (known[m]) continue;
        double sum = 0;
        int count = 0;
        for (int d = 0; d < 4; ++d) {
          const int ni = i + di[d], nk = k + dk[d];
          if (ni < 0 || ni >= g.nx || nk < 0 || nk >= g.nz || !known[g.at(ni, nk)]) continue;
          sum += v[g.at(ni, nk)];
          ++count;
        }
        if (count == 0) continue;
        v[m] = sum / count;
        ring.push_back(m);
      }
    }
    for (std::size_t m : ring) known[m] = 1;
    grew = !ring.empty();
  }
}

// Shade edges at a round step (1, 2, 2.5 or 5 times a power of ten) that gives 6 to 14 bands.
std::vector<double> shade_levels(double lo, double hi) {
  if (!(hi > lo)) {
    const double pad = lo != 0 ? 0.05 * std::abs(lo) : 1.0;
    lo -= pad;
    hi += pad;
  }
  const double raw = (hi - lo) / 14;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * decade;
  for (double f : {1.0, 2.0, 2.5, 5.0}) {
    if (f * decade >= raw * (1 - 1e-9)) {
      step = f * decade;
      break;
    }
  }
  const double first = std::floor(lo / step) * step;
  std::vector<double> levels{first};
  while (levels.size() < 2 || levels.back() < hi - 1e-9 * step) levels.push_back(first + levels.size() * step);
  return levels;
}

// cmap0: 0 background and air, 1 axes, text and the free surface, 2 the body, 3 its outline.
constexpr int palette_size = 4;
const PLINT palette_r[palette_size] = {255, 0, 150, 60};
const PLINT palette_g[palette_size] = {255, 0, 150, 60};
const PLINT palette_b[palette_size] = {255, 0, 150, 60};
constexpr PLINT air_colour = 0, line_colour = 1, body_colour = 2, outline_colour = 3;

// cmap1 for the pressure: ColorBrewer's RdYlBu, reversed (blue low, red high), which
// colour-blind readers tell apart; the water at low pressure reads blue against the white air.
void set_pressure_colours(plstream& pls) {
  const PLFLT at[5] = {0.0, 0.25, 0.5, 0.75, 1.0};
  const PLFLT r[5] = {49 / 255.0, 116 / 255.0, 255 / 255.0, 244 / 255.0, 165 / 255.0};
  const PLFLT g[5] = {54 / 255.0, 173 / 255.0, 255 / 255.0, 109 / 255.0, 0 / 255.0};
  const PLFLT b[5] = {149 / 255.0, 209 / 255.0, 191 / 255.0, 67 / 255.0, 38 / 255.0};
  pls.scmap1n(256);
  pls.scmap1l(true, 5, at, r, g, b);
}

}  // namespace

void write_field_png(const std::string& snapshot_h5, const FieldPlotSpec& spec, const std::string& png_path) {
  if (!(spec.x1 > spec.x0) || !(spec.z1 > spec.z0) || !std::isfinite(spec.x1 - spec.x0) ||
      !std::isfinite(spec.z1 - spec.z0))
    throw std::runtime_error(snapshot_h5 + ": the plot window needs x0 < x1 and z0 < z1, finite");
  if (spec.width_px <= 0 || spec.height_px <= 0)
    throw std::runtime_error(png_path + ": the image size needs width_px and height_px above 0");
  if (!png_plots_available())
    throw std::runtime_error(png_path + ": PLplot has no pngcairo device (install plplot-driver-cairo)");

  PlotGrid g = crop_to_window(read_snapshot(snapshot_h5), spec, snapshot_h5);
  fill_solid(g, g.p_kpa);
  fill_solid(g, g.alpha);

  // Colours span the pressure of the water in the window; the air is drawn white over its own.
  double lo = INFINITY, hi = -INFINITY;
  for (int pass = 0; pass < 2 && !(lo <= hi); ++pass) {
    for (std::size_t m = 0; m < g.p_kpa.size(); ++m) {
      if (!g.visible[m] || !(g.fluid_fraction[m] > 0) || (pass == 0 && g.alpha[m] < 0.5)) continue;
      lo = std::min(lo, g.p_kpa[m]);
      hi = std::max(hi, g.p_kpa[m]);
    }
  }
  if (!(lo <= hi)) lo = hi = 0;
  const std::vector<double> levels = shade_levels(lo, hi);
  // Clamped to the edges, so no sliver outside them is left unshaded.
  for (double& p : g.p_kpa) p = std::clamp(p, levels.front(), levels.back());

  // PLplot's matrices are arrays of row pointers, [i][k].
  const auto rows = [&](std::vector<double>& v) {
    std::vector<PLFLT*> r(static_cast<std::size_t>(g.nx));
    for (int i = 0; i < g.nx; ++i) r[static_cast<std::size_t>(i)] = &v[g.at(i, 0)];
    return r;
  };
  std::vector<PLFLT*> x_rows = rows(g.x), z_rows = rows(g.z), p_rows = rows(g.p_kpa), alpha_rows = rows(g.alpha),
                      solid_rows = rows(g.fluid_fraction);
  PLcGrid2 centres{x_rows.data(), z_rows.data(), nullptr, g.nx, g.nz};
  const PLFLT half[1] = {0.5};

  {
    // One stream per file; its destructor ends the page and closes the file.
    auto pls = std::make_unique<plstream>();
    pls->sdev("pngcairo");
    pls->sfnam(png_path.c_str());
    pls->spage(0.0, 0.0, spec.width_px, spec.height_px, 0, 0);
    pls->scmap0(palette_r, palette_g, palette_b, palette_size);
    set_pressure_colours(*pls);
    pls->init();
    pls->adv(0);
    // Equal scales in x and z, so the body's angles read true; room on the right for the colour bar.
    pls->vpas(0.12, 0.84, 0.1, 0.9, (spec.z1 - spec.z0) / (spec.x1 - spec.x0));
    pls->wind(spec.x0, spec.x1, spec.z0, spec.z1);

    pls->shades(p_rows.data(), g.nx, g.nz, nullptr, spec.x0, spec.x1, spec.z0, spec.z1, levels.data(),
                static_cast<PLINT>(levels.size()), 1.0, 0, 0.0, plcallback::fill, g.axis_aligned, plcallback::tr2, &centres);
    pls->shade(alpha_rows.data(), g.nx, g.nz, nullptr, spec.x0, spec.x1, spec.z0, spec.z1, -1.0, 0.5, 0, air_colour,
               1.0, 0, 0.0, 0, 0.0, plcallback::fill, g.axis_aligned, plcallback::tr2, &centres);
    pls->col0(line_colour);
    pls->width(2.5);
    pls->cont(alpha_rows.data(), g.nx, g.nz, 1, g.nx, 1, g.nz, half, 1, plcallback::tr2, &centres);
    pls->shade(solid_rows.data(), g.nx, g.nz, nullptr, spec.x0, spec.x1, spec.z0, spec.z1, -1.0, 0.5, 0, body_colour,
               1.0, 0, 0.0, 0, 0.0, plcallback::fill, g.axis_aligned, plcallback::tr2, &centres);
    pls->col0(outline_colour);
    pls->width(1.5);
    pls->cont(solid_rows.data(), g.nx, g.nz, 1, g.nx, 1, g.nz, half, 1, plcallback::tr2, &centres);

    pls->width(1.0);
    pls->col0(line_colour);
    // Metres as they are (0.02, not 2 with a x10^-2 by the axis): up to 6 significant digits.
    pls->sxax(6, 0);
    pls->syax(6, 0);
    pls->box("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    pls->lab("x [m]", "", spec.title.c_str());
    // Clear of the upright tick labels, which plab's place for it would overlap.
    pls->mtex("l", 5.5, 0.5, 0.5, "z [m]");

    PLFLT bar_width = 0, bar_height = 0;
    PLINT label_opts[1] = {PL_COLORBAR_LABEL_TOP};
    const char* labels[1] = {"p [kPa]"};
    const char* axis_opts[1] = {"bcvtm"};
    PLFLT ticks[1] = {0.0};
    PLINT sub_ticks[1] = {0};
    PLINT n_values[1] = {static_cast<PLINT>(levels.size())};
    const PLFLT* values[1] = {levels.data()};
    pls->colorbar(&bar_width, &bar_height, PL_COLORBAR_SHADE | PL_COLORBAR_SHADE_LABEL,
                  PL_POSITION_RIGHT | PL_POSITION_OUTSIDE | PL_POSITION_VIEWPORT, 0.02, 0.0, 0.03, 1.0, 0, 1, 1,
                  0.0, 0.0, 0, 0.0, 1, label_opts, labels, 1, axis_opts, ticks, sub_ticks, n_values, values);
  }
  std::error_code ec;
  if (!fs::exists(png_path, ec) || fs::file_size(png_path, ec) == 0)
    throw std::runtime_error(png_path + ": PLplot did not write the PNG");
}

}  // namespace plunge::analysis
