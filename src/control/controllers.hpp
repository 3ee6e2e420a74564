// The built-in controllers; each is registered by one line in registry.cpp.
#pragma once

#include <memory>

#include "stigmergy/controller.hpp"

namespace stigmergy {

std::unique_ptr<Controller> make_random_walk(const Scenario& s);

}  // namespace stigmergy
