// Python dicts as the TOML tables of the files they stand for (stigmergy.sweep's and stigmergy.calibrate's).
#include "toml_dict.hpp"

#include <vector>

#include <fmt/format.h>

#include "io/toml_reader.hpp"

namespace stigmergy::python {

namespace {

class Converter {
 public:
  explicit Converter(std::string who) : who_(std::move(who)) {}

  // `depth`: of the table itself (the root 0, its keys' values 1), as toml_depth counts a file's.
  toml::table table(const std::string& key, py::handle dict, int depth) {
    const Enter enter(*this, key, dict);
    toml::table t;
    for (const auto& [k, v] : py::reinterpret_borrow<py::dict>(dict)) {
      if (!py::isinstance<py::str>(k))
        throw py::type_error(fmt::format("{}: the key {}{} must be a str, as in a file", who_,
                                         py::repr(k).cast<std::string>(), key.empty() ? "" : " in " + key));
      const std::string name = k.cast<std::string>();
      put(t, key.empty() ? name : key + "." + name, name, v, depth + 1);
    }
    return t;
  }

 private:
  // The dicts and lists from the root to the one being read: one met again on its own path is a cycle.
  class Enter {
   public:
    Enter(Converter& c, const std::string& key, py::handle container) : c_(c) {
      const std::string name = key.empty() ? std::string("the dict") : key;
      for (PyObject* o : c.path_)
        if (o == container.ptr())
          throw InputError(Problem{c.who_, name, "", "holds itself (a dict or list inside itself): the keys are "
                                                     "a tree, as in a file"});
      c.path_.push_back(container.ptr());
    }
    ~Enter() { c_.path_.pop_back(); }
    Enter(const Enter&) = delete;
    Enter& operator=(const Enter&) = delete;

   private:
    Converter& c_;
  };

  toml::array array(const std::string& key, py::handle list, int depth) {
    const Enter enter(*this, key, list);
    toml::array a;
    int index = 0;
    for (const py::handle v : list) put(a, fmt::format("{}[{}]", key, index++), "", v, depth + 1);
    return a;
  }

  template <typename Container>
  static void add(Container& c, const std::string& name, toml::node&& node) {
    if constexpr (std::is_same_v<Container, toml::table>) {
      c.insert_or_assign(name, std::move(node));
    } else {
      c.push_back(std::move(node));
    }
  }

  // One value of the dict (at `depth`) as the TOML node a file would hold there; TypeError naming the key
  // otherwise.
  template <typename Container>
  void put(Container& c, const std::string& key, const std::string& name, py::handle v, int depth) {
    if (depth > kMaxTomlDepth)
      throw InputError(Problem{who_, key, "",
                               fmt::format("nested more than {} levels deep (dicts and lists): at most {}, as in a file",
                                           kMaxTomlDepth, kMaxTomlDepth)});
    if (py::isinstance<py::dict>(v)) {
      add(c, name, table(key, v, depth));
    } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
      add(c, name, array(key, v, depth));
    } else if (py::isinstance<py::bool_>(v)) {
      add(c, name, toml::value<bool>(v.cast<bool>()));
    } else if (py::isinstance<py::str>(v) || py::isinstance(v, py::module_::import("os").attr("PathLike"))) {
      add(c, name,
          toml::value<std::string>(py::str(py::module_::import("os").attr("fspath")(v)).cast<std::string>()));
    } else {
      // int, float and numpy's scalars, as a scenario's values are read (key_value: numpy bools are bools).
      const KeyValue x = key_value(who_, key, v);
      if (const auto* b = std::get_if<bool>(&x)) add(c, name, toml::value<bool>(*b));
      else if (const auto* i = std::get_if<std::int64_t>(&x)) add(c, name, toml::value<std::int64_t>(*i));
      else if (const auto* d = std::get_if<double>(&x)) add(c, name, toml::value<double>(*d));
      else add(c, name, toml::value<std::string>(std::get<std::string>(x)));
    }
  }

  std::string who_;
  std::vector<PyObject*> path_;
};

}  // namespace

toml::table toml_table_of_dict(py::handle dict, const std::string& who) { return Converter(who).table("", dict, 0); }

}  // namespace stigmergy::python
