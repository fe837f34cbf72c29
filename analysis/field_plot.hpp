// A PNG of one 2D field snapshot (fields/snap_NNNNNN.h5, or the one in a run's peak_<name>/
// folder): pressure, free surface and body in the inertial frame, through PLplot's pngcairo device.
#pragma once

#include <string>

namespace plunge::analysis {

struct FieldPlotSpec {
  std::string title;                       // PLplot text: '#d'/'#u' start sub/superscripts
  double x0 = 0, x1 = 0, z0 = 0, z1 = 0;   // window [x0, x1] x [z0, z1], inertial frame [m]
  // A half-domain case (symmetry plane at grid x = 0, cells at x >= 0) drawn whole: the cells
  // mirrored into x < 0.
  bool mirror_x = false;
  int width_px = 1000, height_px = 700;
};

// Writes a PNG of the snapshot at snapshot_h5: the pressure as filled colour contours in the
// water (alpha >= 0.5) with a colour bar in kPa, the air white, the free surface as the
// alpha = 0.5 contour, the body (fluid_fraction < 0.5) grey, at the grid's pose of that instant,
// over spec's window at equal scales in x and z. Throws std::runtime_error naming the file for a
// missing or unreadable file, a missing dataset or attribute, a 3D snapshot (more than one cell
// in y), a window that is empty or holds no cells, or when PLplot cannot write the PNG.
void write_field_png(const std::string& snapshot_h5, const FieldPlotSpec& spec, const std::string& png_path);

}  // namespace plunge::analysis
