// `plunge sweep`: one case run over the product of value lists given for some of its keys
// (docs/sweeps.md). Each point is a `plunge run` of its own case text in its own folder; a
// manifest (sweep.toml) holds the case text, the lists and each point's state, so the same command
// again skips the finished points and restarts an interrupted one from its checkpoint. Host-only:
// includes no Kokkos header (the points run as child processes).
#pragma once

#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace plunge::solver {

// A sweep's input that cannot be run: a malformed --vary, a key the case cannot take, a changed
// case or value list against the folder's manifest. The message names the option, key or file.
class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One --vary KEY=V1,V2,...: KEY as written in the case file (table.key, table.sub.key), values as
// TOML values (a bare word is taken as a string; commas inside [ ] stay with their value).
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};
SweepAxis parse_vary(const std::string& option);

// `text` with `key` (table.key) set to the TOML value `value`: the key's line in its table is
// rewritten, or added under the table's header, or the table is appended. Comments and the rest
// of the text stay as they are. Throws SweepError for a key in an array of tables, a key given as
// a dotted key or inline table in the text, or a multi-line value there.
std::string set_case_key(const std::string& text, const std::string& key, const std::string& value);

enum class PointState { pending, running, done, failed };
const char* to_string(PointState s);

struct SweepPoint {
  std::string name;                 // its folder: key=value pairs by the keys' last parts, comma-joined
  std::vector<std::string> values;  // one per axis
  std::string case_text;
  PointState state = PointState::pending;
  std::string message;              // why it failed
  double wall_seconds = 0;          // of its last finished run
};

// The product of the axes' values, the first axis slowest. Each point's case text is parsed: a
// value the case rejects is a SweepError naming the point and the case's own message.
std::vector<SweepPoint> sweep_points(const std::string& case_text, const std::string& source,
                                     const std::vector<SweepAxis>& axes);

struct SweepManifest {
  std::string case_source;  // the case file as given
  std::string case_text;
  std::vector<SweepAxis> axes;
  std::vector<SweepPoint> points;
};
// Written to a temporary file and renamed over `path`, so a kill leaves the old or the new one.
void write_manifest(const std::string& path, const SweepManifest& m);
SweepManifest read_manifest(const std::string& path);

// Empty when `old` (a folder's manifest) is the same sweep as (case_text, axes); else what
// changed, for the refusal: the case keys that differ, or the axes.
std::string sweep_difference(const SweepManifest& old, const std::string& case_text, const std::vector<SweepAxis>& axes);

struct SweepOptions {
  std::string case_file;
  std::vector<SweepAxis> axes;
  std::string dir;        // the sweep's folder
  int jobs = 1;           // points run side by side
  int threads = 0;        // threads in all (0: OMP_NUM_THREADS, else the machine's), divided among the jobs
  std::string executable;  // the plunge program that runs a point (default /proc/self/exe)
  double progress_interval = 10;  // s between progress lines
};

// Runs (or resumes) the sweep; returns the number of failed points. Progress and the summary go
// to `log`. Throws SweepError for input it refuses before running anything.
int run_sweep(const SweepOptions& options, std::ostream& log);

}  // namespace plunge::solver
