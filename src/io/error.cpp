#include "stigmergy/error.hpp"

#include <fmt/format.h>

namespace stigmergy {

std::string Problem::line() const {
  std::string out = where;
  if (!key.empty()) out += fmt::format(": {}", key);
  if (!value.empty()) out += fmt::format(" = {}", value);
  if (!allowed.empty()) out += fmt::format(": {}", allowed);
  return out;
}

namespace {
std::string join(const std::vector<Problem>& problems) {
  std::string out;
  for (const auto& p : problems) {
    if (!out.empty()) out += '\n';
    out += p.line();
  }
  return out;
}
}  // namespace

InputError::InputError(std::vector<Problem> problems)
    : std::runtime_error(join(problems)), problems_(std::move(problems)) {}

InputError::InputError(Problem problem) : InputError(std::vector<Problem>{std::move(problem)}) {}

void ProblemList::add(std::string key, std::string value, std::string allowed) {
  problems_.push_back({where_, std::move(key), std::move(value), std::move(allowed)});
}

bool ProblemList::has_key(const std::string& key) const {
  for (const Problem& p : problems_)
    if (p.key == key) return true;
  return false;
}

void ProblemList::throw_if_any() const {
  if (!problems_.empty()) throw InputError(problems_);
}

}  // namespace stigmergy
