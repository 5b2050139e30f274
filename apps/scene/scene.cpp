#include "scene/scene.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bearingsim/embedded_scene.hpp"
#include "install_paths.hpp"
#include "scene/key_table.hpp"
#include "support/registry.hpp"

namespace bearingsim::app {
namespace {

using K = KeyType;

const std::map<std::string, std::size_t>& key_index() {
  static const std::map<std::string, std::size_t> index = [] {
    std::map<std::string, std::size_t> m;
    const auto& keys = scene_keys();
    for (std::size_t i = 0; i < keys.size(); ++i) m[keys[i].key] = i;
    return m;
  }();
  return index;
}

const char* type_name(KeyType t) {
  switch (t) {
    case K::number:
      return "a number";
    case K::integer:
      return "an integer";
    case K::boolean:
      return "true or false";
    case K::string:
      return "a string";
    case K::number_list:
      return "a list of numbers";
  }
  return "?";
}

// A limit or a value as the messages and docs/keys.md print it: integers in full, others
// in their shortest exact form.
std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string((long long)v);
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  return std::string(buffer, end);
}

SceneError limit_error(const KeySpec& spec, const std::string& got, const std::string& where) {
  const std::string key = where.empty() ? spec.key : where + ": " + spec.key;
  return SceneError(key + ": must be in " + spec.limits.text() + " (got " + got + ")");
}

// "unknown key 'load.Frr'; did you mean 'load.Fr'? (every key is listed ...)"
SceneError unknown_key(const std::string& prefix, const std::string& key,
                       const std::vector<KeySpec>& keys, const std::string& shown_prefix = "") {
  std::vector<std::string> names;
  for (const KeySpec& k : keys) names.push_back(k.key);
  const std::string near = support::nearest_name(key, names);
  return SceneError(prefix + "unknown key '" + shown_prefix + key + "'" +
                    (near.empty() ? "" : "; did you mean '" + shown_prefix + near + "'?") +
                    " (every key is listed by `bearingsim keys` and in docs/keys.md)");
}

std::string describe(const toml::node& node) {
  if (node.is_string()) return "a string";
  if (node.is_integer()) return "an integer";
  if (node.is_floating_point()) return "a number";
  if (node.is_boolean()) return "a boolean";
  if (node.is_array()) return "a list";
  if (node.is_table()) return "a table";
  return "a value";
}

// Converts a TOML node to the key's type and checks it against the key's limits, or throws
// naming the key.
SceneValue convert(const KeySpec& spec, const toml::node& node, const std::string& where) {
  auto wrong = [&]() -> SceneError {
    return SceneError(where + ": " + spec.key + " must be " + type_name(spec.type) + ", got " +
                      describe(node));
  };
  switch (spec.type) {
    case K::number: {
      double v = 0.0;
      if (auto d = node.value_exact<double>())
        v = *d;
      else if (auto i = node.value_exact<int64_t>())
        v = double(*i);
      else
        throw wrong();
      check_limits(spec, v, where);
      return v;
    }
    case K::integer:
      if (auto v = node.value_exact<int64_t>()) {
        if (!spec.limits.admits(double(*v))) throw limit_error(spec, std::to_string(*v), where);
        return (long long)*v;
      }
      throw wrong();
    case K::boolean:
      if (auto v = node.value_exact<bool>()) return *v;
      throw wrong();
    case K::string: {
      auto v = node.value_exact<std::string>();
      if (!v) throw wrong();
      if (!spec.choices.empty() &&
          std::find(spec.choices.begin(), spec.choices.end(), *v) == spec.choices.end())
        throw SceneError(where + ": " + spec.key + ": " +
                         support::unknown_name_message("", *v, spec.choices));
      return *v;
    }
    case K::number_list: {
      const toml::array* array = node.as_array();
      if (!array) throw wrong();
      std::vector<double> out;
      for (const toml::node& item : *array) {
        if (auto v = item.value_exact<double>())
          out.push_back(*v);
        else if (auto i = item.value_exact<int64_t>())
          out.push_back(double(*i));
        else
          throw SceneError(where + ": " + spec.key + " must be a list of numbers");
        check_limits(spec, out.back(), where);
      }
      return out;
    }
  }
  throw wrong();
}

// One [[defects]] entry: every key known, each of its type.
SceneTable read_defect(const toml::node& node, std::size_t index, const std::string& where) {
  SceneTable entry(&defect_keys(), "defects[" + std::to_string(index) + "]");
  const toml::table* table = node.as_table();
  if (!table) throw SceneError(where + ": defects must be an array of tables ([[defects]])");
  for (const auto& [name, value] : *table) {
    const std::string key(name.str());
    const auto& keys = defect_keys();
    const auto it =
        std::find_if(keys.begin(), keys.end(), [&](const KeySpec& k) { return k.key == key; });
    if (it == keys.end()) throw unknown_key(where + ": ", key, keys, entry.where() + ".");
    KeySpec named = *it;
    named.key = entry.where() + "." + key;
    entry.values()[key] = convert(named, value, where);
  }
  if (!entry.is_set("kind")) throw SceneError(where + ": " + entry.where() + ".kind is missing");
  return entry;
}

void collect(const toml::table& table, const std::string& prefix, const std::string& where,
             std::map<std::string, SceneValue>& out) {
  for (const auto& [name, node] : table) {
    const std::string key =
        prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    if (key == "defects") continue;  // an array of tables, read by read_defect
    if (const toml::table* sub = node.as_table()) {
      collect(*sub, key, where, out);
      continue;
    }
    auto it = key_index().find(key);
    if (it == key_index().end()) throw unknown_key(where + ": ", key, scene_keys());
    out[key] = convert(scene_keys()[it->second], node, where);
  }
}

std::string toml_literal(const SceneValue& v) {
  std::ostringstream os;
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::string>) {
          os << toml::value<std::string>(x);
        } else if constexpr (std::is_same_v<T, bool>) {
          os << (x ? "true" : "false");
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          os << "[";
          for (std::size_t i = 0; i < x.size(); ++i) os << (i ? ", " : "") << toml_float(x[i]);
          os << "]";
        } else if constexpr (std::is_same_v<T, double>) {
          os << toml_float(x);
        } else {
          os << x;
        }
      },
      v);
  return os.str();
}

}  // namespace

// The shortest decimal that reads back as the same double (std::to_chars), as a TOML float:
// "0.3", not "0.29999999999999999"; "26100.0", not "26100".
std::string toml_float(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
  std::string text(buffer, end);
  if (text.find_first_of(".eE") == std::string::npos) text += ".0";
  return text;
}

const std::vector<KeySpec>& scene_keys() {
  static const std::vector<KeySpec> keys = make_keys();
  return keys;
}

bool Limits::bounded() const {
  return std::isfinite(min) || std::isfinite(max);
}

bool Limits::admits(double v) const {
  const bool above_min = min_open ? v > min : v >= min;
  const bool below_max = max_open ? v < max : v <= max;
  return above_min && below_max;
}

std::string Limits::text() const {
  if (!bounded()) return "any";
  return std::string(min_open || !std::isfinite(min) ? "(" : "[") + number_text(min) + ", " +
         number_text(max) + (max_open || !std::isfinite(max) ? ")" : "]");
}

void check_limits(const KeySpec& spec, double value, const std::string& where) {
  if (!std::isfinite(value)) {
    const std::string key = where.empty() ? spec.key : where + ": " + spec.key;
    throw SceneError(key + ": must be finite (got " + number_text(value) + ")");
  }
  if (!spec.limits.admits(value)) throw limit_error(spec, number_text(value), where);
}

void check_limits(const std::string& key, double value, const std::string& where) {
  const auto it = key_index().find(key);
  if (it == key_index().end()) throw std::logic_error("scene key not declared: " + key);
  check_limits(scene_keys()[it->second], value, where);
}

SceneValue SceneTable::value_or_default(const std::string& key) const {
  auto it = values_.find(key);
  if (it != values_.end()) return it->second;
  for (const KeySpec& k : *keys_)
    if (k.key == key) {
      toml::table parsed = toml::parse("v = " + k.default_text);
      return convert(k, *parsed.get("v"), "default");
    }
  throw std::logic_error("table key not declared: " + key);
}
double SceneTable::number(const std::string& key) const {
  return std::get<double>(value_or_default(key));
}
long long SceneTable::integer(const std::string& key) const {
  return std::get<long long>(value_or_default(key));
}
std::string SceneTable::string(const std::string& key) const {
  return std::get<std::string>(value_or_default(key));
}

const std::map<std::string, std::string>& paper_model_defaults() {
  // The paper's choice for each key whose default is a physical model (docs/model.md §13).
  static const std::map<std::string, std::string> table = {
      {"contact.ball_race_stiffness", "\"paper\""},
      {"contact.normal_damping", "\"micro_contact\""},
      {"electrical.model", "\"paper\""},
      {"materials.ball", "\"steel\""},
      {"materials.rings", "\"steel\""},
  };
  return table;
}

std::string key_default_phrase(const KeySpec& spec) {
  const auto& paper = paper_model_defaults();
  const auto it = paper.find(spec.key);
  if (it == paper.end()) return spec.default_text;
  return spec.default_text + " (paper models: " + it->second + ")";
}

namespace {
// The limits column of docs/keys.md: an interval, the allowed strings, or "-".
std::string limits_markdown(const KeySpec& k) {
  switch (k.type) {
    case K::number:
      return k.limits.bounded() ? k.limits.text() : "finite";
    case K::integer:
      return k.limits.text();
    case K::number_list:
      return (k.limits.bounded() ? k.limits.text() : "finite") + " each";
    case K::string: {
      if (k.choices.empty()) return "-";
      std::string out;
      for (const auto& c : k.choices) out += (out.empty() ? "`" : ", `") + c + "`";
      return out;
    }
    case K::boolean:
      return "-";
  }
  return "-";
}

void key_rows_markdown(std::ostream& os, const std::vector<KeySpec>& keys,
                       const std::string& prefix) {
  for (const KeySpec& k : keys) {
    std::string default_cell = "`" + k.default_text + "`";
    if (prefix.empty())
      if (const auto paper = paper_model_defaults().find(k.key);
          paper != paper_model_defaults().end())
        default_cell += " (paper models: `" + paper->second + "`)";
    os << "| `" << prefix << k.key << "` | " << type_name(k.type) << " | " << default_cell << " | "
       << k.unit << " | " << limits_markdown(k) << " | " << k.doc << " |\n";
  }
}
}  // namespace

std::string scene_keys_markdown() {
  std::ostringstream os;
  os << "| key | type | default | unit | limits | meaning |\n|---|---|---|---|---|---|\n";
  key_rows_markdown(os, scene_keys(), "");
  key_rows_markdown(os, defect_keys(), "defects[].");
  return os.str();
}

Scene Scene::from_text(const std::string& toml_text, const std::string& origin,
                       const std::vector<std::string>& overrides) {
  Scene scene;
  scene.origin_ = origin;
  scene.text_ = toml_text;
  toml::table table;
  try {
    table = toml::parse(toml_text, origin);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << origin << ":" << e.source().begin.line << ": malformed TOML: " << e.description();
    throw SceneError(os.str());
  }
  collect(table, "", origin, scene.values_);
  if (const toml::node* defects = table.get("defects")) {
    const toml::array* array = defects->as_array();
    if (!array) throw SceneError(origin + ": defects must be an array of tables ([[defects]])");
    for (std::size_t i = 0; i < array->size(); ++i)
      scene.defects_.push_back(read_defect(*array->get(i), i, origin));
  }
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw SceneError("--set " + o + ": expected key=value");
    const std::string key = o.substr(0, eq), text = o.substr(eq + 1);
    auto it = key_index().find(key);
    if (it == key_index().end()) throw unknown_key("--set: ", key, scene_keys());
    const KeySpec& spec = scene_keys()[it->second];
    // The value is read as TOML; a bare word for a string key is taken as that string.
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + text);
    } catch (const toml::parse_error&) {
      if (spec.type != K::string) throw SceneError("--set " + key + ": cannot read '" + text + "'");
      parsed = toml::table{{"v", text}};
    }
    if (spec.type == K::string && !parsed["v"].is_string()) parsed = toml::table{{"v", text}};
    scene.values_[key] = convert(spec, *parsed.get("v"), "--set");
    scene.overrides_.push_back(o);
  }
  return scene;
}

Scene Scene::from_file(const std::filesystem::path& path,
                       const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw SceneError(path.string() + ": cannot open the scene file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return from_text(buffer.str(), path.string(), overrides);
}

Scene Scene::embedded_default(const std::vector<std::string>& overrides) {
  return from_text(kEmbeddedDefaultScene, "<embedded default scene>", overrides);
}

Scene Scene::load(const std::string& path, const std::vector<std::string>& overrides) {
  if (!path.empty() && std::filesystem::is_directory(path))
    throw SceneError("scene: '" + path + "' is a folder, not a scene file");
  return path.empty() ? embedded_default(overrides) : from_file(path, overrides);
}

const KeySpec& Scene::spec(const std::string& key) const {
  auto it = key_index().find(key);
  if (it == key_index().end()) throw std::logic_error("scene key not declared: " + key);
  return scene_keys()[it->second];
}

SceneValue Scene::value_or_default(const std::string& key) const {
  const KeySpec& s = spec(key);
  auto it = values_.find(key);
  if (it != values_.end()) return it->second;
  if (s.default_text == "catalogue")
    throw std::logic_error(key + " has no default of its own (it comes from the catalogue)");
  std::string default_text = s.default_text;
  if (const auto paper = paper_model_defaults().find(key); paper != paper_model_defaults().end())
    if (const auto models = values_.find("scene.models");
        models != values_.end() && std::get<std::string>(models->second) == "paper")
      default_text = paper->second;
  toml::table parsed = toml::parse("v = " + default_text);
  return convert(s, *parsed.get("v"), "default");
}

double Scene::number(const std::string& key) const {
  return std::get<double>(value_or_default(key));
}
long long Scene::integer(const std::string& key) const {
  return std::get<long long>(value_or_default(key));
}
bool Scene::boolean(const std::string& key) const {
  return std::get<bool>(value_or_default(key));
}
std::string Scene::string(const std::string& key) const {
  return std::get<std::string>(value_or_default(key));
}
std::vector<double> Scene::number_list(const std::string& key) const {
  return std::get<std::vector<double>>(value_or_default(key));
}

void Scene::set(const std::string& key, SceneValue value) {
  const KeySpec& s = spec(key);
  if (const double* v = std::get_if<double>(&value)) check_limits(s, *v, "set");
  if (const long long* v = std::get_if<long long>(&value); v && !s.limits.admits(double(*v)))
    throw limit_error(s, std::to_string(*v), "set");
  values_[key] = std::move(value);
}

std::string Scene::effective_toml() const {
  // Grouped by table, in the declaration order of the keys.
  std::ostringstream os;
  std::string table;
  for (const KeySpec& k : scene_keys()) {
    auto it = values_.find(k.key);
    if (it == values_.end() && k.default_text == "catalogue") continue;
    const auto dot = k.key.find('.');
    const std::string t = k.key.substr(0, dot);
    if (t != table) {
      os << (table.empty() ? "" : "\n") << "[" << t << "]\n";
      table = t;
    }
    os << k.key.substr(dot + 1) << " = " << toml_literal(value_or_default(k.key)) << "\n";
  }
  for (const SceneTable& d : defects_) {
    os << "\n[[defects]]\n";
    for (const KeySpec& k : defect_keys())
      if (d.is_set(k.key)) os << k.key << " = " << toml_literal(d.values().at(k.key)) << "\n";
  }
  return os.str();
}

std::filesystem::path data_directory() {
  if (const char* env = std::getenv("BEARINGSIM_DATA"); env && *env) return env;
  if (const auto share = installed_share_directory(); !share.empty()) return share / "data";
  std::filesystem::path compiled = BEARINGSIM_DATA_DIR;
  if (std::filesystem::exists(compiled / "bearings")) return compiled;
  return compiled;  // the error about a missing catalogue file names this path
}

}  // namespace bearingsim::app
