// `plunge analyze RUN...`: peaks, fits and the shape factor over a set of runs (the paper's
// sections 3.1 and 3.2.2). Parsing only; the work is in analysis/report.hpp.
#include "cases/commands.hpp"

#include <filesystem>
#include <iostream>
#include <memory>

#include "analysis/report.hpp"
#include "solver/sweep.hpp"

namespace plunge::cli {

namespace {
// A sweep's folder (it holds sweep.toml, docs/sweeps.md) stands for its finished points, in the
// sweep's order; a point not finished is left out with a line on `err`.
std::vector<std::string> expand_sweeps(const std::vector<std::string>& runs, std::ostream& err) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  for (const std::string& r : runs) {
    const fs::path manifest = fs::path(r) / "sweep.toml";
    if (!fs::is_directory(r) || !fs::exists(manifest)) {
      out.push_back(r);
      continue;
    }
    for (const solver::SweepPoint& p : solver::read_manifest(manifest.string()).points) {
      if (p.state == solver::PointState::done)
        out.push_back((fs::path(r) / p.name).string());
      else
        err << "plunge analyze: " << r << ": point " << p.name << " is " << solver::to_string(p.state)
            << (p.message.empty() ? "" : " (" + p.message + ")") << ", left out\n";
    }
  }
  return out;
}
}  // namespace

void register_analyze(CLI::App& app) {
  auto opt = std::make_shared<analysis::AnalyzeOptions>();
  auto delta = std::make_shared<double>(0.0);
  auto no_plots = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand(
      "analyze",
      "Peak accelerations of a set of runs, their fits against v0 and the shape factor\n"
      "(docs/analysis.md). RUN is a run directory (history.h5 or history.csv), a .csv/.h5 file, or a\n"
      "sweep's folder (plunge sweep), which stands for its finished points.\n"
      "Prints a table; writes peaks.csv, fits.csv, summary.csv, theory.csv and PNG plots to --out.\n"
      "  plunge analyze runs/drop-v1 runs/drop-v2 runs/drop-v3 runs/drop-v4 --span 0.1");
  sub->add_option("runs", opt->runs, "run directories, history files or sweep folders (at least 2 runs in all)")->required();
  sub->add_option("--span", opt->peaks.smoothing.span,
                  "LOWESS span, fraction of the samples after contact (the paper: 0.03 to 0.2)")
      ->capture_default_str();
  sub->add_option("--iter", opt->peaks.smoothing.iterations, "LOWESS robustness iterations (3 to resist isolated spikes; 0 keeps a clean peak)")
      ->capture_default_str();
  sub->add_option("--delta", *delta,
                  "LOWESS delta [s]: samples within delta of a fitted one are interpolated")
      ->capture_default_str();
  sub->add_flag("--raw", opt->fit_raw_peaks, "fit the raw peaks instead of the smoothed ones");
  sub->add_option("--rho", opt->rho, "water density [kg/m^3]")->capture_default_str();
  sub->add_option("-o,--out", opt->out_dir, "output directory for CSV and PNG files")->capture_default_str();
  sub->add_flag("--no-plots", *no_plots, "write the CSV files only");
  sub->callback([opt, delta, no_plots]() {
    opt->peaks.smoothing.delta = *delta;
    opt->plots = !*no_plots;
    opt->runs = expand_sweeps(opt->runs, std::cerr);
    analysis::run_analyze(*opt, std::cout, std::cerr);
  });
}

}  // namespace plunge::cli
