// The defaults of Controller's optional abilities: a controller that does not implement them cannot be
// copied or saved, and says so at the boundary (Simulation.copy(), pickle), never inside step().
#include <stdexcept>

#include "stigmergy/controller.hpp"
#include "stigmergy/error.hpp"

namespace stigmergy {

std::unique_ptr<Controller> Controller::clone() const {
  throw std::logic_error("this controller does not implement clone(): it cannot be copied");
}

void Controller::save(ArchiveWriter&) const {
  throw InputError(
      Problem{"controller", "", "", "this controller does not implement save(): its state cannot be saved"});
}

void Controller::restore(ArchiveReader&) {
  throw InputError(
      Problem{"controller", "", "", "this controller does not implement restore(): its state cannot be restored"});
}

}  // namespace stigmergy
