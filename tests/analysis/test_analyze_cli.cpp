// `plunge analyze` end to end on synthetic runs (reading CSV and HDF5, peaks, fits, files), its
// errors, and the `plunge theory` command through the built executable.
#include <gtest/gtest.h>

#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "analysis/history.hpp"
#include "analysis/logvinovich.hpp"
#include "analysis/report.hpp"
#include "analysis/theory.hpp"
#include "synthetic_history.hpp"
#include "tests/unit/study_checks.hpp"

using namespace plunge::analysis;
using plunge::analysis::testing::SyntheticWedge;
using plunge::analysis::testing::make_history;
namespace fs = std::filesystem;

namespace {

// A fresh scratch directory per test, removed at the end.
struct ScratchDir {
  fs::path path;
  explicit ScratchDir(const std::string& tag) {
    path = fs::temp_directory_path() / ("plunge_test_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

// Four runs of the same wedge at v0 = 1..4 m/s, in RUN/history.csv form.
std::vector<std::string> write_runs(const ScratchDir& dir, double noise_fraction) {
  std::vector<std::string> runs;
  for (double v0 : {1.0, 2.0, 3.0, 4.0}) {
    SyntheticWedge w;
    w.v0 = v0;
    // Keep about 1000 samples after contact at every speed: the impact time scales as 1/v0.
    w.dt = 1e-5 * 5.5 / v0;
    w.t_contact = 0.0123 * 5.5 / v0 + 0.3 * w.dt;
    w.t_end = w.t_contact + 0.012 * 5.5 / v0;
    w.az_noise = noise_fraction * peak_acceleration(deg_to_rad(w.beta_deg), w.gamma, w.mass, v0);
    w.seed = static_cast<unsigned>(v0 * 17);
    const std::string run = dir / ("v" + std::to_string(static_cast<int>(v0)));
    fs::create_directories(run);
    write_history_csv(make_history(w), run + "/history.csv");
    runs.push_back(run);
  }
  return runs;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void write_h5_history(const RunHistory& h, const std::string& path, bool variable_length_units) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t group = H5Gcreate2(file, "/history", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  struct Col {
    const char* name;
    const char* unit;
    const std::vector<double>* v;
  };
  const Col cols[] = {{"t", "s", &h.t},          {"z", "m", &h.z},        {"vz", "m/s", &h.vz},
                      {"az", "m/s2", &h.az},     {"ax", "m/s2", &h.ax},   {"theta", "deg", &h.theta},
                      {"vx", "m/s", &h.vx},      {"z_low", "m", &h.z_low}};
  for (const auto& c : cols) {
    const hsize_t n = c.v->size();
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t dset = H5Dcreate2(group, c.name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(dset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.v->data());
    const hid_t str = H5Tcopy(H5T_C_S1);
    const hid_t scalar = H5Screate(H5S_SCALAR);
    if (variable_length_units) {
      H5Tset_size(str, H5T_VARIABLE);
      const hid_t attr = H5Acreate2(dset, "unit", str, scalar, H5P_DEFAULT, H5P_DEFAULT);
      const char* u = c.unit;
      H5Awrite(attr, str, &u);
      H5Aclose(attr);
    } else {
      H5Tset_size(str, std::string(c.unit).size());
      const hid_t attr = H5Acreate2(dset, "unit", str, scalar, H5P_DEFAULT, H5P_DEFAULT);
      H5Awrite(attr, str, c.unit);
      H5Aclose(attr);
    }
    H5Sclose(scalar);
    H5Tclose(str);
    H5Dclose(dset);
    H5Sclose(space);
  }
  H5Gclose(group);
  H5Fclose(file);
}

#ifdef PLUNGE_EXECUTABLE
struct CommandResult {
  int status;
  std::string out, err;
};
CommandResult run_plunge(const std::string& args, const ScratchDir& dir) {
  const std::string out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string("\"") + PLUNGE_EXECUTABLE + "\" " + args + " >\"" + out + "\" 2>\"" + err + "\"";
  const int status = std::system(cmd.c_str());
  return {status, read_file(out), read_file(err)};
}
#endif

}  // namespace

TEST(AnalyzeCli, RecoversShapeFactorOfSyntheticRuns) {
  // Noise-free momentum-theory runs of one wedge at v0 = 1..4: the a_zmax slope must give that
  // wedge's S_T = M tan^2(beta)/gamma^2. Raw peaks are within ~1e-4 of eq (1) (sampling, see
  // Peaks.RawPeakOfExactHistory), so S_T within 1e-3 and the fit's intercept within 1e-3 of the
  // largest a_zmax; z* and kappa RMSE against theory within the same sampling error (1e-4 m is
  // 1/120 of z*; 1e-3 of kappa). Smoothed peaks carry the LOWESS bias (~0.5%): S_T within 2%.
  ScratchDir dir("analyze_synthetic");
  AnalyzeOptions o;
  o.runs = write_runs(dir, 0.0);
  o.fit_raw_peaks = true;
  o.plots = false;
  const SyntheticWedge w;
  const double s_t = shape_factor_table2(deg_to_rad(w.beta_deg), w.gamma, w.mass);
  const AnalyzeReport raw = analyze_runs(o);
  ASSERT_EQ(raw.peaks.size(), 4u);
  EXPECT_NEAR(raw.groups.at(0).fits.shape_factor_st / s_t, 1.0, 1e-3);
  EXPECT_NEAR(raw.groups.at(0).fits.az_vs_v0sq.intercept / raw.peaks.back().raw.a_zmax, 0.0, 1e-3);
  EXPECT_LT(raw.groups.at(0).fits.rmse_z_star, 1e-4);
  EXPECT_LT(raw.groups.at(0).fits.rmse_kappa, 1e-3);
  EXPECT_GT(raw.groups.at(0).fits.az_vs_v0sq.r2, 0.9999);
  o.fit_raw_peaks = false;
  const AnalyzeReport smooth = analyze_runs(o);
  EXPECT_NEAR(smooth.groups.at(0).fits.shape_factor_st / s_t, 1.0, 0.02);
  const std::string table = format_report(smooth);
  EXPECT_NE(table.find("S_T = "), std::string::npos) << table;
  EXPECT_NE(table.find("v4"), std::string::npos) << table;
}

TEST(AnalyzeCli, WritesCsvAndPngFiles) {
  // The files the command promises, with one row per run, and PNG signatures on the plots.
  ScratchDir dir("analyze_files");
  AnalyzeOptions o;
  o.runs = write_runs(dir, 0.02);
  o.out_dir = dir / "out";
  std::ostringstream out, err;
  run_analyze(o, out, err);
  const std::string peaks = read_file(o.out_dir + "/peaks.csv");
  EXPECT_EQ(std::count(peaks.begin(), peaks.end(), '\n'), 5) << peaks;
  EXPECT_EQ(peaks.rfind("run,group,source,t_contact[s],v_z0[m/s],raw_a_zmax[m/s2]", 0), 0u) << peaks;
  for (const char* f : {"fits.csv", "summary.csv", "theory.csv"}) {
    EXPECT_TRUE(fs::exists(o.out_dir + "/" + f)) << f;
  }
  EXPECT_NE(read_file(o.out_dir + "/summary.csv").find("shape_factor_ST,"), std::string::npos);
  for (const char* png : {"fig3a_az_history.png", "fig3b_azmax_vs_v0sq.png", "fig4a_tstar_vs_inv_v0.png",
                          "fig4b_zstar_vs_v0.png", "fig4c_vzstar_vs_v0.png", "fig4d_kappa_vs_v0.png"}) {
    const std::string bytes = read_file(o.out_dir + "/" + png);
    ASSERT_GT(bytes.size(), 1000u) << png;
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << png;
  }
  EXPECT_NE(out.str().find("wrote"), std::string::npos);
}

#ifdef PLUNGE_EXECUTABLE
TEST(AnalyzeCli, ASweepFolderStandsForItsFinishedPoints) {
  // A sweep's folder (plunge sweep, docs/sweeps.md): its manifest lists five points, four done
  // (the synthetic runs v1..v4) and one failed. `plunge analyze FOLDER` analyses the four, in the
  // manifest's order, exactly as when they are given by hand, and says which point it left out.
  ScratchDir dir("analyze_sweep");
  const std::vector<std::string> runs = write_runs(dir, 0.02);
  std::string manifest = "case_source = \"x.toml\"\ncase_text = \"\"\n[[axis]]\nkey = \"motion.v0\"\n"
                         "values = [\"1\", \"2\", \"3\", \"4\", \"5\"]\n";
  for (const char* p : {"v1", "v2", "v3", "v4"})
    manifest += std::string("[[point]]\nname = \"") + p + "\"\nstate = \"done\"\nwall_seconds = 1\nmessage = \"\"\n";
  manifest += "[[point]]\nname = \"v5\"\nstate = \"failed\"\nwall_seconds = 1\nmessage = \"diverged\"\n";
  std::ofstream(dir / "sweep.toml") << manifest;
  const CommandResult by_hand = run_plunge("analyze " + runs[0] + " " + runs[1] + " " + runs[2] + " " + runs[3] +
                                               " -o " + (dir / "hand") + " --no-plots",
                                           dir);
  ASSERT_EQ(by_hand.status, 0) << by_hand.err;
  const CommandResult sweep = run_plunge("analyze " + dir.path.string() + " -o " + (dir / "sweep") + " --no-plots", dir);
  ASSERT_EQ(sweep.status, 0) << sweep.err;
  EXPECT_NE(sweep.err.find("point v5 is failed (diverged), left out"), std::string::npos) << sweep.err;
  for (const char* f : {"peaks.csv", "fits.csv", "summary.csv", "theory.csv"})
    EXPECT_EQ(read_file(dir / ("sweep/" + std::string(f))), read_file(dir / ("hand/" + std::string(f)))) << f;
}
#endif

TEST(AnalyzeCli, ReadsHdf5History) {
  // history.h5 written with the HDF5 C API (fixed- and variable-length unit strings) must read
  // back to the same doubles as the history it was made from (exact: binary doubles), and a
  // run directory with both files reads the .h5 (unless the CSV holds more rows: next test).
  ScratchDir dir("analyze_h5");
  SyntheticWedge w;
  const RunHistory h = make_history(w);
  for (bool vlen : {false, true}) {
    const std::string run = dir / (vlen ? "vlen" : "fixed");
    fs::create_directories(run);
    write_h5_history(h, run + "/history.h5", vlen);
    {
      std::ofstream bad(run + "/history.csv");
      bad << "t[s],junk\n0,1\n";  // must not be read when history.h5 is there
    }
    const ColumnTable table = read_columns_h5(run + "/history.h5");
    ASSERT_GE(table.find("az"), 0);
    EXPECT_EQ(table.units[static_cast<std::size_t>(table.find("az"))], "m/s2");
    EXPECT_EQ(table.units[static_cast<std::size_t>(table.find("theta"))], "deg");
    const RunHistory g = read_history(run);
    EXPECT_EQ(g.t, h.t);
    EXPECT_EQ(g.az, h.az);
    EXPECT_EQ(g.z_low, h.z_low);
    EXPECT_EQ(g.theta, h.theta);
    EXPECT_TRUE(g.wy_dot.empty());
  }
}

TEST(AnalyzeCli, AKilledRunsLongerCsvWinsOverItsHdf5) {
  // A killed run: history.csv (flushed every row) holds more rows than history.h5 (rewritten at
  // snapshots and checkpoints). The run directory reads as the CSV's rows.
  ScratchDir dir("analyze_killed");
  SyntheticWedge w;
  const RunHistory h = make_history(w);
  RunHistory first = h;
  const std::size_t n = 5;
  for (auto* v : {&first.t, &first.x, &first.z, &first.theta, &first.vx, &first.vz, &first.ax, &first.az, &first.wy_dot,
                  &first.z_low})
    if (v->size() > n) v->resize(n);
  const std::string run = dir / "killed";
  fs::create_directories(run);
  write_h5_history(first, run + "/history.h5", false);
  write_history_csv(h, run + "/history.csv");
  const RunHistory g = read_history(run);
  EXPECT_EQ(g.t.size(), h.t.size());
  EXPECT_NE(g.source.find("history.csv"), std::string::npos) << g.source;
}

TEST(AnalyzeCli, CsvColumnsMatchByNameBeforeTheUnit) {
  // Columns in any order, with extra solver columns, theta in radians: matched by base name,
  // theta converted to degrees (1e-12).
  ScratchDir dir("analyze_columns");
  const std::string path = dir / "run.csv";
  {
    std::ofstream f(path);
    f << "# written by a test\n";
    f << "cg_iterations[-], az[m/s2], t[s], theta[rad], vz[m/s], z[m]\n";
    f << "12, 0, 0.0, 0.1, -2, 0.5\n13, 5, 0.001, 0.1, -1.9, 0.498\n";
  }
  const RunHistory h = read_history(path);
  EXPECT_EQ(h.t, (std::vector<double>{0.0, 0.001}));
  EXPECT_EQ(h.az, (std::vector<double>{0.0, 5.0}));
  EXPECT_NEAR(h.theta[0], 0.1 * 180.0 / pi, 1e-12);
  EXPECT_TRUE(h.z_low.empty());
}

TEST(AnalyzeCli, BadInputIsAClearError) {
  ScratchDir dir("analyze_errors");
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  AnalyzeOptions o;
  o.plots = false;
  o.out_dir = dir / "out";
  // A run that does not exist.
  o.runs = {dir / "nowhere"};
  EXPECT_NE(message([&] { analyze_runs(o); }).find("nowhere: no such run"), std::string::npos);
  // A CSV without az.
  const std::string no_az = dir / "no_az.csv";
  {
    std::ofstream f(no_az);
    f << "t[s],z[m],vz[m/s]\n0,1,-1\n0.1,0.9,-1\n";
  }
  o.runs = {no_az};
  EXPECT_NE(message([&] { analyze_runs(o); }).find("missing column 'az'"), std::string::npos);
  // A non-number.
  const std::string bad = dir / "bad.csv";
  {
    std::ofstream f(bad);
    f << "t[s],z[m],vz[m/s],az[m/s2]\n0,1,-1,0\n0.1,abc,-1,0\n";
  }
  o.runs = {bad};
  EXPECT_NE(message([&] { analyze_runs(o); }).find("bad.csv:3: column z holds 'abc'"), std::string::npos);
  // One run is too few for a fit.
  o.runs = {write_runs(dir, 0.0).front()};
  EXPECT_NE(message([&] { analyze_runs(o); }).find("at least 2 runs"), std::string::npos);
}

TEST(AnalyzeCli, TheoryCommandPrintsBothForms) {
#ifndef PLUNGE_EXECUTABLE
  GTEST_SKIP() << "PLUNGE_EXECUTABLE is not defined in this build";
#else
  ScratchDir dir("cli_theory");
  const auto sym = run_plunge("theory --deadrise 30 --mass 4.6842 --v0 5.5 --pile-up 1.1967", dir);
  EXPECT_EQ(sym.status, 0) << sym.err;
  for (const char* line : {"beta_bar = 30 deg\n", "gamma = 1.1967 -\n", "vz_star = 4.58333 m/s\n",
                           "rho = 998.2 kg/m^3\n"}) {
    EXPECT_NE(sym.out.find(line), std::string::npos) << line << " in\n" << sym.out;
  }
  for (const char* name : {"a_zmax = ", "z_star = ", "t_star = ", "shape_factor_S = ", "shape_factor_ST = "}) {
    EXPECT_NE(sym.out.find(name), std::string::npos) << name;
  }
  const auto asym = run_plunge("theory --deadrise-left 20 --deadrise-right 40 --mass 4.6842 --v0 5.5 --json", dir);
  EXPECT_EQ(asym.status, 0) << asym.err;
  EXPECT_EQ(asym.out.front(), '{') << asym.out;
  EXPECT_NE(asym.out.find("\"gamma_source\": \"paper_fit\""), std::string::npos) << asym.out;
  // Outside the fit's range the fit is no prediction (it falls below 1 at 49.8 deg): refused
  // without a pile-up coefficient, evaluated with one.
  const auto wide = run_plunge("theory --deadrise 55 --mass 4.6842 --v0 5.5", dir);
  EXPECT_NE(wide.status, 0);
  EXPECT_NE(wide.err.find("outside [10, 30] deg"), std::string::npos) << wide.err;
  EXPECT_EQ(wide.out.find("a_zmax"), std::string::npos) << wide.out;
  const auto given = run_plunge("theory --deadrise 55 --mass 4.6842 --v0 5.5 --pile-up 1.2", dir);
  EXPECT_EQ(given.status, 0) << given.err;
#endif
}

TEST(AnalyzeCli, TheoryCommandIntegratesTheModifiedLogvinovichModel) {
#ifndef PLUNGE_EXECUTABLE
  GTEST_SKIP() << "PLUNGE_EXECUTABLE is not defined in this build";
#else
  // The command prints the library's peak (analysis/logvinovich.hpp) to 6 digits.
  ScratchDir dir("cli_theory_mlm");
  const auto r = run_plunge("theory --deadrise 20 --mass 4.6842 --v0 5.5 --model logvinovich", dir);
  EXPECT_EQ(r.status, 0) << r.err;
  const LogvinovichPeak p = logvinovich_peak(deg_to_rad(20), 4.6842, 5.5, default_water_density);
  char line[64];
  std::snprintf(line, sizeof line, "a_zmax = %.6g m/s^2\n", p.a_zmax);
  EXPECT_NE(r.out.find("model = logvinovich\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(line), std::string::npos) << line << " in\n" << r.out;
  // No pile-up coefficient (the model wets Wagner's width), no asymmetric wedge, no unknown model.
  for (const char* bad : {"theory --deadrise 20 --mass 4.6842 --v0 5.5 --model logvinovich --pile-up 1.2",
                          "theory --deadrise-left 20 --deadrise-right 40 --mass 4.6842 --v0 5.5 --model logvinovich",
                          "theory --deadrise 20 --mass 4.6842 --v0 5.5 --model wagner",
                          "theory --deadrise 20 --mass -1 --v0 5.5 --model logvinovich"}) {
    const auto e = run_plunge(bad, dir);
    EXPECT_NE(e.status, 0) << bad;
    EXPECT_EQ(e.out.find("a_zmax"), std::string::npos) << bad << "\n" << e.out;
    EXPECT_FALSE(e.err.empty()) << bad;
  }
#endif
}

TEST(AnalyzeCli, CommandsRejectBadInputWithNonZeroExit) {
#ifndef PLUNGE_EXECUTABLE
  GTEST_SKIP() << "PLUNGE_EXECUTABLE is not defined in this build";
#else
  ScratchDir dir("cli_errors");
  const auto mixed = run_plunge("theory --deadrise 30 --deadrise-left 20 --deadrise-right 40 --mass 1 --v0 1", dir);
  EXPECT_NE(mixed.status, 0);
  EXPECT_NE(mixed.err.find("not both forms"), std::string::npos) << mixed.err;
  const auto half = run_plunge("theory --deadrise-left 20 --mass 1 --v0 1", dir);
  EXPECT_NE(half.status, 0);
  EXPECT_NE(half.err.find("needs both"), std::string::npos) << half.err;
  const auto missing = run_plunge("analyze " + (dir / "nowhere") + " --no-plots -o " + (dir / "out"), dir);
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.err.find("no such run"), std::string::npos) << missing.err;
#endif
}

namespace {
// Noise-free momentum-theory runs (no gravity in the entry) written as CSV, with their setups.
std::string write_run(const ScratchDir& dir, const std::string& name, const SyntheticWedge& w) {
  const std::string run = dir / name;
  fs::create_directories(run);
  write_history_csv(make_history(w), run + "/history.csv");
  return run;
}

// The options of the study tests: raw peaks (the synthetic runs are noise-free), no plots.
AnalyzeOptions study_options(const ScratchDir& dir) {
  AnalyzeOptions o;
  o.fit_raw_peaks = true;
  o.plots = false;
  o.out_dir = dir / "out";
  return o;
}

// One synthetic wedge run in group `group`, its deadrise angles beta_left and beta_right [deg].
void add_wedge_run(AnalyzeOptions& o, const ScratchDir& dir, const std::string& name, const SyntheticWedge& w,
                   const std::string& group, double beta_left, double beta_right) {
  o.runs.push_back(write_run(dir, name, w));
  RunSetup s;
  s.group = group;
  s.wedge = WedgeSetup{deg_to_rad(beta_left), deg_to_rad(beta_right), w.mass, 0.0, 0.0, false};
  o.setups.push_back(s);
}
}  // namespace

TEST(AnalyzeStudy, GroupsAreFittedApart) {
  // Two wedges (masses 4.6842 and 9.3684 kg/m) at three speeds each, in one call: two groups,
  // each fit recovering its own S_T = M tan^2(beta)/gamma^2 from raw peaks (sampling error
  // 1e-3, as in RecoversShapeFactorOfSyntheticRuns), and Table 2 written with a row each.
  ScratchDir dir("analyze_groups");
  AnalyzeOptions o = study_options(dir);
  for (double mass : {4.6842, 9.3684})
    for (double v0 : {2.0, 4.0, 6.0}) {
      SyntheticWedge w;
      w.mass = mass;
      w.v0 = v0;
      w.with_ax = false;
      add_wedge_run(o, dir, "m" + std::to_string(int(mass)) + "_v" + std::to_string(int(v0)), w,
                    "mass=" + std::to_string(mass), w.beta_deg, w.beta_deg);
    }
  AnalyzeReport r = analyze_runs(o);
  ASSERT_EQ(r.groups.size(), 2u);
  for (const GroupSeries& g : r.groups) {
    ASSERT_TRUE(g.fitted) << g.label;
    ASSERT_EQ(g.runs.size(), 3u);
    const double mass = r.wedges[g.runs[0]]->mass;
    EXPECT_NEAR(g.fits.shape_factor_st / shape_factor_table2(deg_to_rad(30.0), 1.1967, mass), 1.0, 1e-3) << g.label;
  }
  EXPECT_FALSE(r.pile_up.present);  // one angle
  write_report_files(r);
  const std::string md = read_file(o.out_dir + "/table2.md");
  EXPECT_NE(md.find("| mass=4.684200 | 3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| mass=9.368400 | 3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("S_T [kg/m] (the paper's S)"), std::string::npos) << md;
}

TEST(AnalyzeStudy, PileUpOfTheoryRunsIsThePapersFitAndTheLowessBiasIsMeasured) {
  // Asymmetric wedges of one vertex angle (beta_L + beta_R = 40 deg) whose histories are momentum
  // theory with beta_bar (eq 15) and the paper's gamma_bar: eq (16) of their raw peaks gives the
  // paper's fit back (sampling error 1e-4 of the peak: 1e-3 on gamma_bar), and a_zmax is
  // smallest at beta_L = beta_R. The LOWESS bias that analyze reports is the smoothing's error
  // on the peak of the same theory sampled as the run, so on these runs it must equal the actual
  // error of the smoothed peak (to 1e-4), and it is below 1% at span 0.1 on a record that ends at
  // 2.5 t* after contact, as the studies' cases do ([time] end_at_depth). The bias grows with the
  // record's length, since the span is a fraction of its samples: 1.8 to 3.3% on these runs'
  // default 12 ms (5 t*).
  ScratchDir dir("analyze_pile_up");
  AnalyzeOptions o = study_options(dir);
  const double pairs[3][2] = {{20, 20}, {15, 25}, {10, 30}};
  for (const auto& p : pairs) {
    const double bb = average_deadrise(deg_to_rad(p[0]), deg_to_rad(p[1]));
    SyntheticWedge w;
    w.beta_deg = rad_to_deg(bb);
    w.gamma = paper_pile_up_fit(bb);
    w.with_ax = false;
    w.t_end = w.t_contact + 2.5 * time_at_peak(bb, w.gamma, w.mass, w.v0);
    add_wedge_run(o, dir, "b" + std::to_string(int(p[0])), w, "beta_left_deg=" + std::to_string(int(p[0])), p[0], p[1]);
  }
  const AnalyzeReport r = analyze_runs(o);
  ASSERT_TRUE(r.pile_up.present);
  EXPECT_NEAR(r.pile_up.fit.slope, paper_pile_up_fit_slope, 5e-3);
  EXPECT_NEAR(r.pile_up.fit.intercept, paper_pile_up_fit_intercept, 2e-3);
  EXPECT_LT(r.pile_up.largest_difference, 1e-3);
  EXPECT_LT(r.peaks[0].raw.a_zmax, r.peaks[1].raw.a_zmax);
  EXPECT_LT(r.peaks[1].raw.a_zmax, r.peaks[2].raw.a_zmax);
  for (std::size_t i = 0; i < 3; ++i) {
    const RunTheory& t = *r.theory[i];
    const double actual = r.peaks[i].smoothed.a_zmax / t.a_zmax - 1.0;
    EXPECT_NEAR(t.lowess_bias, actual, 1e-4) << i;
    EXPECT_LT(std::abs(t.lowess_bias), 0.01) << i;
    EXPECT_NEAR(r.peaks[i].raw.a_zmax / t.a_zmax, 1.0, 1e-3) << i;
  }
  AnalyzeOptions one = o;
  one.runs = {o.runs[0]};
  one.setups = {o.setups[0]};
  const AnalyzeReport single = analyze_runs(one);  // one wedge run: compared with theory, no fits
  EXPECT_FALSE(single.groups[0].fitted);
  EXPECT_NE(format_report(single).find("momentum theory beside the wedge runs"), std::string::npos);
}

TEST(AnalyzeStudy, NamesWithCommasAreQuotedInTheTables) {
  // A sweep over two keys names its points "k1=v1,k2=v2", and its groups too: the tables quote
  // such fields (RFC 4180), so every column stays where its header says (the long asymmetric
  // study's tables had run and group spill over four columns).
  ScratchDir dir("analyze_commas");
  AnalyzeOptions o = study_options(dir);
  for (double v0 : {2.0, 4.0}) {
    SyntheticWedge w;
    w.v0 = v0;
    w.with_ax = false;
    add_wedge_run(o, dir, "deadrise_deg=30,v0=" + std::to_string(int(v0)), w, "deadrise_deg=30,mass=4.6842", 30, 30);
  }
  AnalyzeReport r = analyze_runs(o);
  write_report_files(r);
  for (const char* table : {"peaks.csv", "theory.csv"}) {
    const plunge::testing::CsvTable t = plunge::testing::read_csv(fs::path(o.out_dir) / table);
    ASSERT_EQ(t.rows, 2u) << table;
    EXPECT_EQ(t.text("run", 1), "deadrise_deg=30,v0=4") << table;
    EXPECT_EQ(t.text("group", 1), "deadrise_deg=30,mass=4.6842") << table;
    EXPECT_NEAR(t.number("v_z0[m/s]", 1), 4.0, 1e-3) << table;
  }
  const plunge::testing::CsvTable fits = plunge::testing::read_csv(fs::path(o.out_dir) / "fits.csv");
  EXPECT_EQ(fits.text("group", 0), "deadrise_deg=30,mass=4.6842");
  EXPECT_EQ(fits.text("fit", 0), "a_zmax_vs_v0sq");
  const plunge::testing::CsvTable summary = plunge::testing::read_csv(fs::path(o.out_dir) / "summary.csv");
  EXPECT_EQ(summary.text("group", 0), "deadrise_deg=30,mass=4.6842");
  EXPECT_EQ(summary.text("name", 0), "rho");
  EXPECT_EQ(summary.text("unit", 0), "kg/m^3");
  const plunge::testing::CsvTable table2 = plunge::testing::read_csv(fs::path(o.out_dir) / "table2.csv");
  ASSERT_EQ(table2.rows, 1u);
  EXPECT_EQ(table2.text("group", 0), "deadrise_deg=30,mass=4.6842");
  EXPECT_EQ(table2.number("runs", 0), 2.0);
  EXPECT_GT(table2.number("S_T[kg/m]", 0), 0.0);
}
