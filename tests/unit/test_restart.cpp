// Restart from a checkpoint (docs/architecture.md section 6): a real `plunge run` child process,
// killed by SIGKILL at a seeded step through the test hooks of solver/simulation.cpp, then run
// again with --restart, must end bit-identical to the uninterrupted run at the same thread count:
// every field of the final checkpoint, and every history column but the wall-time ones.
// The kill points: just after a checkpoint, in the middle of an interval, the step before the
// next checkpoint, and inside a checkpoint's write (the previous checkpoint must then serve).
#include "solver/hdf5_file.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace plunge::solver;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Replaces the one occurrence of `from` in `text` (a test of the test: it must be there).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

struct Child {
  int exit_code = -1;  // the shell's: 128 + 9 for a SIGKILL
  std::string log;
};

// `plunge run CASE --output DIR [--restart]`, with `env` (NAME=value) in front.
Child plunge_run(const fs::path& case_file, const fs::path& dir, bool restart, const std::string& env = "") {
  const fs::path log = dir.string() + ".log";
  const std::string cmd = env + " " + PLUNGE_EXECUTABLE + " run " + case_file.string() + " --output " + dir.string() +
                          (restart ? " --restart" : "") + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  Child c;
  c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  c.log = read_text(log);
  return c;
}

// The steps at which the reference run wrote a snapshot, which with the default checkpoint
// interval are its checkpoint steps (step 0 aside).
std::vector<long> snapshot_steps(const fs::path& dir) {
  std::vector<long> steps;
  for (const auto& e : fs::directory_iterator(dir / "fields")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("snap_", 0) == 0) steps.push_back(std::stol(name.substr(5, 6)));
  }
  std::sort(steps.begin(), steps.end());
  return steps;
}

std::vector<std::string> history_columns(const fs::path& dir) {
  std::istringstream header(read_text(dir / "history.csv").substr(0, read_text(dir / "history.csv").find('\n')));
  std::vector<std::string> names;
  for (std::string col; std::getline(header, col, ',');) names.push_back(col.substr(0, col.find('[')));
  return names;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// Every history column but wall_*, and every dataset of the final checkpoint's cells/, faces/,
// solver/ and body/ groups: bit for bit.
void expect_identical_runs(const fs::path& ref, const fs::path& run, const std::string& label) {
  const std::vector<std::string> cols = history_columns(ref);
  ASSERT_EQ(cols, history_columns(run)) << label;
  EXPECT_EQ(read_text(ref / "history.csv").size() > 0, true);
  {
    h5::Handle a = h5::open_file_read((ref / "history.h5").string());
    h5::Handle b = h5::open_file_read((run / "history.h5").string());
    int compared = 0;
    for (const std::string& c : cols) {
      if (c.rfind("wall_", 0) == 0) continue;
      EXPECT_TRUE(same_bits(h5::read_doubles(a, "history/" + c), h5::read_doubles(b, "history/" + c)))
          << label << ": history column " << c;
      ++compared;
    }
    EXPECT_GT(compared, 40);
  }
  h5::Handle a = h5::open_file_read((ref / "checkpoint.h5").string());
  h5::Handle b = h5::open_file_read((run / "checkpoint.h5").string());
  EXPECT_EQ(h5::read_attribute(a, "step"), h5::read_attribute(b, "step")) << label;
  EXPECT_EQ(h5::read_attribute(a, "time"), h5::read_attribute(b, "time")) << label;
  std::vector<std::string> cells{"cells/alpha", "cells/p", "cells/density", "cells/viscosity", "cells/fluid_fraction"};
  if (h5::exists(a, "cells/k"))  // the k-omega model: its fields and BDF2 history
    for (const char* f : {"cells/k", "cells/omega", "cells/mu_t", "solver/tke_old", "solver/omega_old"}) cells.push_back(f);
  for (const std::string& f : cells) {
    ASSERT_TRUE(h5::exists(b, f)) << label << ": " << f;
    EXPECT_TRUE(same_bits(h5::read_doubles(a, f), h5::read_doubles(b, f))) << label << ": " << f;
  }
  const std::vector<std::string> faces{"velocity", "velocity_old", "aperture", "outlet_pressure_held"};
  for (const std::string& f : faces)
    for (const char* d : {"_x", "_y", "_z"}) {
      const std::string group = f == "outlet_pressure_held" ? "solver/" : "faces/";
      EXPECT_TRUE(same_bits(h5::read_doubles(a, group + f + d), h5::read_doubles(b, group + f + d)))
          << label << ": " << f << d;
    }
  if (h5::exists(a, "body")) {
    for (const char* f : {"position", "velocity", "attitude_wxyz", "angular_velocity", "acceleration",
                          "angular_acceleration", "force", "moment", "fluid_response"})
      EXPECT_TRUE(same_bits(h5::read_doubles(a, std::string("body/") + f), h5::read_doubles(b, std::string("body/") + f)))
          << label << ": body " << f;
  }
  EXPECT_EQ(snapshot_steps(ref), snapshot_steps(run)) << label;
}

// Runs `case_text` uninterrupted, then once per kill point: killed there, restarted, compared.
void check_restarts(const std::string& name, const std::string& case_text, bool all_kill_points) {
  const fs::path dir = fs::temp_directory_path() / ("plunge_restart_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path case_file = dir / (name + ".toml");
  std::ofstream(case_file) << case_text;
  const fs::path ref = dir / "reference";
  const Child r = plunge_run(case_file, ref, false);
  ASSERT_EQ(r.exit_code, 0) << r.log;
  const std::vector<long> snaps = snapshot_steps(ref);
  ASSERT_GE(snaps.size(), 4u) << "the case needs at least two checkpoints before its end";
  const long c1 = snaps[1], c2 = snaps[2];
  ASSERT_GE(c2 - c1, 3) << "checkpoints too close for the kill points";
  struct Kill { std::string label, env; };
  std::vector<Kill> kills{{"mid-interval", "PLUNGE_TEST_KILL_AFTER_STEP=" + std::to_string((c1 + c2) / 2)},
                          {"inside a checkpoint write", "PLUNGE_TEST_KILL_IN_CHECKPOINT=" + std::to_string(c2)}};
  if (all_kill_points) {
    kills.push_back({"just after a checkpoint", "PLUNGE_TEST_KILL_AFTER_STEP=" + std::to_string(c1)});
    kills.push_back({"just before a checkpoint", "PLUNGE_TEST_KILL_AFTER_STEP=" + std::to_string(c2 - 1)});
  }
  for (const Kill& k : kills) {
    const fs::path run = dir / ("killed_" + std::to_string(&k - kills.data()));
    const Child killed = plunge_run(case_file, run, false, k.env);
    EXPECT_EQ(killed.exit_code, 128 + 9) << k.label << ": " << killed.log;
    const Child resumed = plunge_run(case_file, run, true);
    ASSERT_EQ(resumed.exit_code, 0) << k.label << ": " << resumed.log;
    EXPECT_NE(resumed.log.find("restarted from"), std::string::npos) << resumed.log;
    // Killed inside the write of c2's checkpoint: the run goes on from c1's.
    if (k.env.find("IN_CHECKPOINT") != std::string::npos) {
      EXPECT_NE(resumed.log.find("at step " + std::to_string(c1) + ","), std::string::npos) << resumed.log;
    }
    expect_identical_runs(ref, run, name + ", killed " + k.label);
  }
  fs::remove_all(dir);
}

std::string shipped_case(const std::string& file) {
  return read_text(fs::path(PLUNGE_SOURCE_DIR) / "cases" / file);
}

}  // namespace

TEST(Restart, DamBreakKilledAnywhereEndsBitIdentical) {
  // The default case (80 x 48 cells) to 0.04 s, a checkpoint with each snapshot every 0.01 s.
  std::string text = replaced(shipped_case("default.toml"), "end = 0.2 ", "end = 0.04 ");
  check_restarts("dam_break", text, true);
}

TEST(Restart, FreeFallWedgeKilledEndsBitIdentical) {
  // cases/wedge_drop_half.toml on 1 mm cells to 1 ms after contact, a checkpoint every 0.3 ms,
  // with the k-omega model (its k^{n-1} and omega^{n-1} go into the checkpoint).
  std::string text = shipped_case("wedge_drop_half.toml");
  text = replaced(text, "model = \"laminar\"", "model = \"k_omega\"");
  text = replaced(text, "lo = 0.0\nhi = 0.05      # the wetted half-width reaches about 42 mm at 2 t*\nspacing = 0.0005",
                  "lo = 0.0\nhi = 0.05\nspacing = 0.001");
  text = replaced(text, "hi = 0.004\nspacing = 0.0005", "hi = 0.004\nspacing = 0.001");
  text = replaced(text, "end = 0.0031 ", "end = 0.00118 ");
  text = replaced(text, "snapshot_interval = 0.0005", "snapshot_interval = 0.0003");
  check_restarts("free_fall", text, false);
}

TEST(Restart, BodyFreeInSurgeHeaveAndPitchKilledEndsBitIdentical) {
  // The asymmetric wedge (20, 40) deg free in surge, heave and pitch on 2 mm cells, fixed dt, to
  // 1.5 ms after contact: the fluid response's three potentials and the body's BDF history.
  const std::string text =
      "[case]\nname = \"asymmetric_free\"\n"
      "[grid.x]\nlo = -0.2\nhi = 0.2\nstretch_ratio = 1.15\nmax_spacing = 0.02\n"
      "[[grid.x.zones]]\nlo = -0.04\nhi = 0.04\nspacing = 0.002\n"
      "[grid.y]\nlo = 0.0\nhi = 0.002\ncells = 1\n"
      "[grid.z]\nlo = -0.2\nhi = 0.1\nstretch_ratio = 1.15\nmax_spacing = 0.02\n"
      "[[grid.z.zones]]\nlo = -0.012\nhi = 0.006\nspacing = 0.002\n"
      "[water]\nlevel = 0.0\n"
      "[body]\ntype = \"asymmetric_wedge\"\nbeta_left_deg = 20.0\nbeta_right_deg = 40.0\nheight = 0.06\n"
      "mass = 4.6842\ninertia = [1.0, 0.004, 1.0]\nposition = [0.0, 0.0, 0.002]\n"
      "[motion]\nmode = \"free\"\nfree_dofs = [\"surge\", \"heave\", \"pitch\"]\nvelocity = [0.5, 0.0, -5.4982]\n"
      "[boundary]\nx_lo = \"velocity_inlet\"\nx_hi = \"velocity_inlet\"\nz_lo = \"velocity_inlet\"\n"
      "z_hi = \"pressure_outlet\"\n"
      "[time]\nend = 0.0019\ndt = 2e-5\n"
      "[solver]\nmax_outer = 6\nouter_tolerance = 1e-3\n"
      "[output]\nsnapshot_interval = 0.0004\n";
  check_restarts("free_3dof", text, false);
}

TEST(Restart, AChangedCaseIsRefusedNamingTheKeys) {
  const fs::path dir = fs::temp_directory_path() / ("plunge_restart_changed_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string text = replaced(shipped_case("default.toml"), "end = 0.2 ", "end = 0.01 ");
  std::ofstream(dir / "a.toml") << text;
  ASSERT_EQ(plunge_run(dir / "a.toml", dir / "run", false).exit_code, 0);
  // dt and a grid count changed: refused, with both keys named, and nothing of the run touched.
  std::ofstream(dir / "b.toml") << replaced(replaced(text, "dt = 1e-4", "dt = 2e-4"), "cells = 80", "cells = 81");
  const std::string before = read_text(dir / "run" / "history.csv");
  const Child refused = plunge_run(dir / "b.toml", dir / "run", true);
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.log.find("grid.x.cells, time.dt"), std::string::npos) << refused.log;
  EXPECT_EQ(read_text(dir / "run" / "history.csv"), before);
  // A later end time is allowed: the run goes on to it.
  std::ofstream(dir / "c.toml") << replaced(text, "end = 0.01 ", "end = 0.02 ");
  const Child longer = plunge_run(dir / "c.toml", dir / "run", true);
  EXPECT_EQ(longer.exit_code, 0) << longer.log;
  EXPECT_NE(longer.log.find("to t = 0.02 s"), std::string::npos) << longer.log;
  // No checkpoint: a clear message.
  const Child none = plunge_run(dir / "a.toml", dir / "empty", true);
  EXPECT_NE(none.exit_code, 0);
  EXPECT_NE(none.log.find("no checkpoint to restart from"), std::string::npos) << none.log;
  fs::remove_all(dir);
}
