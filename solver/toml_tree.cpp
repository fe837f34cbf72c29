// toml++ -> TomlNode (solver/toml_tree.hpp). Host-only: includes no Kokkos header.
#include "solver/toml_tree.hpp"

#include "solver/printable.hpp"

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
// What toml++ 3.3 cannot be trusted with is refused before it parses, naming the line:
//  - depth: toml++ recurses once per dotted key part and per nested array or inline table, so a
//    deep enough document overflows the stack (a table header of 40000 dotted parts, found by
//    fuzz/fuzz_case.cpp); so does convert() above. A case file needs a few levels: more than
//    max_depth is refused.
//  - non-ASCII text: toml++ asks whether a non-ASCII character is Unicode whitespace, and its
//    table for U+00A1 to U+0499 (and others) ends in __builtin_unreachable, undefined behaviour in
//    its release build too (fuzz/fuzz_case.cpp, session 10: "0.0" followed by U+03E4). Where it
//    asks depends on its parser's state (after a value, after a malformed string or date, ...),
//    which this scan cannot follow exactly. So non-ASCII text is allowed in comments only, and
//    toml++ gets the text with those bytes blanked (one space per byte, so columns and line
//    numbers stay): whatever toml++ makes of a line, it never sees a non-ASCII byte. Anywhere
//    else, strings included, a non-ASCII byte is refused (TOML allows none outside strings and
//    comments; a case needs none in its strings: names are ASCII).
// Strings are followed as pairs of quotes (a triple-quote delimiter is three of them), which is
// all these checks need: a quote mistaken for a string's end can only refuse a file or blank a
// comment byte, never hand toml++ a non-ASCII byte.
constexpr int max_depth = 64;
std::string check_before_parsing(const std::string& text) {
  std::string out = text;
  int line = 1, depth = 0, dots = 0;
  char quote = 0;
  bool comment = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      dots = 0;
      comment = escaped = false;
      continue;  // inside a multi-line string the quote stays open
    }
    if (comment) {
      if (static_cast<unsigned char>(c) >= 0x80) out[i] = ' ';
      continue;
    }
    const auto lead = static_cast<unsigned char>(c);
    if (lead >= 0x80) {
      const std::size_t bytes = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC0 ? 2 : 1;  // UTF-8
      throw TomlSyntaxError(line, "a non-ASCII character (" + printable(text.substr(i, bytes)) + ")" +
                                      (quote ? " in a string" : " outside a comment") +
                                      ": a case file may hold non-ASCII text in comments only" +
                                      (quote ? " (in a string, write it as a \\uXXXX escape)" : ""));
    }
    if (quote) {
      if (escaped) escaped = false;
      else if (c == '\\' && quote == '"') escaped = true;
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
  return out;
}
}  // namespace

TomlNode parse_toml(const std::string& text, const std::string& source_name) {
  const std::string checked = check_before_parsing(text);
  toml::table root;
  try {
    root = toml::parse(checked, source_name);
  } catch (const toml::parse_error& e) {
    throw TomlSyntaxError(static_cast<int>(e.source().begin.line), std::string(e.description()));
  }
  TomlNode out = convert(root);
  out.line = 1;
  return out;
}

}  // namespace plunge::solver
