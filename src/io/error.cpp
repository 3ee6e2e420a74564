#include "stigmergy/error.hpp"

#include <string_view>

#include <fmt/format.h>

namespace stigmergy {

namespace {

// A key or value from the input as the line shows it: past kMaxShownBytes, its first kShownBytes (cut at a
// character, not inside one) and how long it is, so that a key of 100,000 characters is not echoed whole.
std::string shown(const std::string& text) {
  if (text.size() <= kMaxShownBytes) return text;
  std::size_t cut = kShownBytes;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // a UTF-8 continuation byte
  return fmt::format("{}... ({} bytes)", std::string_view(text).substr(0, cut), text.size());
}

}  // namespace

std::string Problem::line() const {
  std::string out = where;
  if (!key.empty()) out += fmt::format(": {}", shown(key));
  if (!value.empty()) out += fmt::format(" = {}", shown(value));
  if (!allowed.empty()) out += fmt::format(": {}", allowed);
  return out;
}

Problem more_problems(std::string where, std::size_t count) {
  return Problem{std::move(where), "", "", fmt::format("... and {} more problem{}", count, count == 1 ? "" : "s"),
                 count};
}

namespace {

// The first kMaxListedProblems problems, then one line counting the rest (with those an earlier list had
// counted: problems gathered from several errors are capped once).
std::vector<Problem> capped(std::vector<Problem> problems) {
  std::vector<Problem> listed;
  std::size_t more = 0;
  std::string more_where;
  for (Problem& p : problems) {
    if (p.more == 0 && listed.size() < kMaxListedProblems) {
      listed.push_back(std::move(p));
      continue;
    }
    if (more == 0) more_where = p.where;
    more += p.more > 0 ? p.more : 1;
  }
  if (more > 0) listed.push_back(more_problems(more_where, more));
  return listed;
}

std::string join(const std::vector<Problem>& problems) {
  std::string out;
  for (const auto& p : problems) {
    if (!out.empty()) out += '\n';
    out += p.line();
  }
  return out;
}

}  // namespace

InputError::InputError(Capped c) : std::runtime_error(join(c.problems)), problems_(std::move(c.problems)) {}

InputError::InputError(std::vector<Problem> problems) : InputError(Capped{capped(std::move(problems))}) {}

InputError::InputError(Problem problem) : InputError(std::vector<Problem>{std::move(problem)}) {}

void ProblemList::add(std::string key, std::string value, std::string allowed) {
  keys_.insert(key);
  if (problems_.size() < kMaxListedProblems)
    problems_.push_back({where_, std::move(key), std::move(value), std::move(allowed)});
  else
    ++more_;
}

void ProblemList::add(const Problem& p) {
  if (p.more > 0) more_ += p.more;
  else add(p.key, p.value, p.allowed);
}

void ProblemList::throw_if_any() const {
  if (problems_.empty()) return;
  std::vector<Problem> all = problems_;
  if (more_ > 0) all.push_back(more_problems(where_, more_));
  throw InputError(std::move(all));
}

}  // namespace stigmergy
