// Saved state: a scenario or a whole world as bytes, restored bit for bit, so that a run can be stopped,
// carried to another process and continued exactly (Python's pickle of a Scenario or a Simulation, for
// multiprocessing). The bytes are for the same build of stigmergy on the same kind of machine: a format
// version and the machine's byte order are checked, nothing more is promised.
#pragma once

#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>

#include "stigmergy/world.hpp"

namespace stigmergy {

// Appends values as their bytes (strings with their length).
class ArchiveWriter {
 public:
  template <typename T>
    requires std::is_arithmetic_v<T>
  void put(T v) {
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put(std::string_view s) {
    put(static_cast<std::uint64_t>(s.size()));
    bytes_.append(s);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

// Reads them back in the same order. Running out of bytes, or a value out of its range, is InputError
// naming `what` (the saved object): the bytes are corrupt, or from another version.
class ArchiveReader {
 public:
  ArchiveReader(std::string_view bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}
  template <typename T>
    requires std::is_arithmetic_v<T>
  T get() {
    if constexpr (std::is_same_v<T, bool>) {
      const char b = *take(1);
      require(b == 0 || b == 1, "a flag");
      return b == 1;
    } else {
      T v;
      std::memcpy(&v, take(sizeof v), sizeof v);
      return v;
    }
  }
  template <typename T>
    requires std::is_arithmetic_v<T>
  void get(T& v) {
    v = get<T>();
  }
  std::string get_string();
  // An enum stored as its underlying integer, refused unless in [0, count).
  template <typename E>
    requires std::is_enum_v<E>
  void get_enum(E& e, int count, std::string_view field) {
    const auto v = get<std::int32_t>();
    require(v >= 0 && v < count, field);
    e = static_cast<E>(v);
  }
  // An integer refused unless in [lo, hi].
  int get_int(int lo, int hi, std::string_view field);
  // Throws the InputError unless `ok`.
  void require(bool ok, std::string_view field) const;
  bool at_end() const { return bytes_.empty(); }
  const std::string& what() const { return what_; }

 private:
  const char* take(std::size_t n);
  std::string_view bytes_;
  std::string what_;
};

// A scenario, every parameter and its network.
std::string save_scenario(const Scenario& s);
// Throws InputError for bytes that are not a saved scenario, or not a valid one.
Scenario restore_scenario(std::string_view bytes);

// Makes robot i's controller of a restored world, before its saved state is restored into it.
using RobotControllerFactory = std::function<std::unique_ptr<Controller>(int robot)>;

// A world at any step: poses, commands, readings, grids (their order decides contacts), counters, every
// generator, and each controller's state (Controller::save). The constants derived from the scenario are
// not saved: they are derived again.
std::string save_world(const World& w);
// The world `save_world` saved, for the same scenario. Controllers come from `make` (default: the
// scenario's controller from the registry) and get their state back by Controller::restore. Throws
// InputError for bytes that are not a saved world of this scenario, or a world that breaks an invariant.
World restore_world(const Scenario& s, std::string_view bytes, const RobotControllerFactory& make = {});

}  // namespace stigmergy
