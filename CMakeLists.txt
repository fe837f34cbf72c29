cmake_minimum_required(VERSION 3.16)
project(plunge VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PLUNGE_ENABLE_TESTS "Build the GoogleTest suite" ON)
option(PLUNGE_ENABLE_LONG_TESTS "Build tests/long (ctest label long) with the suite" ON)
option(PLUNGE_ENABLE_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(PLUNGE_ENABLE_KERNEL_CHECK "Build tests/cuda/all_kernels.cpp, which calls every kernel once" ON)
option(PLUNGE_SANITIZE "AddressSanitizer and UndefinedBehaviorSanitizer (float-cast-overflow too) on plunge's own code" OFF)
option(PLUNGE_WERROR "Compiler warnings are errors (CI's sanitized build sets it)" OFF)

# OpenMP threads per test (ctest's ENVIRONMENT): two, one test at a time, on CI's two cores; the
# sanitized suite runs one test per core with one thread each (scripts/test.sh --sanitize).
set(PLUNGE_TEST_ENVIRONMENT "OMP_NUM_THREADS=2;OMP_PROC_BIND=false")
if(PLUNGE_SANITIZE)
  set(PLUNGE_TEST_ENVIRONMENT "OMP_NUM_THREADS=1;OMP_PROC_BIND=false")
  # Everything this project compiles; the prebuilt Kokkos stays uninstrumented (ASan allows that).
  # Any UB report stops the program, so a test fails on it (scripts/test.sh --sanitize).
  # -O2 and line tables only (-g1): about half the compile time of -O3 -g (37.6 s against 21.4 s
  # for solver/flow_solver.cpp, session 10), which is most of this build's cost in CI.
  string(REPLACE "-O3" "-O2" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

# Kokkos >= 3.4: the OpenMP backend by default (scripts/bootstrap.sh builds one); a user's own
# CUDA/HIP Kokkos comes in through -DKokkos_ROOT=... With a CUDA Kokkos and CMAKE_CXX_COMPILER a
# host compiler, Kokkos' config sends every compile and link of a target that uses Kokkos (its
# commands carry -DKOKKOS_DEPENDENCE) through kokkos_launch_compiler to nvcc_wrapper; targets that
# don't (plunge_host, plunge_analysis) stay with the host compiler.
find_package(Kokkos 3.4 REQUIRED)

# -Wall -Wextra on every file this project compiles with the host compiler. The dependencies'
# headers come in through imported targets, so as system headers: their warnings stay out. A CUDA
# build leaves the flags out: nvcc_wrapper would hand them to nvcc's device pass, which warns on
# Kokkos' and Eigen's own code.
if(NOT Kokkos_ENABLE_CUDA AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wall> $<$<COMPILE_LANGUAGE:CXX>:-Wextra>)
  if(PLUNGE_WERROR)
    add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Werror>)
  endif()
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)

if(NOT TARGET hdf5::hdf5)
  add_library(plunge_hdf5 INTERFACE)
  target_include_directories(plunge_hdf5 INTERFACE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
  target_link_libraries(plunge_hdf5 INTERFACE ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES})
  target_compile_definitions(plunge_hdf5 INTERFACE ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
  add_library(hdf5::hdf5 ALIAS plunge_hdf5)
endif()

# kernels/: header-only Kokkos kernels and their shared types.
add_library(plunge_kernels INTERFACE)
target_include_directories(plunge_kernels INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(plunge_kernels INTERFACE Kokkos::kokkos)
add_library(plunge::kernels ALIAS plunge_kernels)

add_subdirectory(analysis)

# Host-only code (the TOML document and the case read from it, the grid axes, the divergence
# guard, STL files, sweeps): it includes no Kokkos header and links no Kokkos, so the host compiler builds
# it in a CUDA build too (nvcc's host pass fails on toml++).
set(PLUNGE_HOST_SOURCES
  ${PROJECT_SOURCE_DIR}/solver/toml_tree.cpp ${PROJECT_SOURCE_DIR}/solver/case.cpp
  ${PROJECT_SOURCE_DIR}/solver/axis_spec.cpp ${PROJECT_SOURCE_DIR}/solver/divergence_guard.cpp
  ${PROJECT_SOURCE_DIR}/solver/memory_estimate.cpp ${PROJECT_SOURCE_DIR}/solver/sweep.cpp
  ${PROJECT_SOURCE_DIR}/bodies/stl_reader.cpp)
add_library(plunge_host STATIC ${PLUNGE_HOST_SOURCES})
target_include_directories(plunge_host PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(plunge_host PUBLIC cxx_std_17)
target_link_libraries(plunge_host PRIVATE tomlplusplus::tomlplusplus)
add_library(plunge::host ALIAS plunge_host)

# solver/ and bodies/: the simulation library.
file(GLOB PLUNGE_CORE_SOURCES CONFIGURE_DEPENDS solver/*.cpp bodies/*.cpp)
list(REMOVE_ITEM PLUNGE_CORE_SOURCES ${PLUNGE_HOST_SOURCES})
add_library(plunge_core STATIC ${PLUNGE_CORE_SOURCES})
target_include_directories(plunge_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(plunge_core PUBLIC plunge_kernels plunge_host Eigen3::Eigen hdf5::hdf5)
if(Kokkos_ENABLE_CUDA)
  # Eigen is host-only here (the rigid body, the coarse multigrid solve): without this, nvcc
  # compiles Eigen's CUDA paths too and warns on every file that includes it (#20015-D).
  target_compile_definitions(plunge_core PUBLIC EIGEN_NO_CUDA)
endif()
add_library(plunge::core ALIAS plunge_core)

# The built-in default case, compiled into the program so `plunge run` needs no file.
set(PLUNGE_DEFAULT_CASE ${PROJECT_SOURCE_DIR}/cases/default.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PLUNGE_DEFAULT_CASE})
file(READ ${PLUNGE_DEFAULT_CASE} PLUNGE_DEFAULT_CASE_TEXT)
configure_file(cases/default_case.hpp.in ${PROJECT_BINARY_DIR}/generated/default_case.hpp @ONLY)

file(GLOB PLUNGE_CLI_SOURCES CONFIGURE_DEPENDS cases/*.cpp)
add_executable(plunge ${PLUNGE_CLI_SOURCES})
target_include_directories(plunge PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(plunge PRIVATE plunge_core plunge_analysis CLI11::CLI11)

if(PLUNGE_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PLUNGE_ENABLE_BENCH)
  add_subdirectory(bench)
endif()
# Every kernel of kernels/ and bodies/ called once on a tiny grid: the CUDA compile check
# (scripts/build.sh with PLUNGE_BACKEND=cuda) and, on the host backends, a test that runs it.
if(PLUNGE_ENABLE_KERNEL_CHECK)
  add_executable(plunge_all_kernels tests/cuda/all_kernels.cpp)
  target_link_libraries(plunge_all_kernels PRIVATE plunge_core)
  if(PLUNGE_ENABLE_TESTS AND NOT Kokkos_ENABLE_CUDA)
    add_test(NAME KernelCheck.AllKernelsRun COMMAND plunge_all_kernels)
    set_tests_properties(KernelCheck.AllKernelsRun PROPERTIES ENVIRONMENT "${PLUNGE_TEST_ENVIRONMENT}")
  endif()
endif()
