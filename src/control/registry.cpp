#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "control/controllers.hpp"
#include "stigmergy/error.hpp"

namespace stigmergy {

namespace {
std::map<std::string, ControllerFactory>& registry() {
  // The built-in controllers, one line each (habit 5).
  static std::map<std::string, ControllerFactory> r{
      {"random", make_random_walk},
      {"rules", make_rules},
      {"immune", make_immune_navigator},
  };
  return r;
}
}  // namespace

void register_controller(const std::string& name, ControllerFactory factory) {
  registry()[name] = std::move(factory);
}

std::unique_ptr<Controller> make_controller(const Scenario& scenario) {
  const auto it = registry().find(scenario.controller);
  if (it == registry().end())
    throw InputError(Problem{scenario.source, "controller", scenario.controller,
                             fmt::format("one of {}", fmt::join(controller_names(), ", "))});
  return it->second(scenario);
}

std::vector<std::string> controller_names() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : registry()) names.push_back(name);
  return names;
}

bool is_controller(const std::string& name) { return registry().count(name) != 0; }

}  // namespace stigmergy
