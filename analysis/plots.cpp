// PLplot PNG plots (see plots.hpp).
#include "analysis/plots.hpp"

#include <plplot/plstream.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

namespace plunge::analysis {

namespace {

// cmap0: 0 background, 1 axes and text, then the series colours (Okabe-Ito, readable by
// colour-blind readers).
constexpr int palette_size = 10;
const PLINT palette_r[palette_size] = {255, 0, 0, 230, 0, 204, 86, 213, 240, 128};
const PLINT palette_g[palette_size] = {255, 0, 114, 159, 158, 121, 180, 94, 228, 128};
const PLINT palette_b[palette_size] = {255, 0, 178, 0, 115, 167, 233, 0, 66, 128};
constexpr int first_series_colour = 2;

PLINT series_colour(int c) {
  const int n = palette_size - first_series_colour;
  return first_series_colour + ((c % n) + n) % n;
}

// The filled-circle glyph for points, in plots and legends alike.
const char* point_glyph = "#(840)";

void axis_range(const std::vector<PlotSeries>& series, bool use_x, double headroom, double& lo,
                double& hi) {
  lo = INFINITY;
  hi = -INFINITY;
  for (const auto& s : series) {
    for (const std::vector<double>* values : {use_x ? &s.x : &s.y, use_x ? nullptr : &s.y_lo, use_x ? nullptr : &s.y_hi}) {
      if (!values) continue;
      for (double v : *values) {
        if (std::isfinite(v)) {
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
      }
    }
  }
  if (!(lo <= hi)) throw std::runtime_error("plot: no finite values to plot");
  const double span = hi > lo ? hi - lo : (lo != 0.0 ? std::abs(lo) : 1.0);
  lo -= 0.05 * span;
  hi += headroom * span;
}

}  // namespace

bool png_plots_available() {
  int ndev = 128;
  std::vector<const char*> menu(static_cast<std::size_t>(ndev)), names(static_cast<std::size_t>(ndev));
  const char** pm = menu.data();
  const char** pn = names.data();
  plgDevs(&pm, &pn, &ndev);
  for (int i = 0; i < ndev; ++i) {
    if (pn[i] && std::string(pn[i]) == "pngcairo") return true;
  }
  return false;
}

void write_png_plot(const PlotSpec& spec, const std::string& path) {
  if (!png_plots_available()) {
    throw std::runtime_error(path + ": PLplot has no pngcairo device (install plplot-driver-cairo)");
  }
  double xmin, xmax, ymin, ymax;
  axis_range(spec.series, true, 0.05, xmin, xmax);
  axis_range(spec.series, false, spec.y_headroom, ymin, ymax);

  {
    // One stream per file; its destructor ends the page and closes the file.
    auto pls = std::make_unique<plstream>();
    pls->sdev("pngcairo");
    pls->sfnam(path.c_str());
    pls->spage(0.0, 0.0, spec.width_px, spec.height_px, 0, 0);
    pls->scmap0(palette_r, palette_g, palette_b, palette_size);
    pls->init();
    pls->col0(1);
    pls->env(xmin, xmax, ymin, ymax, 0, 0);
    pls->lab(spec.x_label.c_str(), spec.y_label.c_str(), spec.title.c_str());

    std::vector<PLINT> opts, colours, line_styles, symbol_numbers, text_colours;
    std::vector<PLFLT> line_widths, symbol_scales;
    std::vector<const char*> texts, symbols;
    for (const auto& s : spec.series) {
      const std::size_t n = std::min(s.x.size(), s.y.size());
      if (n == 0) continue;
      const PLINT colour = series_colour(s.color);
      pls->col0(colour);
      const PLINT style = s.style == PlotSeries::Style::dashed ? 2 : 1;
      if (s.style == PlotSeries::Style::points) {
        pls->string(static_cast<PLINT>(n), s.x.data(), s.y.data(), point_glyph);
        if (s.y_lo.size() == n && s.y_hi.size() == n) pls->erry(static_cast<PLINT>(n), s.x.data(), s.y_lo.data(), s.y_hi.data());
      } else {
        pls->lsty(style);
        pls->width(s.width);
        pls->line(static_cast<PLINT>(n), s.x.data(), s.y.data());
        pls->lsty(1);
        pls->width(1.0);
      }
      if (!s.label.empty()) {
        opts.push_back(s.style == PlotSeries::Style::points ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE);
        colours.push_back(colour);
        line_styles.push_back(style);
        line_widths.push_back(s.width);
        symbol_numbers.push_back(1);
        symbol_scales.push_back(1.0);
        symbols.push_back(point_glyph);
        texts.push_back(s.label.c_str());
        text_colours.push_back(1);
      }
    }
    if (!texts.empty()) {
      PLFLT w = 0.0, h = 0.0;
      pls->col0(1);
      PLINT position = PL_POSITION_INSIDE;
      switch (spec.legend) {
        case PlotSpec::Legend::top_right: position |= PL_POSITION_TOP | PL_POSITION_RIGHT; break;
        case PlotSpec::Legend::top_left: position |= PL_POSITION_TOP | PL_POSITION_LEFT; break;
        case PlotSpec::Legend::bottom_right: position |= PL_POSITION_BOTTOM | PL_POSITION_RIGHT; break;
      }
      pls->legend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, position, 0.02, 0.02, 0.08,
                  0, 1, 1, 0, 0, static_cast<PLINT>(texts.size()), opts.data(), 1.0, 0.8, 2.0,
                  0.0, text_colours.data(), texts.data(), nullptr, nullptr, nullptr, nullptr,
                  colours.data(), line_styles.data(), line_widths.data(), colours.data(),
                  symbol_scales.data(), symbol_numbers.data(), symbols.data());
    }
  }
  std::error_code ec;
  if (!std::filesystem::exists(path, ec) || std::filesystem::file_size(path, ec) == 0) {
    throw std::runtime_error(path + ": PLplot did not write the PNG");
  }
}

}  // namespace plunge::analysis
