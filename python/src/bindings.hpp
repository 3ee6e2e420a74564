// The Python module's shared pieces. The bindings are a thin layer over the public API that the command line
// uses (include/stigmergy/*.hpp): every simulation step, run, picture and saved state is the engine's own
// function, called with the GIL released (MuJoCo's python/mujoco is the model).
#pragma once

#include <pybind11/pybind11.h>

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "stigmergy/archive.hpp"
#include "stigmergy/error.hpp"
#include "stigmergy/experiment.hpp"
#include "stigmergy/scenario.hpp"
#include "stigmergy/world.hpp"

namespace stigmergy::python {

namespace py = pybind11;

// What went wrong in a Python controller during a step, raised once the step is complete.
struct PendingError {
  int robot = 0;
  double time_s = 0.0;
  std::string message;                        // "raised ValueError: ..." or "returned ..."
  std::optional<py::error_already_set> cause;  // the Python exception, chained as __cause__
  bool passthrough = false;                    // KeyboardInterrupt, SystemExit: raised as they are
};

// The Python side of one simulation's controllers (controllers.cpp): the objects, the generators handed to
// them, and the error of the current step. Owned by the Simulation and shared by its robots' adapters.
struct PythonHost;

// One simulation as Python sees it: an immutable scenario and the world it owns. The world lives on the heap
// at a fixed address for the simulation's life, so that the numpy views over it stay valid while they keep
// this object alive.
struct Simulation {
  Scenario scenario;
  std::unique_ptr<World> world;
  std::uint64_t run = 0;
  bool check_invariants = kInvariantsByDefault;
  std::string controller_name;         // the registry's name, or "python" for Python controllers
  std::shared_ptr<PythonHost> host;    // null for the registry's controllers
  std::atomic<bool> busy{false};       // a call into the engine is under way (from another Python thread)
};

// Marks a simulation busy for the length of a call: two threads stepping one world would corrupt it.
class BusyGuard {
 public:
  explicit BusyGuard(Simulation& sim);
  ~BusyGuard();
  BusyGuard(const BusyGuard&) = delete;
  BusyGuard& operator=(const BusyGuard&) = delete;

 private:
  Simulation& sim_;
};

// Thrown (with the GIL released) out of the engine's loop after a step in which a Python controller failed.
struct ControllerFailed {};

// JSON as Python values (None, bool, int, float, str, list, dict): numbers keep their exact double.
py::object to_python(const nlohmann::ordered_json& j);

// The registration of each part of the module.
void bind_scenario(py::module_& m);
void bind_controllers(py::module_& m);
void bind_views(py::module_& m);
void bind_simulation(py::module_& m);
void bind_sweep(py::module_& m);
void bind_calibrate(py::module_& m);

// controllers.cpp: the Python controllers behind the Controller interface.
// Turns `controller` (an object with decide_batch, or a factory called once per robot) into adapters for
// every robot of `sim`, replacing the registry's controllers; throws TypeError for anything else.
void attach_python_controller(Simulation& sim, py::object controller);
// The host of a copied world: the Python objects deep-copied, the adapters pointed at the new host.
void copy_python_host(const Simulation& from, Simulation& to);
// Pickle support: the Python objects, and rebuilding the adapters from them.
py::object python_controller_objects(const Simulation& sim);
// A factory of adapters for restore_world; the new host is set in `sim` (its world pointer once restored).
RobotControllerFactory python_controller_factory(Simulation& sim, const py::object& objects);
// After restore_world with that factory: the host's world pointer.
void attach_restored_host(Simulation& sim);
// Raises the pending error of the last step, if any (GIL held).
void raise_pending_error(Simulation& sim);
bool has_pending_error(const Simulation& sim);

// views.cpp: sim.robots, sim.pucks and sim.controller_state(i), over the Python Simulation `owner`.
py::object robots_view(py::object owner);
py::object pucks_view(py::object owner);
py::object state_view(py::object owner, int robot);

// The ControllerState of robot i (views.cpp uses its spans).
ControllerState controller_state(const Simulation& sim, int robot);

// scenario.cpp: a Python value as a scenario file's value (bool, int, float, str); TypeError otherwise.
KeyValue key_value(const std::string& where, const std::string& key, py::handle value);
// A seed: an int in [0, 2^64); ValueError otherwise.
std::uint64_t seed_value(const std::string& where, py::handle value);

// Ctrl-C for a sweep or a calibration run with the GIL released: Python's handlers run only with the GIL, so the
// engine's progress callback (on the calling thread, every 0.1 s) calls poll(), which checks them and sets the
// stop flag the workers watch (they keep every finished run in the journal); once the engine has returned,
// rethrow() raises the KeyboardInterrupt.
class EngineInterrupt {
 public:
  const std::atomic<bool>* flag() const { return &stop_; }
  void poll() {
    if (stop_) return;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      interrupted_.emplace();
      stop_ = true;
    }
  }
  void rethrow() {
    if (!interrupted_) return;
    interrupted_->restore();
    throw py::error_already_set();
  }

 private:
  std::atomic<bool> stop_{false};
  std::optional<py::error_already_set> interrupted_;
};

// Checks for Ctrl-C (Python's signal handlers run only with the GIL) about every 0.1 s of wall time, from
// the engine's loop with the GIL released; throws error_already_set for a KeyboardInterrupt.
class SignalPoll {
 public:
  void check();

 private:
  std::int64_t next_ns_ = 0;
};

}  // namespace stigmergy::python
