// PNG line and scatter plots through PLplot's C++ API and its cairo PNG driver (pngcairo).
#pragma once

#include <string>
#include <vector>

namespace plunge::analysis {

struct PlotSeries {
  enum class Style { line, dashed, points };
  std::vector<double> x, y;
  std::string label;  // legend entry; empty for none
  Style style = Style::line;
  int color = 0;      // index into a fixed palette of distinguishable colours
  double width = 2.0; // line width (lines and dashed lines)
  // Vertical error bars from y_lo to y_hi at each x (points only; empty: none).
  std::vector<double> y_lo, y_hi;
};

struct PlotSpec {
  std::string title, x_label, y_label;  // PLplot text: '#d'/'#u' start sub/superscripts
  std::vector<PlotSeries> series;
  enum class Legend { top_right, top_left, bottom_right };
  Legend legend = Legend::top_right;  // a corner the data leave free
  double y_headroom = 0.05;  // space above the data, as a fraction of their range (room for a legend)
  int width_px = 900, height_px = 640;
};

// True when PLplot has the pngcairo device (Debian: plplot-driver-cairo).
bool png_plots_available();

// Writes spec as a PNG at path. Throws std::runtime_error when pngcairo is missing, when there
// is nothing to plot, or when the file is not written.
void write_png_plot(const PlotSpec& spec, const std::string& path);

}  // namespace plunge::analysis
