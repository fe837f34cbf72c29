find_package(GTest REQUIRED)
include(GoogleTest)

# Default suite: tests/unit and tests/analysis. Validations too long for CI live in tests/long
# and carry the ctest label `long` (run them with `ctest -L long`).
file(GLOB PLUNGE_TEST_SOURCES CONFIGURE_DEPENDS unit/*.cpp analysis/*.cpp)
file(GLOB PLUNGE_LONG_TEST_SOURCES CONFIGURE_DEPENDS long/*.cpp)

function(plunge_test_executable name)
  add_executable(${name} main.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE plunge_core plunge_analysis GTest::gtest)
  target_compile_definitions(${name} PRIVATE
    PLUNGE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    PLUNGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PLUNGE_EXECUTABLE="$<TARGET_FILE:plunge>")
  add_dependencies(${name} plunge)
endfunction()

plunge_test_executable(plunge_tests ${PLUNGE_TEST_SOURCES})
gtest_discover_tests(plunge_tests
  PROPERTIES ENVIRONMENT "${PLUNGE_TEST_ENVIRONMENT}" TIMEOUT 1200
  DISCOVERY_TIMEOUT 60)

if(PLUNGE_ENABLE_LONG_TESTS AND PLUNGE_LONG_TEST_SOURCES)
  plunge_test_executable(plunge_long_tests ${PLUNGE_LONG_TEST_SOURCES})
  gtest_discover_tests(plunge_long_tests TEST_PREFIX "long."
    PROPERTIES LABELS long ENVIRONMENT "${PLUNGE_TEST_ENVIRONMENT}" TIMEOUT 7200
    DISCOVERY_TIMEOUT 60)
endif()
