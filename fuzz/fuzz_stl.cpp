// libFuzzer target: the STL reader (bodies/stl_reader.hpp) on arbitrary bytes. read_stl takes a
// path and its parsers are private to bodies/stl_reader.cpp, so each input is written to one
// temporary file per process (removed at exit) and read back through the public entry point: the
// reader is fuzzed exactly as `plunge run` calls it. Findings: any exception other than StlError
// escaping, and whatever ASan, UBSan or libFuzzer's timeout and memory limits report.
#include "bodies/stl_reader.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <fcntl.h>
#include <unistd.h>

namespace {

std::string stl_path;
int stl_fd = -1;

void remove_temporary() {
  if (!stl_path.empty()) unlink(stl_path.c_str());
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("TMPDIR");
  std::string pattern = std::string(dir && *dir ? dir : "/tmp") + "/plunge-fuzz-stl-XXXXXX";
  stl_fd = mkstemp(pattern.data());
  if (stl_fd < 0) {
    std::perror("fuzz_stl: mkstemp");
    std::exit(2);
  }
  stl_path = pattern;
  std::atexit(remove_temporary);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (ftruncate(stl_fd, 0) != 0 || pwrite(stl_fd, data, size, 0) != static_cast<ssize_t>(size)) {
    std::perror("fuzz_stl: writing the temporary STL file");
    std::exit(2);
  }
  try {
    const plunge::bodies::TriangleMesh mesh = plunge::bodies::read_stl(stl_path);
    // What the body set-up does next with a mesh (ASan checks the indices it follows).
    volatile double volume = plunge::bodies::enclosed_volume(mesh);
    (void)volume;
  } catch (const plunge::bodies::StlError&) {
  }
  return 0;
}
