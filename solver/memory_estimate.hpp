// How much memory a run of a case takes, before anything is allocated: `plunge run --check`
// prints it and `plunge run` refuses a case whose estimate exceeds the machine's physical memory
// (unless --force), instead of swapping or being killed an hour later. Host-only (no Kokkos
// header): it counts from the case alone.
#pragma once

#include "solver/case.hpp"

#include <string>

namespace plunge::solver {

struct MemoryEstimate {
  long cells[3] = {0, 0, 0};  // interior cells per axis
  double padded_cells = 0;    // cells with the ghost layers
  double bytes = 0;           // the whole run's fields and workspaces, at their peak
  double doubles_per_cell = 0;  // bytes / 8 / padded_cells
  std::string breakdown;      // "FlowFields 17, flow solver 33, ..." in doubles per padded cell
};

// The fields a run of `c` holds, counted from the code that allocates them (memory_estimate.cpp
// lists each one). Throws std::invalid_argument for an axis that cannot be built.
MemoryEstimate estimate_memory(const Case& c);

// This machine's physical memory [bytes] (sysconf), or 0 when unknown.
double physical_memory_bytes();

// "1.23 GB".
std::string format_bytes(double bytes);

}  // namespace plunge::solver
