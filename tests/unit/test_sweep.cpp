// `plunge sweep` (solver/sweep.hpp, docs/sweeps.md): keys set in a case's text, value lists, and
// real sweeps of a tiny dam break as child processes: killed inside a point and resumed, refused
// when the case or the lists changed, a failing point reported while the others run. And the
// case key the sweeps need, [motion] v0.
#include "solver/case.hpp"
#include "solver/sweep.hpp"
#include "solver/toml_tree.hpp"
#include "tests/unit/cli_helpers.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace plunge::solver;
using plunge::testing::read_text;
using plunge::testing::run_plunge;
using plunge::testing::Scratch;
using Result = plunge::testing::CliResult;

namespace {

// The history without its wall-time columns (which differ between any two runs).
std::string history_without_wall_time(const fs::path& csv) {
  std::istringstream in(read_text(csv));
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::istringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cols.push_back(c);
    if (keep.empty())
      for (const auto& c : cols) keep.push_back(c.rfind("wall_", 0) != 0);
    for (std::size_t m = 0; m < cols.size(); ++m)
      if (m < keep.size() && keep[m]) out += cols[m] + ",";
    out += "\n";
  }
  return out;
}

// The dam break of cases/default.toml on 20 x 12 cells to 0.02 s (about 30 steps, 0.4 s), with
// a checkpoint every 5 ms.
const char* const tiny_case = R"([case]
name = "tiny"
[grid.x]
lo = 0.0
hi = 0.28575
cells = 20      # a comment that a sweep keeps
[grid.y]
lo = 0.0
hi = 0.01
cells = 1
[grid.z]
lo = 0.0
hi = 0.17145
cells = 12
[[water.boxes]]
x = [0.0, 0.05715]
z = [0.0, 0.1143]
[boundary]
z_hi = "pressure_outlet"
[time]
end = 0.02
dt = 1e-4
adaptive = true
max_courant = 0.25
dt_max = 1e-3
[output]
snapshot_interval = 0.01
checkpoint_interval = 0.005
)";


}  // namespace

TEST(Sweep, KeysAreSetInTheCaseTextAndTheRestStays) {
  const std::string base = tiny_case;
  // An existing key: its value replaced, its comment kept, nothing else touched.
  const std::string a = set_case_key(base, "grid.x.cells", "16");
  EXPECT_NE(a.find("cells = 16  # a comment that a sweep keeps"), std::string::npos) << a;
  EXPECT_EQ(parse_case(a, "a").axis[0].cells, 16);
  EXPECT_EQ(parse_case(a, "a").axis[2].cells, 12);  // grid.z.cells is another table's
  // A key its table does not have: under the table's header. A table the text does not have:
  // appended.
  const Case b = parse_case(set_case_key(base, "time.max_interface_courant", "0.2"), "b");
  EXPECT_EQ(b.time.max_interface_courant, 0.2);
  const Case c = parse_case(set_case_key(base, "fluids.gravity", "5.5"), "c");
  EXPECT_EQ(c.fluids.gravity, 5.5);
  // Strings, arrays with commas inside brackets, a bare word taken as a string.
  const SweepAxis ax = parse_vary("motion.velocity=[0, 0, -4],[0,0,-5.5]");
  ASSERT_EQ(ax.values.size(), 2u);
  EXPECT_EQ(ax.values[1], "[0,0,-5.5]");
  EXPECT_EQ(parse_vary("boundary.z_hi=pressure_outlet,\"wall_no_slip\"").values[0], "\"pressure_outlet\"");
  // What cannot be set is refused by name, not written wrong.
  EXPECT_THROW(set_case_key(base, "water.boxes.x", "[0, 1]"), SweepError);  // an array of tables
  EXPECT_THROW(set_case_key("[time]\nend = [\n 1]\n", "time.end", "2"), SweepError);  // a multi-line value
  EXPECT_THROW(set_case_key("time.end = 1\n", "time.end", "2"), SweepError);  // a dotted key at the root
  for (const char* bad : {"grid.x.cells", "cells=1,2", "grid..x=1", "grid.x.cells=1,,2", "grid.x.cells=1,1",
                          "grid.x.cells=[1,2", "body.file=a b"})
    EXPECT_THROW(parse_vary(bad), SweepError) << bad;
  try {
    parse_vary("grid.x.cells=16,16");
    FAIL();
  } catch (const SweepError& e) {
    EXPECT_NE(std::string(e.what()).find("--vary grid.x.cells=16,16: the value 16 is given twice"), std::string::npos)
        << e.what();
  }
  // Every point's case is parsed before anything runs: a value the case rejects names the point.
  try {
    sweep_points(base, "tiny.toml", {parse_vary("grid.x.cells=16,-2")});
    FAIL();
  } catch (const SweepError& e) {
    EXPECT_NE(std::string(e.what()).find("tiny.toml (sweep point cells=-2)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("grid.x.cells"), std::string::npos) << e.what();
  }
  // Folder names: by the keys' last parts, the whole key where two end alike.
  const auto pts = sweep_points(base, "t", {parse_vary("grid.x.cells=16,20"), parse_vary("grid.z.cells=10,12")});
  ASSERT_EQ(pts.size(), 4u);
  EXPECT_EQ(pts[1].name, "grid.x.cells=16,grid.z.cells=12");
  EXPECT_EQ(pts[2].name, "grid.x.cells=20,grid.z.cells=10");  // the first key slowest
}

TEST(Sweep, AKilledSweepResumesWithoutRerunningFinishedPoints) {
  // A 2 x 2 sweep killed inside its third point (after that point's step 15, past its first
  // checkpoint), then run again: the finished points are not rerun, the third restarts from its
  // checkpoint, and every point's history equals an uninterrupted sweep's.
  Scratch dir("sweep_resume");
  const fs::path case_file = dir.path / "tiny.toml";
  std::ofstream(case_file) << tiny_case;
  const std::string vary = " --vary grid.x.cells=16,20 --vary fluids.gravity=9.81,5";
  const fs::path ref = dir.path / "reference", run = dir.path / "killed";
  const Result r = run_plunge("sweep " + case_file.string() + vary + " -o " + ref.string(), dir.path / "ref.log",
                          "OMP_NUM_THREADS=1");
  ASSERT_EQ(r.status, 0) << r.output;
  const Result k = run_plunge("sweep " + case_file.string() + vary + " -o " + run.string(), dir.path / "killed.log",
                          "OMP_NUM_THREADS=1 PLUNGE_TEST_SWEEP_KILL_POINT=3 PLUNGE_TEST_SWEEP_KILL_STEP=15");
  EXPECT_EQ(k.status, 128 + 9) << "the sweep was to die (SIGKILL) with its third point:\n" << k.output;
  const SweepManifest m = read_manifest((run / "sweep.toml").string());
  ASSERT_EQ(m.points.size(), 4u);
  EXPECT_EQ(m.points[0].state, PointState::done);
  EXPECT_EQ(m.points[1].state, PointState::done);
  EXPECT_EQ(m.points[2].state, PointState::running);
  EXPECT_EQ(m.points[3].state, PointState::pending);
  const fs::path first_log = run / m.points[0].name / "log.txt";
  const std::string first = read_text(first_log);
  const Result again = run_plunge("sweep " + case_file.string() + vary + " -o " + run.string(), dir.path / "again.log",
                              "OMP_NUM_THREADS=1");
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("(2 done before)"), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("point 3/4 cells=20,gravity=9.81: restarted from its checkpoint"), std::string::npos)
      << again.output;
  EXPECT_EQ(again.output.find("point 1/4"), std::string::npos) << "a finished point ran again:\n" << again.output;
  EXPECT_EQ(read_text(first_log), first);
  for (const auto& p : read_manifest((run / "sweep.toml").string()).points) {
    EXPECT_EQ(p.state, PointState::done) << p.name;
    EXPECT_EQ(history_without_wall_time(run / p.name / "history.csv"), history_without_wall_time(ref / p.name / "history.csv"))
        << p.name;
  }
}

TEST(Sweep, AChangedSweepIsRefusedAndAFailingPointDoesNotStopTheOthers) {
  Scratch dir("sweep_refuse");
  const fs::path case_file = dir.path / "tiny.toml";
  std::ofstream(case_file) << tiny_case;
  const fs::path out = dir.path / "sweep";
  // The second point's water may not pass 0.05 m/s: the divergence guard stops it at its step 11.
  // The first still runs, and the sweep exits non-zero listing the failure.
  const std::string vary = " --vary solver.max_water_speed=444,0.05";
  const Result r = run_plunge("sweep " + case_file.string() + vary + " -o " + out.string(), dir.path / "a.log",
                          "OMP_NUM_THREADS=1");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("1 of 2 points done, 1 failed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("FAILED max_water_speed=0.05: plunge: error: run stopped at step 11"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("plunge: error: 1 sweep point failed"), std::string::npos) << r.output;
  // A changed value list, or a changed case, in the same folder: refused, saying what changed.
  const Result l = run_plunge("sweep " + case_file.string() + " --vary solver.max_water_speed=444 -o " + out.string(),
                          dir.path / "b.log");
  EXPECT_EQ(l.status, 1);
  EXPECT_NE(l.output.find("holds a different sweep: the value lists (solver.max_water_speed=444,0.05 before, "
                          "solver.max_water_speed=444 now) changed"),
            std::string::npos)
      << l.output;
  std::string changed = tiny_case;
  changed.replace(changed.find("dt = 1e-4"), 9, "dt = 2e-4");
  std::ofstream(case_file) << changed;
  const Result c = run_plunge("sweep " + case_file.string() + vary + " -o " + out.string(), dir.path / "c.log");
  EXPECT_EQ(c.status, 1);
  EXPECT_NE(c.output.find("holds a different sweep: the case file's time.dt changed"), std::string::npos) << c.output;
  // A folder that is not a sweep's is not written into.
  fs::create_directories(dir.path / "other");
  std::ofstream(dir.path / "other" / "notes.txt") << "mine";
  const Result o = run_plunge("sweep " + case_file.string() + vary + " -o " + (dir.path / "other").string(), dir.path / "d.log");
  EXPECT_EQ(o.status, 1);
  EXPECT_NE(o.output.find("exists and is not a sweep's folder"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(dir.path / "other" / "sweep.toml"));
}

TEST(CaseFile, MotionV0IsTheDownwardSpeedAtFirstContact) {
  // cases/wedge_drop_half.toml starts 1 mm above the water at 5.4982 m/s, 5.5 after the last
  // millimetre of free fall, written by hand; v0 = 5.5 gives the same start, computed.
  std::string text = read_text(std::string(PLUNGE_SOURCE_DIR) + "/cases/wedge_drop_half.toml");
  const std::string velocity = "velocity = [0.0, 0.0, -5.4982]";
  ASSERT_NE(text.find(velocity), std::string::npos);
  text.replace(text.find(velocity), velocity.size(), "v0 = 5.5");
  text.replace(text.find("end = 0.0031"), 12, "end = 2e-6");
  Scratch dir("sweep_v0");
  std::ofstream(dir.path / "v0.toml") << text;
  const Result r = run_plunge("run " + (dir.path / "v0.toml").string() + " -o " + (dir.path / "run").string(),
                          dir.path / "run.log", "OMP_NUM_THREADS=1");
  ASSERT_EQ(r.status, 0) << r.output;
  // The first history row (t = 0): the start velocity.
  std::istringstream csv(read_text(dir.path / "run" / "history.csv"));
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  std::vector<std::string> names, values;
  for (std::istringstream h(header); std::getline(h, names.emplace_back(), ',');) {
  }
  for (std::istringstream v(first); std::getline(v, values.emplace_back(), ',');) {
  }
  double vz = NAN;
  for (std::size_t m = 0; m < names.size() && m < values.size(); ++m)
    if (names[m] == "vz[m/s]") vz = std::stod(values[m]);
  // -5.4982160743, to the history's 12 significant digits.
  EXPECT_NEAR(vz, -std::sqrt(5.5 * 5.5 - 2 * 9.81 * 0.001), 1e-10);
  // The checks of the key.
  const std::string moving = "[case]\nname = \"m\"\n[grid.x]\nlo = 0\nhi = 1\ncells = 4\n[grid.y]\nlo = 0\nhi = 1\n"
                             "cells = 1\n[grid.z]\nlo = 0\nhi = 1\ncells = 4\n[water]\nlevel = 0.5\n[motion]\n";
  const Case c = parse_case(moving + "mode = \"prescribed\"\nv0 = 2\n", "m");
  ASSERT_TRUE(c.motion.v0.has_value());
  EXPECT_EQ(*c.motion.v0, 2.0);
  const auto refused = [](const std::string& t, const std::string& what) {
    try {
      parse_case(t, "v0.toml");
      ADD_FAILURE() << "accepted: " << t;
    } catch (const CaseError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused(moving + "v0 = 2\n", "motion.v0: needs mode = \"prescribed\" or \"free\"");
  refused(moving + "mode = \"prescribed\"\nv0 = -1\n", "motion.v0");
  refused(moving + "mode = \"prescribed\"\nvelocity = [0, 0, -2]\nv0 = 2\n", "and velocity's z both set the downward speed");
  std::string dry = moving;
  dry.replace(dry.find("[water]\nlevel = 0.5\n"), 20, "");
  refused(dry + "mode = \"prescribed\"\nv0 = 2\n", "needs [water] level");
}
