#include "io/toml_reader.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace stigmergy {

std::string where(const std::string& file, const toml::node& node) {
  const auto& src = node.source();
  if (src.begin.line == 0) return file;
  return fmt::format("{}:{}", file, src.begin.line);
}

std::string show(const toml::node& node) {
  if (auto v = node.as_floating_point()) return fmt::format("{}", v->get());
  if (auto v = node.as_integer()) return fmt::format("{}", v->get());
  if (auto v = node.as_string()) return fmt::format("\"{}\"", v->get());
  if (auto v = node.as_boolean()) return v->get() ? "true" : "false";
  if (node.is_table()) return "a table";
  if (node.is_array()) return "an array";
  return "a date or time";
}

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(Problem{path, "", "", std::filesystem::exists(path, ec) ? "not a regular file" : "no such file"});
  // Far beyond any scenario, network or experiment file (a few KB): refuse rather than read gigabytes.
  constexpr std::uintmax_t kMaxBytes = 16u << 20;
  if (std::filesystem::file_size(path, ec) > kMaxBytes && !ec)
    throw InputError(Problem{path, "", "", "is larger than 16 MiB: not a scenario, network or experiment file"});
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(Problem{path, "", "", "cannot be read"});
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

toml::table parse_toml_text(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    std::string what(e.description());
    throw InputError(Problem{fmt::format("{}:{}:{}", source, b.line, b.column), "", "", "TOML syntax error: " + what});
  }
}

toml::table parse_toml_file(const std::string& path) { return parse_toml_text(read_text_file(path), path); }

const toml::node* TomlReader::find(const char* key) {
  known_.insert(key);
  return table_.get(key);
}

namespace {
// A node made in memory (an override) has no line: rethrow_with_lines adds the override's own.
std::string line_note(const toml::node& node) {
  const auto line = node.source().begin.line;
  return line > 0 ? fmt::format(" (line {})", line) : std::string();
}
}  // namespace

void TomlReader::bad(const char* k, const toml::node& node, const std::string& allowed) {
  problems_.add(key(k), show(node), allowed + line_note(node));
}

void TomlReader::read(const char* k, double& out) {
  const toml::node* n = find(k);
  if (!n) return;
  if (auto f = n->as_floating_point()) out = f->get();
  else if (auto i = n->as_integer()) out = static_cast<double>(i->get());
  else bad(k, *n, "must be a number");
}

void TomlReader::read(const char* k, int& out) {
  const toml::node* n = find(k);
  if (!n) return;
  auto i = n->as_integer();
  if (!i) return bad(k, *n, "must be an integer");
  const std::int64_t v = i->get();
  if (v < -2147483647LL || v > 2147483647LL) return bad(k, *n, "must be an integer in 32-bit range");
  out = static_cast<int>(v);
}

void TomlReader::read(const char* k, std::uint64_t& out) {
  const toml::node* n = find(k);
  if (!n) return;
  auto i = n->as_integer();
  if (!i || i->get() < 0) return bad(k, *n, "must be a non-negative integer");
  out = static_cast<std::uint64_t>(i->get());
}

void TomlReader::read(const char* k, std::string& out) {
  const toml::node* n = find(k);
  if (!n) return;
  if (auto s = n->as_string()) out = s->get();
  else bad(k, *n, "must be a string");
}

void TomlReader::read(const char* k, bool& out) {
  const toml::node* n = find(k);
  if (!n) return;
  if (auto b = n->as_boolean()) out = b->get();
  else bad(k, *n, "must be true or false");
}

template <class T>
const T* TomlReader::node_as(const char* k, const char* allowed) {
  const toml::node* n = find(k);
  if (!n) return nullptr;
  if (const T* v = n->as<T>()) return v;
  bad(k, *n, allowed);
  return nullptr;
}

const toml::table* TomlReader::table(const char* k) { return node_as<toml::table>(k, "must be a table"); }
const toml::array* TomlReader::array(const char* k) { return node_as<toml::array>(k, "must be an array"); }

void TomlReader::reject_unknown() {
  for (const auto& [k, node] : table_) {
    const std::string name(k.str());
    if (!known_.count(name))
      problems_.add(key(name.c_str()), show(node), "unknown key" + line_note(node));
  }
}

namespace {

void add_key_lines(const toml::node& node, const std::string& key, int base, std::map<std::string, int>& out) {
  if (!key.empty() && node.source().begin.line > 0) out.emplace(key, static_cast<int>(node.source().begin.line));
  if (const toml::table* t = node.as_table()) {
    for (const auto& [k, child] : *t)
      add_key_lines(child, key.empty() ? std::string(k.str()) : key + "." + std::string(k.str()), base, out);
  } else if (const toml::array* a = node.as_array()) {
    for (std::size_t i = 0; i < a->size(); ++i)
      add_key_lines((*a)[i], fmt::format("{}[{}]", key, static_cast<int>(i) + base), base, out);
  }
}

}  // namespace

std::map<std::string, int> key_lines(const toml::table& root, int array_base) {
  std::map<std::string, int> out;
  add_key_lines(root, "", array_base, out);
  return out;
}

void rethrow_with_lines(const InputError& e, const std::map<std::string, int>& lines, const std::string& file) {
  std::vector<Problem> problems = e.problems();
  for (Problem& p : problems) {
    const auto line = lines.find(p.key);
    if (p.where == file && line != lines.end() && p.allowed.find("(line ") == std::string::npos)
      p.allowed += fmt::format(" (line {})", line->second);
  }
  throw InputError(problems);
}

}  // namespace stigmergy
