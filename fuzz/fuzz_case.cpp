// libFuzzer target: the case reader (solver/case.hpp) and the grid-axis builder
// (solver/axis_spec.hpp) on arbitrary bytes. Host-only sources, no Kokkos: scripts/fuzz.sh builds
// them with clang's ASan + UBSan. What counts as a finding:
//  - any exception other than the documented ones escaping: parse_case throws CaseError only,
//    build_axis_nodes std::invalid_argument only;
//  - an allocation over 100 MB (libFuzzer's -malloc_limit_mb=100 in scripts/fuzz.sh): a case the
//    reader accepts must not make the axis builder allocate that much for one axis;
//  - axis nodes that are not finite, strictly increasing from lo to hi (a zero-width cell
//    divides by zero in every kernel);
//  - whatever ASan, UBSan or libFuzzer's timeout report.
#include "solver/axis_spec.hpp"
#include "solver/case.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

[[noreturn]] void finding(const char* axis, const std::string& what) {
  std::fprintf(stderr, "fuzz_case: grid.%s: %s\n", axis, what.c_str());
  std::abort();
}

void check_nodes(const plunge::solver::AxisSpec& a, const char* axis, const std::vector<double>& nodes) {
  if (nodes.size() < 2) finding(axis, "fewer than 2 nodes");
  if (nodes.front() != a.lo || nodes.back() != a.hi) finding(axis, "the nodes do not run from lo to hi");
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i)
    if (!std::isfinite(nodes[i]) || !(nodes[i + 1] > nodes[i])) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "cell %zu of %zu has width %.17g (nodes %.17g, %.17g)", i, nodes.size() - 1,
                    nodes[i + 1] - nodes[i], nodes[i], nodes[i + 1]);
      finding(axis, buf);
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  plunge::solver::Case c;
  try {
    c = plunge::solver::parse_case(text, "fuzz.toml");
  } catch (const plunge::solver::CaseError&) {
    return 0;  // a rejected case: the documented outcome
  }
  const char* names[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d) {
    std::vector<double> nodes;
    try {
      nodes = plunge::solver::build_axis_nodes(c.axis[d], names[d]);
    } catch (const std::invalid_argument&) {
      continue;  // documented; the reader could have said it, but a refusal is not a defect here
    }
    check_nodes(c.axis[d], names[d], nodes);
  }
  return 0;
}
