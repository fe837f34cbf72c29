// `plunge analyze`: read a set of runs, extract their peaks, fit them against v0 and compare with
// the momentum theory through the fitted shape factor (the paper's sections 3.1 and 3.2.2).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <optional>

#include "analysis/fits.hpp"
#include "analysis/peaks.hpp"
#include "analysis/study.hpp"

namespace plunge::analysis {

struct AnalyzeOptions {
  std::vector<std::string> runs;  // RUN/ directories, .csv or .h5 files
  // One per run, or none: each run's group and wedge (study.hpp). Without them the runs are one
  // group with no theory beside them.
  std::vector<RunSetup> setups;
  PeakOptions peaks;
  // The fits use the smoothed peaks (as the paper does) unless this is set.
  bool fit_raw_peaks = false;
  double rho = default_water_density;
  std::string out_dir = "analyze_out";  // CSV and PNG files go here
  bool plots = true;
};

struct AnalyzeReport {
  AnalyzeOptions options;
  std::vector<PeakResult> peaks;  // in the order of options.runs
  std::vector<std::string> groups_of;             // each run's group label
  std::vector<std::optional<WedgeSetup>> wedges;  // each run's wedge, where known
  std::vector<std::optional<RunTheory>> theory;   // beside each wedge run
  std::vector<GroupSeries> groups;                // in order of first appearance
  PileUpStudy pile_up;
  std::vector<std::string> warnings;
  std::vector<std::string> files;  // written by write_report_files
};

// Reads and fits; throws std::runtime_error for a missing run or column, or for runs that give
// nothing to compare: no group with two speeds, no two average deadrise angles, and no wedge
// run (whose theory a single run is compared with).
AnalyzeReport analyze_runs(const AnalyzeOptions& options);

// The peaks table and the fits, for the terminal.
std::string format_report(const AnalyzeReport& report);

// The CSV and Markdown tables and, when options.plots, the PNG figures named after the paper's
// (docs/analysis.md, "plunge analyze"). Records the paths in report.files.
void write_report_files(AnalyzeReport& report);

// All of `plunge analyze`: analyze_runs, the table on out, warnings on err, the files.
void run_analyze(const AnalyzeOptions& options, std::ostream& out, std::ostream& err);

}  // namespace plunge::analysis
