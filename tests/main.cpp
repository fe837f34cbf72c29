// The one GoogleTest main: Kokkos is initialised once around all tests (Cabana's harness).
#include <Kokkos_Core.hpp>
#include <gtest/gtest.h>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  // Listing runs no test, so Kokkos stays down: its OpenMP start-up warnings on stdout would
  // otherwise be read by gtest_discover_tests as test names.
  if (::testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();
  Kokkos::initialize(argc, argv);
  const int result = RUN_ALL_TESTS();
  Kokkos::finalize();
  return result;
}
