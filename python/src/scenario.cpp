// stigmergy.Scenario: the engine's Scenario as a Python value. Loading, overrides and validation are the
// engine's (load_scenario, override_scenario, validate), so keys, values and messages are the command line's.
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "stigmergy/controller.hpp"
#include "stigmergy/outputs.hpp"

namespace stigmergy::python {

py::object to_python(const nlohmann::ordered_json& j) {
  switch (j.type()) {
    case nlohmann::ordered_json::value_t::null: return py::none();
    case nlohmann::ordered_json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::ordered_json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::ordered_json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::ordered_json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::ordered_json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::ordered_json::value_t::array: {
      py::list l;
      for (const auto& x : j) l.append(to_python(x));
      return l;
    }
    case nlohmann::ordered_json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_python(v);
      return d;
    }
    default: return py::none();
  }
}

namespace {

// Every parameter as run.json echoes it, the network always included (to_json leaves it out unless the
// controller is immune).
nlohmann::ordered_json parameters(const Scenario& s) {
  nlohmann::ordered_json j = to_json(s);
  if (!j.contains("network")) j["network"] = to_json(s.network);
  return j;
}

py::object get_key(const Scenario& s, const std::string& key) {
  const nlohmann::ordered_json j = parameters(s);
  const nlohmann::ordered_json* node = &j;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t dot = key.find('.', begin);
    const std::string part = key.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin);
    if (!node->is_object() || !node->contains(part)) throw py::key_error(key);
    node = &(*node)[part];
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  return to_python(*node);
}

Scenario override(const Scenario& base, const py::dict& values) {
  std::vector<KeyOverride> overrides;
  for (const auto& [k, v] : values) {
    if (!py::isinstance<py::str>(k))
      throw py::type_error(fmt::format("override: the key {} must be a str, such as \"robots.speed_mps\"",
                                       py::repr(k).cast<std::string>()));
    const std::string key = k.cast<std::string>();
    overrides.push_back({key, key_value("override", key, v)});
  }
  py::gil_scoped_release nogil;
  return override_scenario(base, overrides, "override");
}

}  // namespace

KeyValue key_value(const std::string& where, const std::string& key, py::handle v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  // numpy's bool_ is no bool, and converts to a float: take it for what it is.
  if (py::hasattr(v, "dtype") && py::hasattr(v.attr("dtype"), "kind") &&
      py::str(v.attr("dtype").attr("kind")).cast<std::string>() == "b")
    return PyObject_IsTrue(v.ptr()) == 1;
  // int, and numpy's integers (they have __index__).
  if (PyIndex_Check(v.ptr())) {
    const py::int_ i = py::reinterpret_steal<py::int_>(PyNumber_Index(v.ptr()));
    if (!i) throw py::error_already_set();
    int overflow = 0;
    const long long x = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
    if (overflow != 0)
      throw InputError(Problem{where, key, py::repr(v).cast<std::string>(), "an integer out of range (64 bits)"});
    return static_cast<std::int64_t>(x);
  }
  if (PyFloat_Check(v.ptr()) || py::hasattr(v, "__float__")) {
    const double d = PyFloat_AsDouble(v.ptr());
    if (d == -1.0 && PyErr_Occurred()) throw py::error_already_set();
    return d;
  }
  throw py::type_error(fmt::format("{}: {} = {}: must be a bool, int, float or str (the values of a scenario file)",
                                   where, key, py::repr(v).cast<std::string>()));
}

std::uint64_t seed_value(const std::string& where, py::handle v) {
  if (py::isinstance<py::bool_>(v) || !PyIndex_Check(v.ptr()))
    throw py::type_error(fmt::format("{}: seed = {}: must be an int", where, py::repr(v).cast<std::string>()));
  const py::int_ i = py::reinterpret_steal<py::int_>(PyNumber_Index(v.ptr()));
  if (!i) throw py::error_already_set();
  const unsigned long long x = PyLong_AsUnsignedLongLong(i.ptr());
  if (x == static_cast<unsigned long long>(-1) && PyErr_Occurred()) {
    PyErr_Clear();
    throw InputError(Problem{where, "seed", py::repr(v).cast<std::string>(), "must be an integer in [0, 2^64)"});
  }
  return x;
}

void SignalPoll::check() {
  const std::int64_t now =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (now < next_ns_) return;
  next_ns_ = now + 100'000'000;
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

void bind_scenario(py::module_& m) {
  // Bad input: a ValueError whose message is the command line's lines ("where: key = value: allowed"), and
  // whose `problems` lists them as (where, key, value, allowed) tuples.
  static py::handle input_error_type = [&] {
    py::object t = py::reinterpret_steal<py::object>(
        PyErr_NewExceptionWithDoc("stigmergy.InputError",
                                  "Bad input (a file, key, value or argument): the message has one line per problem, "
                                  "'where: key = value: allowed', as the command line prints them; `problems` "
                                  "lists them as (where, key, value, allowed) tuples.",
                                  PyExc_ValueError, nullptr));
    m.attr("InputError") = t;
    return t.release();
  }();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::list problems;
      for (const Problem& q : e.problems()) problems.append(py::make_tuple(q.where, q.key, q.value, q.allowed));
      py::object exc = py::reinterpret_borrow<py::object>(input_error_type)(e.what());
      exc.attr("problems") = problems;
      PyErr_SetObject(input_error_type.ptr(), exc.ptr());
    }
  });

  py::class_<Scenario>(m, "Scenario", R"doc(
Every parameter of an experiment: immutable, validated. Made by Scenario.paper(), Scenario.load(path) or
Scenario.parse(text); changed only into a new scenario by override(). Read any parameter by its dotted key,
as a scenario file and `stigmergy run --set` name it: scenario["robots.speed_mps"]. Scenarios pickle.
)doc")
      .def_static("paper", &paper_scenario, "The paper's scenario (Tsankova et al. 2005) with every default.")
      .def_static(
          "load",
          [](const std::string& path) {
            py::gil_scoped_release nogil;
            return load_scenario(path);
          },
          py::arg("path"), "Reads a TOML scenario file over the defaults; bad keys or values raise InputError.")
      .def_static(
          "parse",
          [](const std::string& text, const std::string& path) {
            py::gil_scoped_release nogil;
            return parse_scenario(text, path);
          },
          py::arg("text"), py::arg("path") = "<string>",
          "The same from TOML text; `path` names it in messages and anchors a relative network file.")
      .def("override", &override, py::arg("values"), R"doc(
A new scenario with each dotted key set to its value, as `stigmergy run --set KEY=VALUE` sets it, e.g.
override({"robots.speed_mps": 0.08, "controller": "immune", "network.alpha": 1.5}). Values are bool, int,
float or str. Unknown keys and invalid values raise InputError (a ValueError) with the command line's
message, named 'override' where the command line says '--set'.
)doc")
      .def("__getitem__", &get_key, py::arg("key"), "A parameter by its dotted key; KeyError for an unknown key.")
      .def(
          "to_dict", [](const Scenario& s) { return to_python(parameters(s)); },
          "Every parameter as nested dicts, as run.json's \"scenario\" holds them (and the network).")
      .def_property_readonly("name", [](const Scenario& s) { return s.name; }, "Its name (a file's stem).")
      .def_property_readonly("source", [](const Scenario& s) { return s.source; }, "The file it came from.")
      .def_property_readonly("controller", [](const Scenario& s) { return s.controller; },
                             "The controller's name.")
      .def_property_readonly("seed", [](const Scenario& s) { return s.seed; }, "The base seed of every random draw.")
      .def_property_readonly("robots", [](const Scenario& s) { return s.robots.count; }, "The number of robots.")
      .def_property_readonly("pucks", [](const Scenario& s) { return s.pucks.count; }, "The number of pucks.")
      .def_property_readonly("max_minutes", [](const Scenario& s) { return s.measure.max_minutes; },
                             "The cap on simulated minutes.")
      .def("__eq__", [](const Scenario& a, const Scenario& b) { return save_scenario(a) == save_scenario(b); })
      .def("__repr__",
           [](const Scenario& s) {
             return fmt::format("Scenario(name={:?}, controller={:?}, robots={}, pucks={}, seed={}, source={:?})",
                                s.name, s.controller, s.robots.count, s.pucks.count, s.seed, s.source);
           })
      .def(py::pickle([](const Scenario& s) { return py::bytes(save_scenario(s)); },
                      [](const py::bytes& b) { return restore_scenario(std::string(b)); }));

  m.def("controller_names", &controller_names, "The names of the C++ controllers: immune, random, rules.");
}

}  // namespace stigmergy::python
