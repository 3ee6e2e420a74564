#include "io/scenario_toml.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "stigmergy/outputs.hpp"

namespace stigmergy {

namespace {

using Json = nlohmann::ordered_json;

std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\u{:04x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string toml_value(const Json& v) {
  if (v.is_string()) return toml_string(v.get<std::string>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  // (A TOML integer is 64-bit signed: a seed of a scenario file is below 2^63.)
  if (v.is_number_unsigned()) return fmt::format("{}", v.get<std::uint64_t>());
  if (v.is_number_integer()) return fmt::format("{}", v.get<std::int64_t>());
  if (v.is_number_float()) {
    // fmt's shortest round trip: "0.05", "1e-05", "inf"; a whole number gets ".0", so that it stays a float.
    std::string text = fmt::format("{}", v.get<double>());
    if (text.find_first_of(".eEin") == std::string::npos) text += ".0";
    return text;
  }
  if (v.is_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + toml_value(v[i]);
    return out + "]";
  }
  return "\"\"";
}

bool is_table_array(const Json& v) { return v.is_array() && !v.empty() && v[0].is_object(); }

void key_line(std::string& out, const std::string& key, const Json& v, const std::string& dotted,
              const std::map<std::string, std::string>& comments) {
  out += fmt::format("{} = {}", key, toml_value(v));
  if (const auto c = comments.find(dotted); c != comments.end()) out += "  # " + c->second;
  out += "\n";
}

// A table's scalar keys, then its arrays of tables ([[name.key]]), then its sub-tables.
void table(std::string& out, const std::string& name, const Json& t, const std::map<std::string, std::string>& comments) {
  for (const auto& [k, v] : t.items())
    if (!v.is_object() && !is_table_array(v)) key_line(out, k, v, name.empty() ? k : name + "." + k, comments);
  for (const auto& [k, v] : t.items()) {
    if (!is_table_array(v)) continue;
    const std::string full = name.empty() ? k : name + "." + k;
    for (const Json& item : v) {
      out += fmt::format("\n[[{}]]\n", full);
      table(out, full, item, comments);
    }
  }
  for (const auto& [k, v] : t.items()) {
    if (!v.is_object()) continue;
    const std::string full = name.empty() ? k : name + "." + k;
    out += fmt::format("\n[{}]\n", full);
    table(out, full, v, comments);
  }
}

}  // namespace

std::string scenario_toml(const Scenario& s, const std::string& network_file,
                          const std::map<std::string, std::string>& comments) {
  Json j = to_json(s);
  j.erase("source");
  j.erase("network");  // the network's values: a scenario file names the network's file instead
  Json ordered;
  for (const auto& [k, v] : j.items()) {
    ordered[k] = v;
    if (k == "controller" && !network_file.empty()) ordered["network"] = network_file;
  }
  std::string out;
  table(out, "", ordered, comments);
  return out;
}

std::string network_toml(const Network& n) {
  Json j = to_json(n);
  j.erase("source");
  for (Json& a : j["antibody"])
    if (a["idiotope_type"] == "none") a.erase("idiotope");
  std::string out;
  table(out, "", j, {});
  return out;
}

}  // namespace stigmergy
