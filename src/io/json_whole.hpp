// A whole number read from JSON that a file of ours holds (a journal line, a recipe, run.json), checked.
#pragma once

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace stigmergy {

// `v` as a T: a JSON integer within T's range, else std::runtime_error "key = v: not a whole number in [min,
// max]". nlohmann's get<T> converts a float, or an integer past T, without a word: a seed of 5.3e19 (read as a
// float) is undefined behaviour (found by fuzz_journal), a point of 4294967296 becomes point 0.
template <typename T>
T json_whole(const nlohmann::json& v, const std::string& key) {
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (std::in_range<T>(u)) return static_cast<T>(u);
  } else if (v.is_number_integer()) {
    const auto i = v.get<std::int64_t>();
    if (std::in_range<T>(i)) return static_cast<T>(i);
  }
  throw std::runtime_error(fmt::format("{} = {}: not a whole number in [{}, {}]", key, v.dump(),
                                       std::numeric_limits<T>::min(), std::numeric_limits<T>::max()));
}

// `v` as an array of T, each element as json_whole reads it ("key[k]" in its message).
template <typename T>
std::vector<T> json_wholes(const nlohmann::json& v, const std::string& key) {
  if (!v.is_array()) throw std::runtime_error(fmt::format("{} is not an array", key));
  std::vector<T> out;
  out.reserve(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) out.push_back(json_whole<T>(v[k], fmt::format("{}[{}]", key, k)));
  return out;
}

}  // namespace stigmergy
