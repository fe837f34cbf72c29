// Helpers of the tests that run the built `plunge` program as a child process
// (tests/unit/test_sweep.cpp, test_peak_snapshot.cpp): a scratch folder, a file's text, and a
// command line with its exit status and output.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace plunge::testing {

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A fresh folder under the temporary directory (tag and process id in its name), removed at the end.
struct Scratch {
  std::filesystem::path path;
  explicit Scratch(const std::string& tag)
      : path(std::filesystem::temp_directory_path() / ("plunge_" + tag + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

struct CliResult {
  int status = -1;  // the shell's exit status: 128 + 9 for a SIGKILL
  std::string output;  // stdout and stderr
};

// `env plunge args`, its output to `log` and returned.
inline CliResult run_plunge(const std::string& args, const std::filesystem::path& log, const std::string& env = "") {
  const std::string cmd = env + " '" + PLUNGE_EXECUTABLE + "' " + args + " > '" + log.string() + "' 2>&1";
  const int s = std::system(cmd.c_str());
  return {WIFEXITED(s) ? WEXITSTATUS(s) : -1, read_text(log)};
}

}  // namespace plunge::testing
