// A TOML document as plain C++ values, each with the line it came from: what the case reader
// (solver/case.cpp) walks. The parsing (toml++, solver/toml_tree.cpp) lives in a translation unit
// that includes no Kokkos header, so the host compiler builds it in a CUDA build too: nvcc's host
// pass fails on toml++'s templates (toml++/impl/table.h:914: '__T0' was not declared in this scope).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace plunge::solver {

struct TomlNode {
  enum class Type { string, integer, floating_point, boolean, array, table, date_time };
  Type type = Type::table;
  int line = 0;             // where the value starts in the file (1-based)
  std::string text;         // string
  std::int64_t integer = 0;  // integer
  double number = 0;        // integer or floating_point, as a double
  bool boolean = false;     // boolean
  std::vector<TomlNode> items;     // array elements; table values, in the order of `keys`
  std::vector<std::string> keys;   // table keys, in toml++'s iteration order (sorted)

  bool is_number() const { return type == Type::integer || type == Type::floating_point; }
  // The value of `key` in a table, or nullptr.
  const TomlNode* get(const std::string& key) const;
};

// A TOML syntax error: toml++'s description and the line it names.
class TomlSyntaxError : public std::runtime_error {
 public:
  TomlSyntaxError(int line, const std::string& description) : std::runtime_error(description), line(line) {}
  int line;
};

// Parses `text` (`source_name` is what toml++ reports it as); the root is a table.
TomlNode parse_toml(const std::string& text, const std::string& source_name);

}  // namespace plunge::solver
