// The extension module stigmergy._stigmergy; the package python/stigmergy re-exports it.
#include "bindings.hpp"
#include "stigmergy/invariants.hpp"

PYBIND11_MODULE(_stigmergy, m) {
  using namespace stigmergy::python;
  m.doc() = "stigmergy's engine: scenarios, simulations, controllers and runs (see the stigmergy package).";
  pybind11::register_exception<stigmergy::InvariantViolation>(m, "InvariantViolation", PyExc_RuntimeError)
      .attr("__doc__") = "A broken world invariant, found by check_invariants: a bug in the simulator, never bad input.";
  bind_scenario(m);
  bind_controllers(m);
  bind_views(m);
  bind_simulation(m);
  bind_sweep(m);
  bind_calibrate(m);
}
