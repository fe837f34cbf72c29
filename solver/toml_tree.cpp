// toml++ -> TomlNode (solver/toml_tree.hpp). Host-only: includes no Kokkos header.
#include "solver/toml_tree.hpp"

#include <cctype>
#include <string>

#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

namespace plunge::solver {

namespace {

TomlNode convert(const toml::node& n) {
  TomlNode out;
  out.line = static_cast<int>(n.source().begin.line);
  switch (n.type()) {
    case toml::node_type::string:
      out.type = TomlNode::Type::string;
      out.text = n.value<std::string>().value();
      break;
    case toml::node_type::integer:
      out.type = TomlNode::Type::integer;
      // As a double by a cast: toml++'s value<double>() is empty for an integer that a double
      // cannot hold exactly (above 2^53), which would escape as std::bad_optional_access.
      out.integer = n.as_integer()->get();
      out.number = static_cast<double>(out.integer);
      break;
    case toml::node_type::floating_point:
      out.type = TomlNode::Type::floating_point;
      out.number = n.value<double>().value();
      break;
    case toml::node_type::boolean:
      out.type = TomlNode::Type::boolean;
      out.boolean = n.value<bool>().value();
      break;
    case toml::node_type::array:
      out.type = TomlNode::Type::array;
      for (const toml::node& e : *n.as_array()) out.items.push_back(convert(e));
      break;
    case toml::node_type::table:
      out.type = TomlNode::Type::table;
      for (auto&& [k, v] : *n.as_table()) {
        out.keys.emplace_back(k.str());
        out.items.push_back(convert(v));
      }
      break;
    default:
      out.type = TomlNode::Type::date_time;
      break;
  }
  return out;
}

}  // namespace

const TomlNode* TomlNode::get(const std::string& key) const {
  if (type != Type::table) return nullptr;
  for (std::size_t m = 0; m < keys.size(); ++m)
    if (keys[m] == key) return &items[m];
  return nullptr;
}

namespace {
// toml++ recurses once per dotted key part and per nested array or inline table, so a deep
// enough document overflows the stack (a table header of 40000 dotted parts, found by
// fuzz/fuzz_case.cpp); so does convert() above. A case file needs a few levels: more than
// max_depth is refused before parsing, naming the line.
constexpr int max_depth = 64;
void check_depth(const std::string& text) {
  int line = 1, depth = 0, dots = 0;
  char quote = 0;
  bool comment = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      dots = 0;
      comment = false;
      continue;  // inside a multi-line string the quote stays open
    }
    if (comment) continue;
    if (quote) {
      if (c == '\\' && quote == '"') ++i;
      else if (c == quote) quote = 0;
      continue;
    }
    if (c == '#') comment = true;
    else if (c == '"' || c == '\'') quote = c;
    else if (c == '[' || c == '{') ++depth;
    else if (c == ']' || c == '}') depth = depth > 0 ? depth - 1 : 0;
    else if (c == '.' && !(i > 0 && std::isdigit(static_cast<unsigned char>(text[i - 1])))) ++dots;
    if (depth > max_depth || dots > max_depth)
      throw TomlSyntaxError(line, "nested or dotted more than " + std::to_string(max_depth) +
                                      " levels deep (a case file needs a few)");
  }
}
}  // namespace

TomlNode parse_toml(const std::string& text, const std::string& source_name) {
  check_depth(text);
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw TomlSyntaxError(static_cast<int>(e.source().begin.line), std::string(e.description()));
  }
  TomlNode out = convert(root);
  out.line = 1;
  return out;
}

}  // namespace plunge::solver
