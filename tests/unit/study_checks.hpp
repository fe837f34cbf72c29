// The checks of the paper's two 2D studies (issue text in docs/validation.md, "The studies"), shared
// by the CI sizes (tests/unit/test_studies.cpp, 1 mm) and the `long` ones (tests/long/
// test_studies_long.cpp, 0.5 mm): each runs `plunge sweep` on a case of cases/, then `plunge
// analyze` on the sweep's folder, and reads the tables analyze wrote.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/fits.hpp"
#include "analysis/theory.hpp"
#include "tests/unit/cli_helpers.hpp"

namespace plunge::testing {

// A CSV table by column name (the header's names as written, units included).
struct CsvTable {
  std::map<std::string, std::vector<std::string>> columns;
  std::size_t rows = 0;
  double number(const std::string& column, std::size_t row) const {
    const auto it = columns.find(column);
    if (it == columns.end() || row >= it->second.size()) {
      ADD_FAILURE() << "no column " << column << " row " << row;
      return std::nan("");
    }
    return std::stod(it->second[row]);
  }
  std::string text(const std::string& column, std::size_t row) const { return columns.at(column).at(row); }
};

inline CsvTable read_csv(const std::filesystem::path& path) {
  std::istringstream in(read_text(path));
  CsvTable t;
  std::string line;
  std::vector<std::string> names;
  // RFC 4180 fields: a quoted one may hold commas ("deadrise_deg=20,asymmetry_deg=5", a point of a
  // sweep over two keys) and doubled quotes. No field of analyze's tables spans lines.
  auto split = [](const std::string& l) {
    std::vector<std::string> out(1);
    bool quoted = false;
    for (std::size_t i = 0; i < l.size(); ++i) {
      const char ch = l[i];
      if (quoted && ch == '"' && i + 1 < l.size() && l[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (ch == '"') {
        quoted = !quoted;
      } else if (ch == ',' && !quoted) {
        out.emplace_back();
      } else {
        out.back() += ch;
      }
    }
    return out;
  };
  if (std::getline(in, line)) names = split(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    for (std::size_t c = 0; c < names.size(); ++c) t.columns[names[c]].push_back(c < cells.size() ? cells[c] : "");
    ++t.rows;
  }
  return t;
}

// `plunge sweep CASE VARY -o DIR` then `plunge analyze DIR -o DIR/analysis`, both succeeding; the
// wall time of the sweep is printed for the closing notes. DIR is dir/sweep, or, when the
// environment sets PLUNGE_STUDIES_DIR, $PLUNGE_STUDIES_DIR/<case name without .toml>, which is
// kept: a sweep resumes, so the same command again skips the points it finished (a long study
// interrupted, or checked again after its run).
inline std::filesystem::path run_study(const std::filesystem::path& dir, const std::string& case_name, const std::string& vary) {
  const char* keep = std::getenv("PLUNGE_STUDIES_DIR");
  const std::filesystem::path sweep =
      keep && *keep ? std::filesystem::path(keep) / std::filesystem::path(case_name).stem() : dir / "sweep";
  const std::filesystem::path out = sweep / "analysis";
  const std::string case_file = std::string(PLUNGE_SOURCE_DIR) + "/cases/" + case_name;
  const auto start = std::chrono::steady_clock::now();
  const CliResult s = run_plunge("sweep " + case_file + " " + vary + " -o " + sweep.string(), dir / "sweep.log");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(s.status, 0) << s.output;
  std::cout << "  " << case_name << " " << vary << ": sweep " << wall << " s wall\n";
  const CliResult a = run_plunge("analyze " + sweep.string() + " -o " + out.string(), dir / "analyze.log");
  EXPECT_EQ(a.status, 0) << a.output;
  std::cout << a.output;
  return out;
}

// The symmetric v0 study (20 deg, 4.6842 kg/m): every a_zmax within `bound` of eq (1a) at its own
// v0 with gamma = 1.266; the log-log exponent of a_zmax against v0 within 2 +- 0.1; the fit's
// intercept below 5% of a_zmax at the largest v0; eq (2)'s S from the fitted slope within `bound`
// of gamma / (sqrt(M) tan(beta)) = 1.607 (kg/m)^-1/2; kappa within 0.02 of momentum theory with
// gravity at every point.
inline void check_v0_study(const std::filesystem::path& analysis_dir, double bound) {
  using namespace plunge::analysis;
  const CsvTable theory = read_csv(analysis_dir / "theory.csv");
  const CsvTable table2 = read_csv(analysis_dir / "table2.csv");
  ASSERT_GE(theory.rows, 3u);
  ASSERT_EQ(table2.rows, 1u);
  std::vector<double> log_v0, log_a;
  double a_at_largest = 0, largest_v0 = 0;
  for (std::size_t i = 0; i < theory.rows; ++i) {
    const double v0 = theory.number("v_z0[m/s]", i), a = theory.number("a_zmax[m/s2]", i);
    const double eq1a = peak_acceleration(deg_to_rad(20.0), 1.266, 4.6842, v0);
    // analyze takes gamma from the paper's fit, 1.26599 at 20 deg: 7e-6 from 1.266.
    EXPECT_NEAR(theory.number("a_zmax_eq1a[m/s2]", i) / eq1a, 1.0, 1e-5) << "analyze's eq (1a) at v0 = " << v0;
    EXPECT_NEAR(a / eq1a, 1.0, bound) << "a_zmax at v0 = " << v0;
    EXPECT_NEAR(theory.number("kappa[-]", i), theory.number("kappa_gravity[-]", i), 0.02) << "kappa at v0 = " << v0;
    log_v0.push_back(std::log(v0));
    log_a.push_back(std::log(a));
    if (v0 > largest_v0) {
      largest_v0 = v0;
      a_at_largest = a;
    }
  }
  const LinearFit loglog = fit_linear(log_v0, log_a, "log a_zmax vs log v0");
  EXPECT_NEAR(loglog.slope, 2.0, 0.1) << "the exponent of a_zmax against v0";
  EXPECT_LT(std::abs(table2.number("intercept[m/s2]", 0)), 0.05 * a_at_largest);
  const double s_theory = 1.266 / (std::sqrt(4.6842) * std::tan(deg_to_rad(20.0)));
  EXPECT_NEAR(s_theory, 1.607, 5e-4);
  EXPECT_NEAR(table2.number("S[(kg/m)^-1/2]", 0) / s_theory, 1.0, bound) << "eq (2)'s S from the slope";
  std::cout << "  log-log exponent " << loglog.slope << ", S = " << table2.number("S[(kg/m)^-1/2]", 0) << " (theory "
            << s_theory << "), S_T = " << table2.number("S_T[kg/m]", 0) << " kg/m\n";
}

// The asymmetric study (5.5 m/s, 4.6842 kg/m, heave only): each a_zmax within `bound` of eq (17a)
// with the paper's fit of gamma_bar; a_zmax smallest at beta_L = beta_R within each vertex angle;
// kappa within 0.02 of 5/6; the pile-up fit and its largest difference from the paper's printed.
inline void check_asymmetric_study(const std::filesystem::path& analysis_dir, double bound) {
  const CsvTable theory = read_csv(analysis_dir / "theory.csv");
  ASSERT_GE(theory.rows, 3u);
  std::map<std::string, std::pair<double, double>> symmetric_a;  // group by deadrise: a_zmax at asymmetry 0, least other
  for (std::size_t i = 0; i < theory.rows; ++i) {
    const std::string run = theory.text("run", i);
    const double a = theory.number("a_zmax[m/s2]", i);
    EXPECT_NEAR(a / theory.number("a_zmax_eq1a[m/s2]", i), 1.0, bound) << run << ": a_zmax against eq (17a)";
    EXPECT_NEAR(theory.number("kappa[-]", i), 5.0 / 6.0, 0.02) << run << ": kappa";
    // The run's name holds its values: "asymmetry_deg=5" or "deadrise_deg=25,asymmetry_deg=5".
    const std::size_t at = run.find("asymmetry_deg=");
    ASSERT_NE(at, std::string::npos) << run;
    const std::string family = run.substr(0, at);
    auto& [sym, least_other] = symmetric_a.try_emplace(family, std::nan(""), 1e300).first->second;
    if (std::stod(run.substr(at + 14)) == 0)
      sym = a;
    else
      least_other = std::min(least_other, a);
  }
  for (const auto& [family, v] : symmetric_a)
    EXPECT_LT(v.first, v.second) << "a_zmax is smallest at beta_L = beta_R (" << family << ")";
  const CsvTable fits = read_csv(analysis_dir / "fits.csv");
  const CsvTable summary = read_csv(analysis_dir / "summary.csv");
  for (std::size_t i = 0; i < fits.rows; ++i)
    if (fits.text("group", i) == "pile_up")
      std::cout << "  pile-up fit: gamma_bar = " << fits.text("slope", i) << " tan(beta_bar) + " << fits.text("intercept", i)
                << " (the paper: -0.3245 tan(beta_bar) + 1.3841)\n";
  for (std::size_t i = 0; i < summary.rows; ++i)
    if (summary.text("name", i) == "largest_difference_from_paper_fit")
      std::cout << "  largest difference from the paper's fit over the range run: " << summary.text("value", i) << "\n";
}

}  // namespace plunge::testing
