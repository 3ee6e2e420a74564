// Errors at the boundary (files, command line): one exception type listing every problem.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace stigmergy {

// One problem: where (file or option), which key, the offending value, and what is allowed.
struct Problem {
  std::string where;
  std::string key;
  std::string value;
  std::string allowed;
  std::string line() const;  // "where: key = value: allowed"
};

// Bad input: the program prints each problem on one line and exits with status 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Problem> problems);
  explicit InputError(Problem problem);
  const std::vector<Problem>& problems() const { return problems_; }

 private:
  std::vector<Problem> problems_;
};

// Collects problems while validating, then throws them all at once.
class ProblemList {
 public:
  explicit ProblemList(std::string where) : where_(std::move(where)) {}
  void add(std::string key, std::string value, std::string allowed);
  void throw_if_any() const;
  bool empty() const { return problems_.empty(); }
  bool has_key(const std::string& key) const;
  const std::string& where() const { return where_; }

 private:
  std::string where_;
  std::vector<Problem> problems_;
};

}  // namespace stigmergy
