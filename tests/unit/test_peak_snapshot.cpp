// [output] snapshot_at_peak (solver/simulation.cpp, docs/case_schema.md): the fields at the step of
// the largest body acceleration after contact, found in the run's own history, written once at the
// end, and the same after a kill and a restart on either side of the peak. And its checks.
#include "solver/case.hpp"
#include "solver/hdf5_file.hpp"
#include "tests/unit/cli_helpers.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace plunge::solver;
using plunge::testing::read_text;
using plunge::testing::Scratch;

namespace {

int run(const std::string& args, const fs::path& log, const std::string& env = "") {
  return plunge::testing::run_plunge(args, log, env + " OMP_NUM_THREADS=2").status;
}

// cases/wedge_drop_half.toml on 2 mm cells to 1.8 ms (about 180 steps), a checkpoint every 0.5 ms,
// the peak of a_z.
std::string peak_case() {
  std::string text = read_text(std::string(PLUNGE_SOURCE_DIR) + "/cases/wedge_drop_half.toml");
  for (int n = 0; n < 2; ++n) text.replace(text.find("spacing = 0.0005"), 16, "spacing = 0.002");
  text.replace(text.find("end = 0.0031"), 12, "end = 0.0018");  // the peak is at 1.41 ms
  text.replace(text.find("snapshot_interval = 0.0005"), 26, "snapshot_interval = 0.001\ncheckpoint_interval = 0.0005");
  // The case asks for the peak of a_z itself (the main job draws it).
  EXPECT_NE(text.find("snapshot_at_peak = \"a_z\""), std::string::npos) << "cases/wedge_drop_half.toml lost snapshot_at_peak";
  return text;
}

// The step of the largest |az| from the first contact (z_low <= 0), from history.h5.
long history_peak_step(const fs::path& dir, double& peak) {
  h5::Handle f = h5::open_file_read((dir / "history.h5").string());
  const std::vector<double> step = h5::read_doubles(f, "history/step"), az = h5::read_doubles(f, "history/az"),
                            z_low = h5::read_doubles(f, "history/z_low");
  long best = -1;
  peak = -1;
  bool wet = false;
  for (size_t m = 0; m < az.size(); ++m) {
    wet = wet || z_low[m] <= 0;
    if (wet && std::abs(az[m]) > peak) peak = std::abs(az[m]), best = static_cast<long>(step[m]);
  }
  return best;
}

// The one snapshot in DIR/peak_a_z/fields: its step, and its alpha field.
long peak_snapshot(const fs::path& dir, std::vector<double>& alpha) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir / "peak_a_z" / "fields")) files.push_back(e.path());
  EXPECT_EQ(files.size(), 1u) << dir;
  if (files.empty()) return -1;
  h5::Handle f = h5::open_file_read(files[0].string());
  alpha = h5::read_doubles(f, "cells/alpha");
  return static_cast<long>(h5::read_attribute(f, "step").at(0));
}


}  // namespace

TEST(PeakSnapshot, FieldsAtTheLargestAccelerationAfterContactSurviveAKill) {
  Scratch dir("peak_run");
  const fs::path case_file = dir.path / "peak.toml";
  std::ofstream(case_file) << peak_case();
  const fs::path ref = dir.path / "ref";
  ASSERT_EQ(run("run " + case_file.string() + " -o " + ref.string(), dir.path / "ref.log"), 0) << read_text(dir.path / "ref.log");
  double peak = 0;
  const long step = history_peak_step(ref, peak);
  std::vector<double> alpha_ref;
  EXPECT_EQ(peak_snapshot(ref, alpha_ref), step);
  EXPECT_GT(peak, 500.0);  // the impact's peak (about 1170 m/s^2 here), not a start-up transient
  EXPECT_NE(read_text(dir.path / "ref.log").find("peak of a_z: "), std::string::npos);
  EXPECT_NE(read_text(ref / "peak_a_z" / "fields.xmf").find("snap_"), std::string::npos);
  // Killed before the peak (its last checkpoint earlier) and after it (a checkpoint between):
  // restarted, the run ends with the same snapshot, bit for bit.
  for (long kill : {step - 20, step + 20}) {
    const fs::path out = dir.path / ("kill" + std::to_string(kill));
    const std::string killed = "PLUNGE_TEST_KILL_AFTER_STEP=" + std::to_string(kill);
    EXPECT_EQ(run("run " + case_file.string() + " -o " + out.string(), dir.path / "k.log", killed), 128 + 9);
    ASSERT_EQ(run("run " + case_file.string() + " -o " + out.string() + " --restart", dir.path / "r.log"), 0)
        << read_text(dir.path / "r.log");
    std::vector<double> alpha;
    EXPECT_EQ(peak_snapshot(out, alpha), step) << "killed after step " << kill;
    EXPECT_TRUE(alpha.size() == alpha_ref.size() &&
                std::memcmp(alpha.data(), alpha_ref.data(), alpha.size() * sizeof(double)) == 0)
        << "killed after step " << kill;
  }
}

TEST(PeakSnapshot, ItsChecksNameTheKey) {
  std::string text = peak_case();
  const auto refused = [](const std::string& t, const std::string& what) {
    try {
      parse_case(t, "peak.toml");
      ADD_FAILURE() << "accepted";
    } catch (const CaseError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  std::string bad = text;
  bad.replace(bad.find("snapshot_at_peak = \"a_z\""), 24, "snapshot_at_peak = \"a_q\"");
  refused(bad, "output.snapshot_at_peak: = \"a_q\" is not one of \"a_x\"");
  std::string prescribed = text;
  prescribed.replace(prescribed.find("mode = \"free\""), 13, "mode = \"prescribed\"");
  refused(prescribed, "needs motion.mode = \"free\"");
  EXPECT_NO_THROW(parse_case(prescribed.replace(prescribed.find("snapshot_at_peak = \"a_z\""), 24,
                                                "snapshot_at_peak = \"F_z\""),
                             "peak.toml"));
}
