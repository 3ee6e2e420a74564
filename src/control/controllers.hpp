// The built-in controllers; each is registered by one line in registry.cpp.
#pragma once

#include <memory>

#include "stigmergy/controller.hpp"

namespace stigmergy {

std::unique_ptr<Controller> make_random_walk(const Scenario& s);       // random_walk.cpp
std::unique_ptr<Controller> make_rules(const Scenario& s);             // rules.cpp: Rules 1-5
std::unique_ptr<Controller> make_immune_navigator(const Scenario& s);  // immune_navigator.cpp: Rule 3a

}  // namespace stigmergy
