// toml++ -> TomlNode (solver/toml_tree.hpp). Host-only: includes no Kokkos header.
#include "solver/toml_tree.hpp"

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
      out.integer = n.value<std::int64_t>().value();
      out.number = n.value<double>().value();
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

TomlNode parse_toml(const std::string& text, const std::string& source_name) {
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
