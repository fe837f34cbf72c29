// The paper's 2D studies end to end at the CI size (1 mm cells): `plunge sweep` over a case of
// cases/, `plunge analyze` on the sweep's folder, the checks of tests/unit/study_checks.hpp. And a
// tiny sweep that produces every figure and table, killed inside its third point and resumed.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/unit/cli_helpers.hpp"
#include "tests/unit/study_checks.hpp"

namespace fs = std::filesystem;
using namespace plunge::testing;

namespace {
// cases/wedge_v0_study.toml on 4 mm cells (0.02 m at most), checkpoints every 0.5 ms: about 90
// steps and a second a point.
std::string tiny_wedge_case() {
  std::string text = read_text(fs::path(PLUNGE_SOURCE_DIR) / "cases" / "wedge_v0_study.toml");
  for (std::size_t at; (at = text.find("spacing = 0.001\n")) != std::string::npos;) text.replace(at, 16, "spacing = 0.004\n");
  for (std::size_t at; (at = text.find("max_spacing = 0.01\n")) != std::string::npos;) text.replace(at, 19, "max_spacing = 0.02\n");
  return text;
}
}  // namespace

TEST(Studies, ATinySweepKilledInItsThirdPointGivesTheSameTables) {
  // 2 x 2 points (deadrise 20 and 25 deg, v0 3 and 5 m/s): two groups fitted against v0 and two
  // average deadrise angles, so analyze writes every table and figure. Killed after step 40 of
  // its third point (past that point's first checkpoint), run again: the finished points are not
  // rerun and every CSV table of analyze is byte-equal to an uninterrupted sweep's.
  Scratch dir("studies_tiny");
  const fs::path case_file = dir.path / "tiny.toml";
  std::ofstream(case_file) << tiny_wedge_case();
  const std::string vary = " --vary body.deadrise_deg=20,25 --vary motion.v0=3,5";
  const CliResult r = run_plunge("sweep " + case_file.string() + vary + " -o " + (dir.path / "reference").string(),
                                 dir.path / "ref.log", "OMP_NUM_THREADS=1");
  ASSERT_EQ(r.status, 0) << r.output;
  const CliResult k = run_plunge("sweep " + case_file.string() + vary + " -o " + (dir.path / "killed").string(),
                                 dir.path / "killed.log",
                                 "OMP_NUM_THREADS=1 PLUNGE_TEST_SWEEP_KILL_POINT=3 PLUNGE_TEST_SWEEP_KILL_STEP=40");
  ASSERT_EQ(k.status, 128 + 9) << "the sweep was to die (SIGKILL) with its third point:\n" << k.output;
  const std::string first_log = read_text(dir.path / "killed" / "deadrise_deg=20,v0=3" / "log.txt");
  const CliResult again = run_plunge("sweep " + case_file.string() + vary + " -o " + (dir.path / "killed").string(),
                                     dir.path / "again.log", "OMP_NUM_THREADS=1");
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("restarted from its checkpoint"), std::string::npos) << again.output;
  EXPECT_EQ(again.output.find("point 1/4"), std::string::npos) << "a finished point ran again:\n" << again.output;
  EXPECT_EQ(read_text(dir.path / "killed" / "deadrise_deg=20,v0=3" / "log.txt"), first_log);
  // Analyzed from inside each folder, so that the paths the tables hold are the same.
  for (const char* which : {"reference", "killed"}) {
    const CliResult a = run_plunge("analyze . -o analysis", dir.path / (std::string(which) + "_analyze.log"),
                                   "cd '" + (dir.path / which).string() + "' &&");
    ASSERT_EQ(a.status, 0) << a.output;
  }
  const fs::path ref = dir.path / "reference" / "analysis", got = dir.path / "killed" / "analysis";
  for (const char* table : {"peaks.csv", "fits.csv", "summary.csv", "theory.csv", "table2.csv", "table2.md"}) {
    ASSERT_TRUE(fs::exists(ref / table)) << table;
    EXPECT_EQ(read_text(got / table), read_text(ref / table)) << table;
  }
  EXPECT_EQ(read_csv(ref / "table2.csv").rows, 2u);  // a row per deadrise
  for (const char* figure : {"fig3a_az_history.png", "fig3b_azmax_vs_v0sq.png", "fig4a_tstar_vs_inv_v0.png",
                             "fig4b_zstar_vs_v0.png", "fig4c_vzstar_vs_v0.png", "fig4d_kappa_vs_v0.png",
                             "fig12_az_history.png", "fig14a_gamma_vs_beta.png", "fig14b_gamma_bar_vs_tan_beta_bar.png",
                             "fig15a_azmax_vs_beta_bar.png", "fig15b_kappa_vs_beta_bar.png", "fig15c_tstar_vs_beta_bar.png",
                             "fig15d_zstar_vs_beta_bar.png"}) {
    const std::string png = read_text(got / figure);
    EXPECT_GT(png.size(), 1000u) << figure;
    EXPECT_EQ(png.substr(0, 4), "\x89PNG") << figure;
  }
}

TEST(Studies, SymmetricWedgeV0StudyAtOneMillimetre) {
  // cases/wedge_v0_study.toml at v0 = 2, 4, 6 m/s; bounds of 10% at 1 mm (study_checks.hpp).
  Scratch dir("studies_v0");
  check_v0_study(run_study(dir.path, "wedge_v0_study.toml", "--vary motion.v0=2,4,6"), 0.10);
}

TEST(Studies, AsymmetricWedgeStudyAtOneMillimetre) {
  // cases/asymmetric_wedge_study.toml: (20, 20), (15, 25), (10, 30) deg at 5.5 m/s; 10% at 1 mm.
  Scratch dir("studies_asymmetric");
  check_asymmetric_study(run_study(dir.path, "asymmetric_wedge_study.toml", "--vary body.asymmetry_deg=0,5,10"), 0.10);
}
