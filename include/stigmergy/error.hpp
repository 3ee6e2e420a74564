// Errors at the boundary (files, command line): one exception type listing every problem.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <unordered_set>
#include <vector>

namespace stigmergy {

// One problem: where (file or option), which key, the offending value, and what is allowed.
struct Problem {
  std::string where;
  std::string key;
  std::string value;
  std::string allowed;
  // Not a problem but the line that ends a long list (more_problems): this many more were found, not listed.
  std::size_t more = 0;
  std::string line() const;  // "where: key = value: allowed", a key or value past kMaxShownBytes cut short
};

// The longest key or value (in bytes) a problem's line shows whole; a longer one shows its first kShownBytes,
// cut at a UTF-8 character, and its length ("xxxx... (100000 bytes)"), so that no line floods the terminal.
inline constexpr std::size_t kMaxShownBytes = 200;
inline constexpr std::size_t kShownBytes = 160;

// The line "where: ... and N more problems".
Problem more_problems(std::string where, std::size_t count);

// How many problems one error lists; the rest are counted on one last line ("... and N more problems"), so
// that no input, however broken, floods the terminal (a file of 10,000 equal values, say).
inline constexpr std::size_t kMaxListedProblems = 20;

// Bad input: the program prints each problem on one line and exits with status 2. At most
// kMaxListedProblems are kept, then the count of the others (problems() ends with that line).
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Problem> problems);
  explicit InputError(Problem problem);
  const std::vector<Problem>& problems() const { return problems_; }

 private:
  struct Capped {
    std::vector<Problem> problems;
  };
  explicit InputError(Capped capped);
  std::vector<Problem> problems_;
};

// Collects problems while validating, then throws them all at once. It keeps the first kMaxListedProblems
// and counts the rest, so that a check that finds a problem per value costs no more memory than a count.
class ProblemList {
 public:
  explicit ProblemList(std::string where) : where_(std::move(where)) {}
  void add(std::string key, std::string value, std::string allowed);
  // Another error's problems as they are (keeping its count of those it did not list).
  void add(const Problem& p);
  void throw_if_any() const;
  bool empty() const { return problems_.empty(); }
  bool has_key(const std::string& key) const { return keys_.count(key) != 0; }
  const std::string& where() const { return where_; }

 private:
  std::string where_;
  std::vector<Problem> problems_;
  std::size_t more_ = 0;                 // found beyond the first kMaxListedProblems
  std::unordered_set<std::string> keys_;  // of every problem found, listed or not
};

}  // namespace stigmergy
