// Typed reads from a toml++ table that report every problem (file, line, key, value, allowed) and every
// key that is not known, so that a typo never passes silently.
#pragma once

#include <map>
#include <set>
#include <string>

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

// Parses a file; a missing file or a syntax error becomes an InputError naming file, line and column.
toml::table parse_toml_file(const std::string& path);
// Parses text that came from `source` (a file name, for messages).
toml::table parse_toml_text(const std::string& text, const std::string& source);
// The whole file as text; a missing or unreadable file is an InputError.
std::string read_text_file(const std::string& path);

}  // namespace stigmergy
