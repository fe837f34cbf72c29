// The paper's 2D studies at 0.5 mm (label `long`): the full speed set of the symmetric study and
// two vertex angles of the asymmetric one, with the bounds of 5% (tests/unit/study_checks.hpp).
//   ./tests/plunge_long_tests --gtest_filter='StudiesLong.*'
// (the symmetric study takes about 20 min on 2 cores, the asymmetric one about 50 min). With
// PLUNGE_STUDIES_DIR=DIR the sweeps are kept in DIR/<case name> and resume there.
#include <gtest/gtest.h>

#include "tests/unit/cli_helpers.hpp"
#include "tests/unit/study_checks.hpp"

using namespace plunge::testing;

TEST(StudiesLong, SymmetricWedgeV0StudyAtHalfAMillimetre) {
  Scratch dir("studies_v0_long");
  check_v0_study(run_study(dir.path, "wedge_v0_study_fine.toml", "--vary motion.v0=2,3,4,5,6"), 0.05);
}

TEST(StudiesLong, AsymmetricWedgeStudyAtHalfAMillimetre) {
  Scratch dir("studies_asymmetric_long");
  check_asymmetric_study(run_study(dir.path, "asymmetric_wedge_study_fine.toml",
                                   "--vary body.deadrise_deg=20,25 --vary body.asymmetry_deg=0,5,10"),
                         0.05);
}
