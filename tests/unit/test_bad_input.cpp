// Every bad input refused (issue 16): the corpus tests/data/bad_input/ (one case file per defect,
// each with the message fragment it must produce; make_corpus.py writes it) through
// `plunge run --check`, and the command-line defects. Each refusal must exit non-zero, say what
// is wrong and write nothing. --check allocates no flow fields, so the whole corpus takes seconds.
#include "solver/case.hpp"
#include "solver/memory_estimate.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path corpus = fs::path(PLUNGE_SOURCE_DIR) / "tests" / "data" / "bad_input";

struct Scratch {
  fs::path path;
  explicit Scratch(const std::string& tag)
      : path(fs::temp_directory_path() / ("plunge_bad_input_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct Result {
  int status = 0;
  std::string output;  // stdout and stderr together
};

Result run_plunge(const std::string& args, const Scratch& dir) {
  const fs::path log = dir.path / "log.txt";
  const std::string cmd = std::string("'") + PLUNGE_EXECUTABLE + "' " + args + " > '" + log.string() + "' 2>&1";
  Result r;
  r.status = std::system(cmd.c_str());
  r.output = read_file(log);
  return r;
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// A message must not echo raw bytes of a bad file: only printable ASCII, newlines and tabs.
bool printable_only(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](char c) {
    const unsigned char u = static_cast<unsigned char>(c);
    return u == '\n' || u == '\t' || (u >= 0x20 && u < 0x7f);
  });
}

std::vector<fs::path> files_in(const fs::path& dir, const std::string& extension) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == extension) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(BadInput, EveryCorpusFileIsRefusedWithItsMessage) {
  const Scratch dir("corpus");
  const std::vector<fs::path> cases = files_in(corpus, ".toml");
  // The corpus: at least 40 cases and 10 STL files, each named after its defect.
  EXPECT_GE(cases.size(), 40u);
  EXPECT_GE(files_in(corpus / "stl", ".stl").size(), 10u);
  for (const fs::path& file : cases) {
    SCOPED_TRACE(file.filename().string());
    std::string fragment = read_file(fs::path(file).replace_extension(".expect"));
    fragment = fragment.substr(0, fragment.find('\n'));
    ASSERT_FALSE(fragment.empty()) << "no .expect beside " << file;
    const fs::path out = dir.path / ("out_" + file.stem().string());
    const Result r = run_plunge("run --check " + quoted(file) + " -o " + quoted(out), dir);
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_NE(r.output.find(fragment), std::string::npos) << "expected: " << fragment << "\ngot: " << r.output;
    EXPECT_EQ(r.output.find(": ok:"), std::string::npos) << r.output;
    EXPECT_TRUE(printable_only(r.output)) << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
  // The cases the defects were made from pass, so each file is refused for its own defect; a
  // relative STL path is found from the case file's folder, whatever the working folder.
  for (const fs::path& file : files_in(corpus / "valid", ".toml")) {
    SCOPED_TRACE(file.filename().string());
    const fs::path out = dir.path / ("out_valid_" + file.stem().string());
    const Result r = run_plunge("run --check " + quoted(file) + " -o " + quoted(out), dir);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find(": ok: case"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("memory: about"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
  // `run` refuses what --check refuses, before it makes its folder: a body check (a probe off
  // the body) and an STL check (overlapping solids), both found only once the body is cut.
  for (const char* name : {"probe_off_the_body", "stl_overlapping_solids"}) {
    SCOPED_TRACE(name);
    const fs::path file = corpus / (std::string(name) + ".toml");
    std::string fragment = read_file(fs::path(file).replace_extension(".expect"));
    fragment = fragment.substr(0, fragment.find('\n'));
    const fs::path out = dir.path / (std::string("run_") + name);
    const Result r = run_plunge("run " + quoted(file) + " -o " + quoted(out), dir);
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_NE(r.output.find(fragment), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(BadInput, CliRefusesNonsense) {
  const Scratch dir("cli");
  // An unknown command is named, with the commands there are.
  Result r = run_plunge("frobnicate", dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("unknown command 'frobnicate' (the commands are run, resume, theory, analyze"),
            std::string::npos)
      << r.output;
  // An empty case name is not the default case.
  r = run_plunge("run '' -o " + quoted(dir.path / "out_empty"), dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("the case file name is empty"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.path / "out_empty"));
  r = run_plunge("resume ''", dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("the run folder is empty"), std::string::npos) << r.output;
  // A folder given as the case.
  r = run_plunge("run --check " + quoted(corpus / "valid"), dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("valid: is a folder, not a case file (it holds "), std::string::npos) << r.output;

  // theory: the pile-up fit outside its range (negative a_zmax above 76.8 deg), and angles that
  // are no wedge.
  r = run_plunge("theory --deadrise 89.999 --mass 4.6842 --v0 5.5", dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("--deadrise = 89.999 deg is outside [10, 30] deg"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("a_zmax"), std::string::npos) << r.output;
  r = run_plunge("theory --deadrise 89.999 --mass 4.6842 --v0 5.5 --pile-up 1.5", dir);
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("a_zmax = -"), std::string::npos) << r.output;
  r = run_plunge("theory --deadrise 90 --mass 4.6842 --v0 5.5 --pile-up 1.5", dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("--deadrise = 90 deg is outside (0, 90)"), std::string::npos) << r.output;

  // A grid under the cell limits whose fields exceed this machine's memory: --check says so and
  // passes; run refuses before allocating, and writes nothing.
  const fs::path huge = dir.path / "huge.toml";
  std::ofstream(huge) << "[case]\nname = \"huge\"\n[grid.x]\nlo = 0.0\nhi = 40.0\ncells = 40000\n"
                      << "[grid.y]\nlo = 0.0\nhi = 0.01\ncells = 1\n[grid.z]\nlo = 0.0\nhi = 10.0\ncells = 10000\n"
                      << "[time]\nend = 0.1\ndt = 0.01\n";
  const double need = plunge::solver::estimate_memory(plunge::solver::load_case(huge.string())).bytes;
  const double have = plunge::solver::physical_memory_bytes();
  if (have > 0 && need > have) {
    r = run_plunge("run --check " + quoted(huge) + " -o " + quoted(dir.path / "out_huge"), dir);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("`plunge run` refuses it without --force"), std::string::npos) << r.output;
    r = run_plunge("run " + quoted(huge) + " -o " + quoted(dir.path / "out_huge"), dir);
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.output.find("of memory: give larger spacings, or --force to run anyway"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir.path / "out_huge"));
  }

  // analyze: impossible options, a NaN, binary data, a case file for a run; nothing written.
  const fs::path out = dir.path / "analyze_out";
  const fs::path nan_csv = dir.path / "nan.csv", binary_csv = dir.path / "binary.csv";
  std::ofstream(nan_csv) << "t[s],z[m],vz[m/s],az[m/s2]\n0,1,-1,0\n0.1,0.9,-1,nan\n0.2,0.8,-1,0\n";
  {
    std::ofstream f(binary_csv, std::ios::binary);
    const char bytes[] = {'\x89', 'P', 'N', 'G', '\r', '\n', '\x1a', '\n', '\0', '\x01', 't', ',', 'z', '\xff'};
    f.write(bytes, sizeof bytes);
  }
  const std::string runs = quoted(nan_csv) + " " + quoted(nan_csv) + " --no-plots -o " + quoted(out);
  r = run_plunge("analyze " + runs + " --rho 0", dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("--rho = 0 kg/m^3 must be a positive density"), std::string::npos) << r.output;
  r = run_plunge("analyze " + runs + " --span 2", dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("--span = 2 is outside (0, 1]"), std::string::npos) << r.output;
  r = run_plunge("analyze " + runs, dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("nan.csv:3: column az holds"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("in row 2"), std::string::npos) << r.output;
  r = run_plunge("analyze " + quoted(binary_csv) + " " + quoted(nan_csv) + " --no-plots -o " + quoted(out), dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("binary.csv: not a CSV history: binary data"), std::string::npos) << r.output;
  EXPECT_TRUE(printable_only(r.output)) << r.output;
  r = run_plunge("analyze " + quoted(corpus / "valid" / "wedge.toml") + " " + quoted(nan_csv) + " --no-plots -o " + quoted(out),
             dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("wedge.toml: is a case file, not a run"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(BadInput, MemoryEstimateMatchesAMeasuredRun) {
  // A 64^3 box without a body (mg_pcg, line-average gravity, mass transport, laminar): `plunge
  // run` of one step peaked at 205.3 MB of resident memory against 18.9 MB for the same case on
  // 4^3 cells (/usr/bin/time -v, OpenMP build, one thread, 2026-12-18), 186.4 MB for the fields
  // (190 MB before k, omega and mu_t were allocated only with a turbulence model); the estimate
  // must stay within 5% of that.
  std::string text = "[case]\nname = \"mem\"\n[water]\nlevel = 0.5\n[time]\nend = 0.001\ndt = 0.001\n";
  for (const char* axis : {"x", "y", "z"}) text += std::string("[grid.") + axis + "]\nlo = 0.0\nhi = 1.0\ncells = 64\n";
  const plunge::solver::MemoryEstimate m = plunge::solver::estimate_memory(plunge::solver::parse_case(text, "mem"));
  EXPECT_EQ(m.padded_cells, 68.0 * 68 * 68);
  EXPECT_NEAR(m.bytes / 1e6, 186.4, 9.3) << m.breakdown;
}
