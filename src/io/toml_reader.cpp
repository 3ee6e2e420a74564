#include "io/toml_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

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

namespace {

// A linear pass over TOML text that follows what toml++ will make of it just far enough to count how deep each
// key and value sits: table headers, dotted keys (bare, "basic" and 'literal' parts), arrays and inline
// tables, skipping strings (multi-line ones too) and comments. Where the text is not TOML, toml++ stops with a
// syntax error at or before that point, so what the scan makes of the rest does not matter; it only has to
// make progress and never undercount valid text.
class DepthScan {
 public:
  DepthScan(std::string_view text, int limit) : t_(text), limit_(limit) {}
  int exceeded_at();

 private:
  enum class Want { kStatement, kValue, kKey, kAfter };
  struct Open {
    char kind;  // '[' or '{'
    int depth;  // of the array or inline table itself
  };
  bool at_end() const { return i_ >= t_.size(); }
  char peek(std::size_t k = 0) const { return i_ + k < t_.size() ? t_[i_ + k] : '\0'; }
  static bool bare(char c) {
    const auto u = static_cast<unsigned char>(c);
    return std::isalnum(u) != 0 || c == '_' || c == '-' || u >= 0x80;
  }
  static bool ends_scalar(char c) { return c == ',' || c == ']' || c == '}' || c == '\n' || c == '#'; }
  void skip_blanks() {
    while (!at_end() && (t_[i_] == ' ' || t_[i_] == '\t' || t_[i_] == '\r')) ++i_;
  }
  void skip_line() {
    while (!at_end() && t_[i_] != '\n') ++i_;
  }
  void skip_string();
  int key_parts();

  std::string_view t_;
  int limit_;
  std::size_t i_ = 0;
  int line_ = 1;
};

// At a quote: past the string. A single-line string ends at its line's end at the latest.
void DepthScan::skip_string() {
  const char q = t_[i_];
  const bool escapes = q == '"';
  if (peek(1) == q && peek(2) == q) {
    for (i_ += 3; !at_end();) {
      const char c = t_[i_];
      if (c == '\n') {
        ++line_;
        ++i_;
      } else if (c == '\\' && escapes) {
        ++i_;
        if (!at_end() && t_[i_] == '\n') ++line_;
        if (!at_end()) ++i_;
      } else if (c == q && peek(1) == q && peek(2) == q) {
        // Up to two more quotes may follow (TOML 1.0: they end the content): they come where the scan looks
        // for a comma or a closer next, which steps over them.
        i_ += 3;
        return;
      } else {
        ++i_;
      }
    }
    return;
  }
  for (++i_; !at_end() && t_[i_] != '\n';) {
    const char c = t_[i_++];
    if (c == q) return;
    if (c == '\\' && escapes && !at_end() && t_[i_] != '\n') ++i_;
  }
}

// A dotted key from here: its number of parts, 0 when there is none.
int DepthScan::key_parts() {
  int parts = 0;
  for (;;) {
    skip_blanks();
    const char c = peek();
    if (!at_end() && (c == '"' || c == '\'')) {
      skip_string();
    } else if (!at_end() && bare(c)) {
      while (!at_end() && bare(t_[i_])) ++i_;
    } else {
      return parts;
    }
    ++parts;
    skip_blanks();
    if (peek() != '.') return parts;
    ++i_;
  }
}

int DepthScan::exceeded_at() {
  std::vector<Open> open;
  int table = 0;        // the depth of the current [table] or [[array of tables]] element
  int value_depth = 0;  // where the value to come sits
  Want want = Want::kStatement;
  while (!at_end()) {
    skip_blanks();
    if (at_end()) break;
    const char c = t_[i_];
    if (c == '#') {
      skip_line();
      continue;
    }
    if (c == '\n') {
      ++line_;
      ++i_;
      if (open.empty()) want = Want::kStatement;  // inside an array (or an inline table) the value goes on
      continue;
    }
    switch (want) {
      case Want::kStatement: {
        if (c == '[') {
          const bool array_of_tables = peek(1) == '[';
          i_ += array_of_tables ? 2 : 1;
          table = key_parts() + (array_of_tables ? 1 : 0);
          if (table > limit_) return line_;
          skip_line();
          continue;
        }
        const int parts = key_parts();
        skip_blanks();
        if (parts == 0 || peek() != '=') {
          skip_line();
          continue;
        }
        ++i_;
        value_depth = table + parts;
        if (value_depth > limit_) return line_;
        want = Want::kValue;
        continue;
      }
      case Want::kValue:
        if (c == ']' && !open.empty() && open.back().kind == '[') {  // an empty array, or a trailing comma
          open.pop_back();
          ++i_;
          want = Want::kAfter;
          continue;
        }
        if (value_depth > limit_) return line_;
        if (c == '"' || c == '\'') {
          skip_string();
          want = Want::kAfter;
        } else if (c == '[') {
          open.push_back({'[', value_depth});
          ++i_;
          ++value_depth;
        } else if (c == '{') {
          open.push_back({'{', value_depth});
          ++i_;
          want = Want::kKey;
        } else {
          while (!at_end() && !ends_scalar(t_[i_])) ++i_;  // a number, boolean or date
          want = Want::kAfter;
        }
        continue;
      case Want::kKey: {
        if (open.empty()) {  // not reached: kKey follows a '{' or a ','
          want = Want::kStatement;
          continue;
        }
        if (c == '}') {
          open.pop_back();
          ++i_;
          want = Want::kAfter;
          continue;
        }
        const int parts = key_parts();
        skip_blanks();
        if (parts == 0) {
          ++i_;
          continue;
        }
        if (peek() != '=') continue;
        ++i_;
        value_depth = open.back().depth + parts;
        if (value_depth > limit_) return line_;
        want = Want::kValue;
        continue;
      }
      case Want::kAfter:
        if (open.empty()) {
          skip_line();
          want = Want::kStatement;
        } else if (c == ',') {
          ++i_;
          if (open.back().kind == '[') {
            value_depth = open.back().depth + 1;
            want = Want::kValue;
          } else {
            want = Want::kKey;
          }
        } else if ((c == ']' && open.back().kind == '[') || (c == '}' && open.back().kind == '{')) {
          open.pop_back();
          ++i_;
        } else {
          ++i_;
        }
        continue;
    }
  }
  return 0;
}

std::string too_deep(int limit) {
  return fmt::format("nested more than {} levels deep (tables, arrays and the parts of dotted keys count a level "
                     "each)",
                     limit);
}

}  // namespace

int toml_depth_exceeded_at(std::string_view text, int limit) { return DepthScan(text, limit).exceeded_at(); }

TomlDepth toml_depth(const toml::table& root, int limit) {
  struct Item {
    const toml::node* node;
    int depth;
    int line;
  };
  TomlDepth deepest;
  std::vector<Item> todo{{&root, 0, 0}};
  while (!todo.empty()) {
    const Item item = todo.back();
    todo.pop_back();
    const int line = item.node->source().begin.line > 0 ? static_cast<int>(item.node->source().begin.line) : item.line;
    deepest.depth = std::max(deepest.depth, item.depth);
    if (item.depth > limit && line > 0 && (deepest.first_line_beyond == 0 || line < deepest.first_line_beyond))
      deepest.first_line_beyond = line;
    if (const toml::table* t = item.node->as_table()) {
      for (const auto& [k, child] : *t) todo.push_back({&child, item.depth + 1, line});
    } else if (const toml::array* a = item.node->as_array()) {
      for (const toml::node& child : *a) todo.push_back({&child, item.depth + 1, line});
    }
  }
  return deepest;
}

toml::table parse_toml_text(const std::string& text, const std::string& source) {
  // Before toml++ sees it (whose recursion a deep enough text overflows), then exactly on what it made.
  if (const int line = toml_depth_exceeded_at(text, kMaxTomlDepth); line > 0)
    throw InputError(Problem{fmt::format("{}:{}", source, line), "", "", too_deep(kMaxTomlDepth)});
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    std::string what(e.description());
    throw InputError(Problem{fmt::format("{}:{}:{}", source, b.line, b.column), "", "", "TOML syntax error: " + what});
  }
  // Arrays of tables add a level the scan does not see (the real depth is at most twice the scan's).
  if (const TomlDepth d = toml_depth(root, kMaxTomlDepth); d.depth > kMaxTomlDepth)
    throw InputError(Problem{fmt::format("{}:{}", source, d.first_line_beyond), "", "", too_deep(kMaxTomlDepth)});
  return root;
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
