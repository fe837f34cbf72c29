// `plunge analyze RUN...`: peaks, fits and the shape factor over a set of runs (the paper's
// sections 3.1 and 3.2.2). Parsing only; the work is in analysis/report.hpp.
#include "cases/commands.hpp"

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <memory>

#include "analysis/report.hpp"
#include "solver/case.hpp"
#include "solver/sweep.hpp"

namespace plunge::cli {

namespace {
namespace fs = std::filesystem;

// A run's folder: the run's own, or the folder of a history file given by path.
fs::path run_folder(const std::string& run) { return fs::is_directory(run) ? fs::path(run) : fs::path(run).parent_path(); }

// The wedge of RUN/case.toml (`plunge run` writes it), for the theory beside the run: a 2D wedge
// or asymmetric wedge at zero pitch, moving vertically. A wedge on an x_lo symmetry plane through
// its keel is half of a wedge of twice its mass (cases/wedge_drop_half.toml). Anything else, or
// no case.toml, gives no theory.
std::optional<analysis::WedgeSetup> wedge_of(const std::string& run, std::ostream& err) {
  const fs::path file = run_folder(run) / "case.toml";
  if (!fs::exists(file)) return std::nullopt;
  solver::Case c;
  try {
    c = solver::load_case(file.string());
  } catch (const std::exception& e) {
    // A case that no longer parses (a moved STL file, an older schema) leaves the run without
    // theory, not without its peaks.
    err << "plunge analyze: warning: " << e.what() << "; no theory beside " << run << "\n";
    return std::nullopt;
  }
  const solver::Body& b = c.body;
  if (c.axis[1].cells != 1 || b.pitch_deg != 0 || c.motion.mode == solver::MotionMode::fixed) return std::nullopt;
  analysis::WedgeSetup w;
  if (b.type == solver::BodyType::wedge) {
    w.beta_left = w.beta_right = analysis::deg_to_rad(b.deadrise_deg);
  } else if (b.type == solver::BodyType::asymmetric_wedge) {
    w.beta_left = analysis::deg_to_rad(b.beta_left_deg);
    w.beta_right = analysis::deg_to_rad(b.beta_right_deg);
  } else {
    return std::nullopt;
  }
  const bool half = c.boundaries.side[0] == solver::BoundaryKind::symmetry && b.position[0] == c.axis[0].lo;
  w.mass = half ? 2 * b.mass : b.mass;
  w.gravity = c.fluids.gravity;
  w.water_level = c.water.level.value_or(0.0);
  w.half = half;
  return w;
}

// The runs to analyze with their groups. A sweep's folder (it holds sweep.toml, docs/sweeps.md)
// stands for its finished points, in the sweep's order, grouped by the values of the keys varied
// besides the speed (motion.v0, motion.velocity); a point not finished is left out with a line on
// `err`. A run given by hand is grouped by its wedge (angles and mass), when its case says.
struct Expanded {
  std::vector<std::string> runs;
  std::vector<analysis::RunSetup> setups;
};
Expanded expand_runs(const std::vector<std::string>& runs, std::ostream& err) {
  Expanded out;
  for (const std::string& r : runs) {
    const fs::path manifest = fs::path(r) / "sweep.toml";
    if (!fs::is_directory(r) || !fs::exists(manifest)) {
      analysis::RunSetup s;
      s.wedge = wedge_of(r, err);
      if (s.wedge) {
        std::ostringstream label;
        label << std::setprecision(4) << analysis::rad_to_deg(s.wedge->beta_left);
        if (s.wedge->beta_right != s.wedge->beta_left) label << "/" << analysis::rad_to_deg(s.wedge->beta_right);
        label << " deg, " << s.wedge->mass << " kg/m";
        s.group = label.str();
      }
      out.runs.push_back(r);
      out.setups.push_back(s);
      continue;
    }
    const solver::SweepManifest m = solver::read_manifest(manifest.string());
    for (const solver::SweepPoint& p : m.points) {
      if (p.state != solver::PointState::done) {
        err << "plunge analyze: " << r << ": point " << p.name << " is " << solver::to_string(p.state)
            << (p.message.empty() ? "" : " (" + p.message + ")") << ", left out\n";
        continue;
      }
      analysis::RunSetup s;
      for (std::size_t a = 0; a < m.axes.size() && a < p.values.size(); ++a) {
        const std::string& key = m.axes[a].key;
        if (key == "motion.v0" || key == "motion.velocity") continue;
        s.group += (s.group.empty() ? "" : ",") + key.substr(key.rfind('.') + 1) + "=" + p.values[a];
      }
      out.runs.push_back((fs::path(r) / p.name).string());
      s.wedge = wedge_of(out.runs.back(), err);
      out.setups.push_back(s);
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
    Expanded e = expand_runs(opt->runs, std::cerr);
    opt->runs = std::move(e.runs);
    opt->setups = std::move(e.setups);
    analysis::run_analyze(*opt, std::cout, std::cerr);
  });
}

}  // namespace plunge::cli
