// Typed reads from a toml++ table that report every problem (file, line, key, value, allowed) and every
// key that is not known, so that a typo never passes silently.
#pragma once

#include <map>
#include <set>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "stigmergy/error.hpp"

namespace stigmergy {

class TomlReader {
 public:
  TomlReader(const toml::table& table, std::string prefix, ProblemList& problems)
      : table_(table), prefix_(std::move(prefix)), problems_(problems) {}

  void read(const char* key, double& out);
  void read(const char* key, int& out);
  void read(const char* key, std::uint64_t& out);
  void read(const char* key, std::string& out);
  void read(const char* key, bool& out);
  // A sub-table, or nullptr when absent (a wrong type is reported).
  const toml::table* table(const char* key);
  const toml::array* array(const char* key);
  // Reports every key of the table that no read() asked for.
  void reject_unknown();
  std::string key(const char* k) const { return prefix_.empty() ? k : prefix_ + "." + k; }
  void bad(const char* k, const toml::node& node, const std::string& allowed);

 private:
  const toml::node* find(const char* key);
  // The node at `key` as a T (a table, an array), nullptr when absent; a node of another type is reported.
  template <class T>
  const T* node_as(const char* key, const char* allowed);
  const toml::table& table_;
  std::string prefix_;
  ProblemList& problems_;
  std::set<std::string> known_;
};

// The line of every key of a parsed file, by its dotted name as messages spell it ("robots.pose[1].x_m",
// "robots.pose[1]"; arrays counted from `array_base`), so that problems found after reading (by validation)
// can name their line too.
std::map<std::string, int> key_lines(const toml::table& root, int array_base = 0);

// Rethrows `e` with " (line N)" added to each problem of `file` that names no line yet and whose key the
// file sets.
[[noreturn]] void rethrow_with_lines(const InputError& e, const std::map<std::string, int>& lines,
                                     const std::string& file);

// "file:line" for a node, for messages.
std::string where(const std::string& file, const toml::node& node);
// A short rendering of a node's value for messages.
std::string show(const toml::node& node);

// How deep the tables, arrays and dotted keys of any file we read may nest. toml++ parses and frees dotted keys
// and table headers recursively without a bound of its own, so that a header of 50,000 parts overflows the
// stack; our files nest 4 deep (an array of tables' table's inline table's key). The bound is checked on the
// text before toml++ parses it, and again, exactly, on the table it made.
inline constexpr int kMaxTomlDepth = 64;

// The first line at which `text`, read as TOML, nests tables, arrays and dotted key parts deeper than `limit`
// (counting each key part, each header part and each array or inline table one level; the part of a header
// naming an array of tables counts once, so the real depth is at most twice this count), or 0 when it never
// does. Linear in the text, never recursive; meant for any bytes (unterminated strings end at the line's end).
int toml_depth_exceeded_at(std::string_view text, int limit);

// The depth of a parsed table (its keys' values at 1), counted without recursion, and the first line of a node
// deeper than `limit` (0: none, or a table built in memory, which has no lines).
struct TomlDepth {
  int depth = 0;
  int first_line_beyond = 0;
};
TomlDepth toml_depth(const toml::table& root, int limit);

// Parses a file; a missing file or a syntax error becomes an InputError naming file, line and column, and so
// does nesting deeper than kMaxTomlDepth (file and line).
toml::table parse_toml_file(const std::string& path);
// Parses text that came from `source` (a file name, for messages).
toml::table parse_toml_text(const std::string& text, const std::string& source);
// The whole file as text; a missing or unreadable file is an InputError.
std::string read_text_file(const std::string& path);

}  // namespace stigmergy
