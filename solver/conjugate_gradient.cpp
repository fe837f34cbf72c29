// Argument checks of the CG pressure solves (solver/conjugate_gradient.hpp), shared by
// PressureSolver and MultigridPcg so both report a misfit the same way.
#include "solver/conjugate_gradient.hpp"

#include <stdexcept>

namespace plunge::solver {

std::string extents_string(const View3& v) {
  return "(" + std::to_string(v.extent(0)) + ", " + std::to_string(v.extent(1)) + ", " + std::to_string(v.extent(2)) +
         ")";
}

void check_cg_limits(const char* where, double rel_tol, int max_iter) {
  if (!(rel_tol >= 0) || !std::isfinite(rel_tol))
    throw std::invalid_argument(std::string(where) + ": rel_tol = " + std::to_string(rel_tol) +
                                " must be a finite number >= 0");
  if (max_iter < 0)
    throw std::invalid_argument(std::string(where) + ": max_iter = " + std::to_string(max_iter) + " must be >= 0");
}

void require_cell_extents(const char* where, const char* name, const View3& v, const int (&ext)[3]) {
  for (int d = 0; d < 3; ++d)
    if (static_cast<int>(v.extent(d)) != ext[d])
      throw std::invalid_argument(std::string(where) + ": " + name + " has extents " + extents_string(v) +
                                  ", expected the padded cell extents (" + std::to_string(ext[0]) + ", " +
                                  std::to_string(ext[1]) + ", " + std::to_string(ext[2]) + ")");
}

}  // namespace plunge::solver
