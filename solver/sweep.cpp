// `plunge sweep` (solver/sweep.hpp, docs/sweeps.md): the points, the manifest, the child processes.
#include "solver/sweep.hpp"

#include "solver/case.hpp"
#include "solver/printable.hpp"
#include "solver/toml_tree.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <csignal>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <thread>

namespace plunge::solver {

namespace fs = std::filesystem;

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

bool valid_key(const std::string& key) {
  if (key.empty() || key.front() == '.' || key.back() == '.' || key.find('.') == std::string::npos) return false;
  for (std::size_t m = 0; m < key.size(); ++m) {
    const char c = key[m];
    if (c == '.' && key[m + 1] == '.') return false;
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  }
  return true;
}

// The node at a dotted key of a parsed document, or nullptr.
const TomlNode* node_at(const TomlNode& root, const std::string& key) {
  const TomlNode* n = &root;
  std::size_t start = 0;
  while (n) {
    const std::size_t dot = key.find('.', start);
    n = n->get(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return n;
    start = dot + 1;
  }
  return nullptr;
}

bool same_value(const TomlNode& a, const TomlNode& b) {
  if (a.is_number() && b.is_number()) return a.number == b.number;
  if (a.type != b.type) return false;
  switch (a.type) {
    case TomlNode::Type::string: return a.text == b.text;
    case TomlNode::Type::boolean: return a.boolean == b.boolean;
    case TomlNode::Type::array:
      if (a.items.size() != b.items.size()) return false;
      for (std::size_t m = 0; m < a.items.size(); ++m)
        if (!same_value(a.items[m], b.items[m])) return false;
      return true;
    default: return false;
  }
}

// A value as TOML: as given when it parses as one, a bare word as a string.
std::string toml_value(const std::string& value, const std::string& what) {
  try {
    parse_toml("v = " + value, what);
    return value;
  } catch (const TomlSyntaxError&) {
  }
  bool word = !value.empty();
  for (char c : value) word = word && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.');
  if (!word) throw SweepError(what + ": '" + value + "' is not a TOML value (quote a string: '\"...\"')");
  return "\"" + value + "\"";
}

// The end of the value that starts at `from` in `line` (before a comment), and whether it closes on
// the line: strings and brackets are skipped over.
std::size_t value_end(const std::string& line, std::size_t from, bool& closed) {
  int depth = 0;
  closed = true;
  for (std::size_t m = from; m < line.size(); ++m) {
    const char c = line[m];
    if (c == '"' || c == '\'') {
      if (line.compare(m, 3, std::string(3, c)) == 0) {
        closed = false;  // a multi-line string
        return line.size();
      }
      std::size_t e = m + 1;
      while (e < line.size() && line[e] != c) e += (c == '"' && line[e] == '\\') ? 2 : 1;
      m = e;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == '#' && depth == 0) {
      return m;
    }
  }
  closed = depth == 0;
  return line.size();
}

// The table a header line opens ("grid.x"), "[[" for an array of tables, "" for no header.
std::string header_of(const std::string& raw) {
  const std::string line = trim(raw);
  if (line.empty() || line[0] != '[') return "";
  if (line.size() > 1 && line[1] == '[') return "[[";
  const std::size_t close = line.find(']');
  if (close == std::string::npos) return "";
  std::string name;
  for (char c : line.substr(1, close - 1))
    if (!std::isspace(static_cast<unsigned char>(c))) name += c;
  return name;
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string folder_value(const std::string& value) {
  std::string v = value;
  if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front()) v = v.substr(1, v.size() - 2);
  std::string out;
  for (char c : v) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+') ? c : '_';
  return out.empty() ? "_" : out;
}

std::string last_part(const std::string& key) { return key.substr(key.rfind('.') + 1); }

std::string joined(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

}  // namespace

SweepAxis parse_vary(const std::string& option) {
  const std::string what = "--vary " + option;
  const std::size_t eq = option.find('=');
  if (eq == std::string::npos) throw SweepError(what + ": expected KEY=V1,V2,... (for example motion.v0=2,4,6)");
  SweepAxis axis;
  axis.key = trim(option.substr(0, eq));
  if (!valid_key(axis.key))
    throw SweepError(what + ": '" + axis.key + "' is not a case key as written in a case file (table.key, such as motion.v0)");
  const std::string list = option.substr(eq + 1);
  int depth = 0;
  bool in_string = false;
  char quote_char = 0;
  std::string current;
  for (std::size_t m = 0; m <= list.size(); ++m) {
    const char c = m < list.size() ? list[m] : ',';
    if (in_string) {
      in_string = c != quote_char;
    } else if (c == '"' || c == '\'') {
      in_string = true;
      quote_char = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' && depth == 0) {
      const std::string v = trim(current);
      if (v.empty()) throw SweepError(what + ": an empty value in the list");
      axis.values.push_back(toml_value(v, what));
      current.clear();
      continue;
    }
    current += c;
  }
  if (in_string || depth != 0) throw SweepError(what + ": an unclosed string or bracket in the value list");
  for (std::size_t a = 0; a < axis.values.size(); ++a)
    for (std::size_t b = a + 1; b < axis.values.size(); ++b)
      if (axis.values[a] == axis.values[b]) throw SweepError(what + ": the value " + axis.values[a] + " is given twice");
  return axis;
}

std::string set_case_key(const std::string& text, const std::string& key, const std::string& value) {
  if (!valid_key(key)) throw SweepError("'" + key + "' is not a case key (table.key)");
  const std::string table = key.substr(0, key.rfind('.')), leaf = last_part(key);
  std::vector<std::string> lines;
  {
    std::istringstream in(text);
    std::string l;
    while (std::getline(in, l)) lines.push_back(l);
  }
  std::string section;  // the table the line belongs to ("" before the first header)
  long header = -1, found = -1;
  for (std::size_t m = 0; m < lines.size(); ++m) {
    const std::string h = header_of(lines[m]);
    if (!h.empty()) {
      section = h;
      if (h == table) header = static_cast<long>(m);
      continue;
    }
    if (section != table) continue;
    const std::string t = trim(lines[m]);
    if (t.compare(0, leaf.size(), leaf) == 0) {
      const std::string rest = trim(t.substr(leaf.size()));
      if (!rest.empty() && rest[0] == '=') found = static_cast<long>(m);
    }
  }
  if (found >= 0) {
    std::string& line = lines[static_cast<std::size_t>(found)];
    const std::size_t eq = line.find('=');
    bool closed = true;
    const std::size_t end = value_end(line, eq + 1, closed);
    if (!closed)
      throw SweepError(key + ": its value in the case file spans several lines; write it on one line to vary it");
    const std::string comment = end < line.size() ? "  " + line.substr(end) : "";
    line = line.substr(0, eq + 1) + " " + value + comment;
  } else if (header >= 0) {
    lines.insert(lines.begin() + header + 1, leaf + " = " + value);
  } else {
    lines.push_back("");
    lines.push_back("[" + table + "]");
    lines.push_back(leaf + " = " + value);
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  // The edit must have set that key and nothing else: a dotted key or an inline table elsewhere
  // in the text would leave a duplicate or a different value.
  try {
    const TomlNode root = parse_toml(out, key);
    const TomlNode* n = node_at(root, key);
    const TomlNode wanted = parse_toml("v = " + value, key);
    if (!n || !same_value(*n, *wanted.get("v"))) throw TomlSyntaxError(0, "the value did not take");
  } catch (const TomlSyntaxError& e) {
    throw SweepError(key + ": cannot set it in the case text (" + e.what() +
                     "); a sweep sets keys written under their table's [header], as in cases/*.toml");
  }
  return out;
}

const char* to_string(PointState s) {
  switch (s) {
    case PointState::pending: return "pending";
    case PointState::running: return "running";
    case PointState::done: return "done";
    default: return "failed";
  }
}

std::vector<SweepPoint> sweep_points(const std::string& case_text, const std::string& source,
                                     const std::vector<SweepAxis>& axes) {
  if (axes.empty()) throw SweepError("a sweep needs at least one --vary KEY=V1,V2,...");
  for (std::size_t a = 0; a < axes.size(); ++a)
    for (std::size_t b = a + 1; b < axes.size(); ++b)
      if (axes[a].key == axes[b].key) throw SweepError("--vary " + axes[a].key + " is given twice");
  std::vector<bool> full_name(axes.size(), false);  // where two keys end alike (grid.x.cells, grid.z.cells)
  for (std::size_t a = 0; a < axes.size(); ++a)
    for (std::size_t b = 0; b < axes.size(); ++b)
      if (a != b && last_part(axes[a].key) == last_part(axes[b].key)) full_name[a] = true;
  std::size_t count = 1;
  for (const auto& ax : axes) count *= ax.values.size();
  std::vector<SweepPoint> points;
  for (std::size_t p = 0; p < count; ++p) {
    SweepPoint pt;
    std::size_t rest = p;
    std::vector<std::size_t> pick(axes.size());
    for (std::size_t a = axes.size(); a-- > 0;) {
      pick[a] = rest % axes[a].values.size();
      rest /= axes[a].values.size();
    }
    pt.case_text = case_text;
    std::vector<std::string> parts;
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const std::string& v = axes[a].values[pick[a]];
      pt.values.push_back(v);
      pt.case_text = set_case_key(pt.case_text, axes[a].key, v);
      parts.push_back((full_name[a] ? axes[a].key : last_part(axes[a].key)) + "=" + folder_value(v));
    }
    pt.name = joined(parts, ",");
    try {
      parse_case(pt.case_text, source + " (sweep point " + pt.name + ")");
    } catch (const std::exception& e) {
      throw SweepError(e.what());
    }
    points.push_back(pt);
  }
  return points;
}

void write_manifest(const std::string& path, const SweepManifest& m) {
  std::ostringstream s;
  s << "# plunge sweep manifest: the case, the value lists and each point's state (docs/sweeps.md).\n"
    << "# Written by plunge sweep; the same command again resumes the sweep from it.\n"
    << "case_source = " << quote(m.case_source) << "\n"
    << "case_text = " << quote(m.case_text) << "\n";
  for (const auto& a : m.axes) {
    s << "\n[[axis]]\nkey = " << quote(a.key) << "\nvalues = [";
    for (std::size_t v = 0; v < a.values.size(); ++v) s << (v ? ", " : "") << quote(a.values[v]);
    s << "]\n";
  }
  for (const auto& p : m.points) {
    s << "\n[[point]]\nname = " << quote(p.name) << "\nstate = " << quote(to_string(p.state))
      << "\nwall_seconds = " << std::setprecision(6) << p.wall_seconds << "\nmessage = " << quote(p.message) << "\n";
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << s.str();
    if (!out) throw SweepError(tmp + ": cannot write the sweep's manifest");
  }
  fs::rename(tmp, path);
}

SweepManifest read_manifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SweepError(path + ": cannot read the sweep's manifest");
  std::stringstream buf;
  buf << in.rdbuf();
  TomlNode root;
  try {
    root = parse_toml(buf.str(), path);
  } catch (const TomlSyntaxError& e) {
    throw SweepError(path + ":" + std::to_string(e.line) + ": not a sweep manifest (" + e.what() + ")");
  }
  const auto text = [&](const TomlNode& t, const char* key) {
    const TomlNode* n = t.get(key);
    if (!n || n->type != TomlNode::Type::string) throw SweepError(path + ": not a sweep manifest (no " + key + ")");
    return n->text;
  };
  SweepManifest m;
  m.case_source = text(root, "case_source");
  m.case_text = text(root, "case_text");
  if (const TomlNode* axes = root.get("axis"))
    for (const TomlNode& a : axes->items) {
      SweepAxis ax;
      ax.key = text(a, "key");
      if (const TomlNode* v = a.get("values"))
        for (const TomlNode& e : v->items) ax.values.push_back(e.text);
      m.axes.push_back(ax);
    }
  if (const TomlNode* points = root.get("point"))
    for (const TomlNode& p : points->items) {
      SweepPoint pt;
      pt.name = text(p, "name");
      const std::string st = text(p, "state");
      pt.state = st == "done" ? PointState::done
                 : st == "running" ? PointState::running
                 : st == "failed" ? PointState::failed
                                  : PointState::pending;
      pt.message = text(p, "message");
      if (const TomlNode* w = p.get("wall_seconds")) pt.wall_seconds = w->number;
      m.points.push_back(pt);
    }
  // The points are the product of the axes, the first slowest (sweep_points): their values.
  std::size_t product = m.axes.empty() ? 0 : 1;
  for (const SweepAxis& a : m.axes) product *= a.values.size();
  if (product == m.points.size())
    for (std::size_t k = 0; k < m.points.size(); ++k) {
      std::size_t stride = product;
      for (const SweepAxis& a : m.axes) {
        stride /= a.values.size();
        m.points[k].values.push_back(a.values[(k / stride) % a.values.size()]);
      }
    }
  return m;
}

std::string sweep_difference(const SweepManifest& old, const std::string& case_text, const std::vector<SweepAxis>& axes) {
  std::vector<std::string> what;
  const std::vector<std::string> keys = changed_case_keys(old.case_text, case_text, "the case file", true);
  if (!keys.empty()) what.push_back("the case file's " + joined(keys, ", "));
  const auto describe = [](const std::vector<SweepAxis>& list) {
    std::vector<std::string> out;
    for (const auto& a : list) out.push_back(a.key + "=" + joined(a.values, ","));
    return joined(out, " ");
  };
  bool same_axes = old.axes.size() == axes.size();
  for (std::size_t a = 0; same_axes && a < axes.size(); ++a)
    same_axes = old.axes[a].key == axes[a].key && old.axes[a].values == axes[a].values;
  if (!same_axes) what.push_back("the value lists (" + describe(old.axes) + " before, " + describe(axes) + " now)");
  return joined(what, "; and ");
}

namespace {

// The last progress line of a point's log ("step N t T s ... ETA hh:mm:ss"), shortened, and its ETA.
std::string last_progress(const fs::path& log, double& eta) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.rfind("  step", 0) == 0) last = line;
  eta = -1;
  if (last.empty()) return "starting";
  std::istringstream s(last);
  std::string word, step, t, e;
  while (s >> word) {
    if (word == "step") s >> step;
    if (word == "t") s >> t;
    if (word == "ETA") s >> e;
  }
  int h = 0, mi = 0, se = 0;
  if (std::sscanf(e.c_str(), "%d:%d:%d", &h, &mi, &se) == 3) eta = h * 3600.0 + mi * 60.0 + se;
  return "step " + step + ", t " + t + " s";
}

// The line of a failed point's log that says why ("plunge: error: ..."), or its last line.
std::string failure_of(const fs::path& log, int status) {
  std::ifstream in(log);
  std::string line, error, last;
  while (std::getline(in, line)) {
    if (!trim(line).empty()) last = line;
    if (line.find("error:") != std::string::npos) error = line;
  }
  std::string why = !error.empty() ? trim(error) : trim(last);
  if (WIFSIGNALED(status)) why = std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + (why.empty() ? "" : "; " + why);
  return why.empty() ? "exit status " + std::to_string(WEXITSTATUS(status)) : why;
}

int total_threads(int given) {
  if (given > 0) return given;
  if (const char* env = std::getenv("OMP_NUM_THREADS")) {
    const int n = std::atoi(env);
    if (n > 0) return n;
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

long env_long(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::atol(v) : 0;
}

}  // namespace

int run_sweep(const SweepOptions& opt, std::ostream& log) {
  if (opt.jobs < 1) throw SweepError("--jobs " + std::to_string(opt.jobs) + ": give 1 or more points side by side");
  std::ifstream in(opt.case_file);
  if (opt.case_file.empty() || fs::is_directory(opt.case_file) || !in)
    throw SweepError(opt.case_file + ": cannot read the case file");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string case_text = buf.str();
  try {
    parse_case(case_text, opt.case_file);
  } catch (const std::exception& e) {
    throw SweepError(e.what());
  }
  std::vector<SweepPoint> points = sweep_points(case_text, opt.case_file, opt.axes);

  const fs::path dir(opt.dir);
  const std::string manifest_path = (dir / "sweep.toml").string();
  if (fs::exists(manifest_path)) {
    const SweepManifest old = read_manifest(manifest_path);
    const std::string diff = sweep_difference(old, case_text, opt.axes);
    if (!diff.empty())
      throw SweepError(manifest_path + ": this folder holds a different sweep: " + diff +
                       " changed. Give another folder (-o), or remove this one to start over");
    for (auto& p : points)
      for (const auto& o : old.points)
        if (o.name == p.name) {
          p.state = o.state;
          p.message = o.message;
          p.wall_seconds = o.wall_seconds;
        }
  } else if (fs::exists(dir) && !fs::is_empty(dir)) {
    throw SweepError(dir.string() + " exists and is not a sweep's folder (no sweep.toml): give another folder (-o)");
  }
  fs::create_directories(dir);
  SweepManifest manifest{opt.case_file, case_text, opt.axes, points};
  const auto save = [&]() {
    manifest.points = points;
    write_manifest(manifest_path, manifest);
  };
  save();

  const int threads = std::max(1, total_threads(opt.threads) / opt.jobs);
  const std::string exe = opt.executable.empty() ? fs::read_symlink("/proc/self/exe").string() : opt.executable;
  // Test hook (tests/unit/test_sweep.cpp): the point numbered PLUNGE_TEST_SWEEP_KILL_POINT (1-based,
  // of this sweep's order) is killed after step PLUNGE_TEST_SWEEP_KILL_STEP, and the sweep with it.
  const long kill_point = env_long("PLUNGE_TEST_SWEEP_KILL_POINT"), kill_step = env_long("PLUNGE_TEST_SWEEP_KILL_STEP");

  std::size_t done = 0, failed = 0;
  for (const auto& p : points) done += p.state == PointState::done;
  log << "plunge sweep: " << points.size() << " points of " << opt.case_file << " in " << dir.string() << " ("
      << done << " done before), " << opt.jobs << " at a time on " << threads << " thread" << (threads > 1 ? "s" : "")
      << " each\n";

  struct Running {
    std::size_t index;
    pid_t pid;
    std::chrono::steady_clock::time_point start;
  };
  std::vector<Running> running;
  std::size_t next = 0;
  const auto sweep_start = std::chrono::steady_clock::now();
  auto last_report = sweep_start;
  double finished_wall = 0;
  std::size_t finished_now = 0;
  while (true) {
    while (static_cast<int>(running.size()) < opt.jobs && next < points.size()) {
      SweepPoint& p = points[next];
      if (p.state == PointState::done) {
        ++next;
        continue;
      }
      const fs::path pdir = dir / p.name;
      fs::create_directories(pdir);
      {
        std::ofstream c(pdir / "case.toml", std::ios::trunc);
        c << p.case_text;
      }
      const bool restart = fs::exists(pdir / "checkpoint.h5");
      log << "  point " << next + 1 << "/" << points.size() << " " << p.name << ": "
          << (restart ? "restarted from its checkpoint" : "started") << " (log: " << (pdir / "log.txt").string() << ")\n";
      log.flush();
      const pid_t pid = fork();
      if (pid < 0) throw SweepError("cannot start a process for point " + p.name);
      if (pid == 0) {
        const std::string logfile = (pdir / "log.txt").string();
        std::FILE* f = std::freopen(logfile.c_str(), "a", stdout);
        if (f) dup2(fileno(stdout), fileno(stderr));
        setenv("OMP_NUM_THREADS", std::to_string(threads).c_str(), 1);
        if (kill_point > 0 && static_cast<long>(next + 1) == kill_point)
          setenv("PLUNGE_TEST_KILL_AFTER_STEP", std::to_string(kill_step > 0 ? kill_step : 3).c_str(), 1);
        const std::string casefile = (pdir / "case.toml").string(), out = pdir.string();
        std::vector<const char*> args{exe.c_str(), "run", casefile.c_str(), "-o", out.c_str()};
        if (restart) args.push_back("--restart");
        args.push_back(nullptr);
        execv(exe.c_str(), const_cast<char* const*>(args.data()));
        std::perror(("plunge sweep: cannot run " + exe).c_str());
        _exit(127);
      }
      p.state = PointState::running;
      save();
      running.push_back({next, pid, std::chrono::steady_clock::now()});
      ++next;
    }
    if (running.empty()) break;

    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    for (std::size_t r = 0; r < running.size();) {
      int status = 0;
      if (waitpid(running[r].pid, &status, WNOHANG) != running[r].pid) {
        ++r;
        continue;
      }
      SweepPoint& p = points[running[r].index];
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - running[r].start).count();
      if (kill_point > 0 && static_cast<long>(running[r].index + 1) == kill_point && WIFSIGNALED(status) &&
          WTERMSIG(status) == SIGKILL)
        std::raise(SIGKILL);  // the test hook: the whole sweep dies with its point
      p.wall_seconds = wall;
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        p.state = PointState::done;
        p.message.clear();
        ++done;
        finished_wall += wall;
        ++finished_now;
        log << "  point " << running[r].index + 1 << "/" << points.size() << " " << p.name << ": done in "
            << std::fixed << std::setprecision(1) << wall << " s\n" << std::defaultfloat;
      } else {
        p.state = PointState::failed;
        p.message = failure_of(dir / p.name / "log.txt", status);
        ++failed;
        log << "  point " << running[r].index + 1 << "/" << points.size() << " " << p.name << ": FAILED: " << p.message
            << "\n";
      }
      save();
      running.erase(running.begin() + static_cast<long>(r));
    }
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_report).count() >= opt.progress_interval && !running.empty()) {
      last_report = now;
      std::ostringstream line;
      line << "  sweep: " << done << "/" << points.size() << " done, " << failed << " failed";
      double current_eta = 0;
      for (const auto& r : running) {
        double eta = -1;
        line << " | " << points[r.index].name << ": " << last_progress(dir / points[r.index].name / "log.txt", eta);
        current_eta = std::max(current_eta, eta);
      }
      std::size_t waiting = 0;
      for (std::size_t m = next; m < points.size(); ++m) waiting += points[m].state != PointState::done;
      if (finished_now > 0 || current_eta > 0) {
        const double per_point = finished_now > 0 ? finished_wall / static_cast<double>(finished_now) : current_eta;
        line << " | sweep ETA "
             << hms(std::max(current_eta, 0.0) + per_point * std::ceil(static_cast<double>(waiting) / opt.jobs));
      }
      log << line.str() << "\n";
      log.flush();
    }
  }

  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - sweep_start).count();
  log << "plunge sweep: " << done << " of " << points.size() << " points done, " << failed << " failed, " << std::fixed
      << std::setprecision(1) << total << " s wall\n" << std::defaultfloat;
  for (const auto& p : points)
    if (p.state == PointState::failed) log << "  FAILED " << p.name << ": " << p.message << "\n";
  log << "  manifest: " << manifest_path << "\n";
  return static_cast<int>(failed);
}

}  // namespace plunge::solver
