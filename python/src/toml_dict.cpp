// Python dicts as the TOML tables of the files they stand for (stigmergy.sweep's and stigmergy.calibrate's).
#include "toml_dict.hpp"

#include <fmt/format.h>

namespace stigmergy::python {

namespace {

toml::array to_toml_array(const std::string& who, const std::string& key, py::handle list);

// One value of the dict as the TOML node a file would hold there; TypeError naming the key otherwise.
void insert_value(const std::string& who, toml::table& table, const std::string& key, const std::string& name,
                  py::handle v);

toml::table to_toml_table(const std::string& who, const std::string& key, py::handle dict) {
  toml::table t;
  for (const auto& [k, v] : py::reinterpret_borrow<py::dict>(dict)) {
    if (!py::isinstance<py::str>(k))
      throw py::type_error(fmt::format("{}: the key {}{} must be a str, as in a file",
                                       who,
                                       py::repr(k).cast<std::string>(), key.empty() ? "" : " in " + key));
    const std::string name = k.cast<std::string>();
    insert_value(who, t, key.empty() ? name : key + "." + name, name, v);
  }
  return t;
}

template <typename Container>
void put(Container& c, const std::string& name, toml::node&& node) {
  if constexpr (std::is_same_v<Container, toml::table>) {
    c.insert_or_assign(name, std::move(node));
  } else {
    c.push_back(std::move(node));
  }
}

template <typename Container>
void put_value(const std::string& who, Container& c, const std::string& key, const std::string& name, py::handle v) {
  if (py::isinstance<py::dict>(v)) {
    put(c, name, to_toml_table(who, key, v));
  } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    put(c, name, to_toml_array(who, key, v));
  } else if (py::isinstance<py::bool_>(v)) {
    put(c, name, toml::value<bool>(v.cast<bool>()));
  } else if (py::isinstance<py::str>(v) || py::isinstance(v, py::module_::import("os").attr("PathLike"))) {
    put(c, name, toml::value<std::string>(py::str(py::module_::import("os").attr("fspath")(v)).cast<std::string>()));
  } else {
    // int, float and numpy's scalars, as a scenario's values are read (key_value: numpy bools are bools).
    const KeyValue x = key_value(who, key, v);
    if (const auto* b = std::get_if<bool>(&x)) put(c, name, toml::value<bool>(*b));
    else if (const auto* i = std::get_if<std::int64_t>(&x)) put(c, name, toml::value<std::int64_t>(*i));
    else if (const auto* d = std::get_if<double>(&x)) put(c, name, toml::value<double>(*d));
    else put(c, name, toml::value<std::string>(std::get<std::string>(x)));
  }
}

void insert_value(const std::string& who, toml::table& table, const std::string& key, const std::string& name,
                  py::handle v) {
  put_value(who, table, key, name, v);
}

toml::array to_toml_array(const std::string& who, const std::string& key, py::handle list) {
  toml::array a;
  int index = 0;
  for (const py::handle v : list) put_value(who, a, fmt::format("{}[{}]", key, index++), "", v);
  return a;
}

}  // namespace

toml::table toml_table_of_dict(py::handle dict, const std::string& who) { return to_toml_table(who, "", dict); }

}  // namespace stigmergy::python
