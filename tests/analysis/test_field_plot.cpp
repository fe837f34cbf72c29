// Field snapshot plots (analysis/field_plot.hpp) on a tiny synthetic snapshot, written here with
// the HDF5 C API in the layout of solver/output.cpp's SnapshotWriter: /grid/x|y|z nodes,
// /cells/<name> as [nz][ny][nx], the grid's pose in root attributes.
#include "analysis/field_plot.hpp"
#include "analysis/plots.hpp"
#include "../unit/cli_helpers.hpp"

#include <gtest/gtest.h>

#include <hdf5.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

using namespace plunge::analysis;
using plunge::testing::Scratch;
namespace fs = std::filesystem;

namespace {

void write_doubles(hid_t parent, const char* name, const std::vector<hsize_t>& dims, const std::vector<double>& v) {
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t set = H5Dcreate2(parent, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(set, 0) << name;
  ASSERT_GE(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0) << name;
  H5Dclose(set);
  H5Sclose(space);
}

void write_attribute(hid_t obj, const char* name, const std::vector<double>& v) {
  const hsize_t n = v.size();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t attr = H5Acreate2(obj, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(attr, 0) << name;
  H5Awrite(attr, H5T_NATIVE_DOUBLE, v.data());
  H5Aclose(attr);
  H5Sclose(space);
}

struct SyntheticSnapshot {
  int ny = 1;                  // cells in y: 1 for a 2D snapshot
  bool with_pressure = true;   // false: leave /cells/p out
  std::vector<double> quaternion{1, 0, 0, 0};
};

// A half domain x in [0, 0.04] m, z in [-0.03, 0.02] m, on stretched nodes, the grid lowered by
// 5 mm (the pose): water below inertial z = 0 with its hydrostatic pressure plus a bump, and a
// 20 degree wedge with its keel at grid z = 0 (inertial z = -5 mm) as solid cells.
void write_snapshot(const fs::path& file_path, const SyntheticSnapshot& o) {
  const double lowered = -0.005;
  std::vector<double> x{0.0}, z{-0.03};
  for (double dx = 0.002; x.back() < 0.04 - 1e-12; dx *= 1.15) x.push_back(std::min(x.back() + dx, 0.04));
  for (double dz = 0.002; z.back() < 0.02 - 1e-12; dz *= 1.1) z.push_back(std::min(z.back() + dz, 0.02));
  std::vector<double> y;
  for (int j = 0; j <= o.ny; ++j) y.push_back(0.005 * j);
  const int nx = static_cast<int>(x.size()) - 1, nz = static_cast<int>(z.size()) - 1, ny = o.ny;

  const std::size_t n = static_cast<std::size_t>(nx) * ny * nz;
  std::vector<double> p(n), alpha(n), fluid(n);
  std::size_t m = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i, ++m) {
        const double xc = 0.5 * (x[i] + x[i + 1]), zc = 0.5 * (z[k] + z[k + 1]);
        const double depth = -(zc + lowered);
        const double solid = zc - xc * std::tan(20.0 * M_PI / 180.0);  // > 0: inside the wedge
        fluid[m] = solid > 0.001 ? 0.0 : (solid > -0.001 ? 0.5 - 0.5 * solid / 0.001 : 1.0);
        alpha[m] = fluid[m] > 0 ? (depth > 0 ? 1.0 : 0.0) : 0.0;
        p[m] = fluid[m] > 0 && depth > 0 ? 1000 * 9.81 * depth + 3e4 * std::exp(-(xc * xc + depth * depth) / 1e-4) : 0.0;
      }

  const hid_t file = H5Fcreate(file_path.string().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(file, 0) << file_path;
  write_attribute(file, "time", {1.5e-3});
  write_attribute(file, "step", {253});
  write_attribute(file, "position", {0.0, 0.0, lowered});
  write_attribute(file, "quaternion", o.quaternion);
  const hid_t grid = H5Gcreate2(file, "grid", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  write_doubles(grid, "x", {x.size()}, x);
  write_doubles(grid, "y", {y.size()}, y);
  write_doubles(grid, "z", {z.size()}, z);
  H5Gclose(grid);
  const hid_t cells = H5Gcreate2(file, "cells", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const std::vector<hsize_t> dims{hsize_t(nz), hsize_t(ny), hsize_t(nx)};
  if (o.with_pressure) write_doubles(cells, "p", dims, p);
  write_doubles(cells, "alpha", dims, alpha);
  write_doubles(cells, "fluid_fraction", dims, fluid);
  H5Gclose(cells);
  H5Fclose(file);
}

FieldPlotSpec whole_wedge() {
  FieldPlotSpec spec;
  spec.title = "synthetic wedge";
  spec.x0 = -0.03, spec.x1 = 0.03, spec.z0 = -0.02, spec.z1 = 0.01;
  spec.mirror_x = true;
  spec.width_px = 640, spec.height_px = 400;
  return spec;
}

std::string bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The PNG's size from its IHDR chunk (bytes 16..23, big-endian).
std::uint32_t be32(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t n = 0; n < 4; ++n) v = (v << 8) | static_cast<unsigned char>(b[at + n]);
  return v;
}

void expect_png(const fs::path& png, int width, int height) {
  ASSERT_TRUE(fs::exists(png)) << png;
  const std::string b = bytes_of(png);
  ASSERT_GE(b.size(), 24u);
  EXPECT_EQ(b.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(b.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(b, 16), static_cast<std::uint32_t>(width));
  EXPECT_EQ(be32(b, 20), static_cast<std::uint32_t>(height));
  // A blank 640 x 400 page compresses to about 2 kB; shades, lines, labels and the colour bar
  // take several times that.
  EXPECT_GT(b.size(), 8000u);
}

// The message of the std::runtime_error that f throws ("" if none).
std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(FieldPlot, WritesPngOfMirroredHalfDomain) {
  if (!png_plots_available()) GTEST_SKIP() << "PLplot has no pngcairo device";
  Scratch dir("field_plot_png");
  const fs::path snap = dir.path / "snap_000253.h5", png = dir.path / "field.png";
  write_snapshot(snap, {});
  write_field_png(snap.string(), whole_wedge(), png.string());
  expect_png(png, 640, 400);
}

TEST(FieldPlot, WritesPngOfPitchedGrid) {
  // A grid pitched by 10 degrees about y: its lines are no longer parallel to the axes, so the
  // cells are drawn one by one on the curvilinear grid of mapped centres.
  if (!png_plots_available()) GTEST_SKIP() << "PLplot has no pngcairo device";
  Scratch dir("field_plot_pitched");
  const fs::path snap = dir.path / "snap.h5", png = dir.path / "field.png";
  SyntheticSnapshot o;
  const double half = 0.5 * 10.0 * M_PI / 180.0;
  o.quaternion = {std::cos(half), 0.0, std::sin(half), 0.0};
  write_snapshot(snap, o);
  FieldPlotSpec spec = whole_wedge();
  spec.mirror_x = false;
  spec.x0 = 0.0;
  write_field_png(snap.string(), spec, png.string());
  expect_png(png, 640, 400);
}

TEST(FieldPlot, MissingFileIsRefusedByName) {
  Scratch dir("field_plot_missing");
  const std::string snap = (dir.path / "snap_000999.h5").string();
  const std::string what = refusal([&] { write_field_png(snap, whole_wedge(), (dir.path / "x.png").string()); });
  EXPECT_NE(what.find(snap), std::string::npos) << what;
  EXPECT_FALSE(fs::exists(dir.path / "x.png"));
}

TEST(FieldPlot, ThreeDSnapshotIsRefusedByName) {
  Scratch dir("field_plot_three_d");
  const fs::path snap = dir.path / "snap_3d.h5";
  SyntheticSnapshot o;
  o.ny = 3;
  write_snapshot(snap, o);
  const std::string what =
      refusal([&] { write_field_png(snap.string(), whole_wedge(), (dir.path / "x.png").string()); });
  EXPECT_NE(what.find(snap.string()), std::string::npos) << what;
  EXPECT_NE(what.find("3D"), std::string::npos) << what;
  EXPECT_FALSE(fs::exists(dir.path / "x.png"));
}

TEST(FieldPlot, MissingDatasetAndEmptyWindowAreRefusedByName) {
  Scratch dir("field_plot_refusals");
  const fs::path no_p = dir.path / "no_p.h5", snap = dir.path / "snap.h5";
  SyntheticSnapshot o;
  o.with_pressure = false;
  write_snapshot(no_p, o);
  write_snapshot(snap, {});
  const std::string png = (dir.path / "x.png").string();

  std::string what = refusal([&] { write_field_png(no_p.string(), whole_wedge(), png); });
  EXPECT_NE(what.find(no_p.string()), std::string::npos) << what;
  EXPECT_NE(what.find("/cells/p"), std::string::npos) << what;

  FieldPlotSpec off_grid = whole_wedge();
  off_grid.x0 = 1.0, off_grid.x1 = 2.0;  // the grid ends at |x| = 0.04 m
  what = refusal([&] { write_field_png(snap.string(), off_grid, png); });
  EXPECT_NE(what.find(snap.string()), std::string::npos) << what;
  EXPECT_NE(what.find("holds no cells"), std::string::npos) << what;

  FieldPlotSpec inside_out = whole_wedge();
  inside_out.x1 = inside_out.x0;
  EXPECT_NE(refusal([&] { write_field_png(snap.string(), inside_out, png); }).find(snap.string()), std::string::npos);
  EXPECT_FALSE(fs::exists(png));
}
