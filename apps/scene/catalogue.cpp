#include "scene/catalogue.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "mechanics/bearing/bearing_config.hpp"

namespace bearingsim::app {

namespace {

// One catalogue a scene names: the key holding the name, the folder of data/, and the scene
// keys PREFIX + field its fields fill.
struct CatalogueKind {
  std::string name_key;  // "materials.ball"
  std::string folder;    // "materials"
  std::string prefix;    // "materials.ball_"
  std::vector<std::string> fields;
  std::vector<std::string> integer_fields = {};
};

// Fields a bearing file may leave out, with the value a bearing then has.
std::optional<double> optional_bearing_field(const std::string& field) {
  const mechanics::BearingGeometry defaults;
  if (field == "inner_groove_conformity") return defaults.inner_groove_conformity;
  if (field == "outer_groove_conformity") return defaults.outer_groove_conformity;
  return std::nullopt;
}

const std::vector<CatalogueKind>& catalogue_kinds() {
  static const std::vector<std::string> material = {"youngs_modulus", "poisson_ratio", "density",
                                                    "conductivity"};
  static const std::vector<CatalogueKind> kinds = {
      {"bearing.name",
       "bearings",
       "bearing.",
       {"balls", "ball_radius", "cage_radius", "inner_race_radius", "outer_race_radius",
        "inner_ring_thickness", "outer_ring_thickness", "depth", "inner_groove_conformity",
        "outer_groove_conformity"},
       {"balls"}},
      {"materials.ball", "materials", "materials.ball_", material},
      {"materials.rings", "materials", "materials.rings_", material},
      {"materials.cage", "materials", "materials.cage_", material},
      {"lubrication.lubricant",
       "lubricants",
       "lubrication.",
       {"viscosity", "pressure_viscosity", "relative_permittivity", "resistivity"}},
  };
  return kinds;
}

// A catalogue file: a flat TOML table whose keys must all be known.
toml::table read_catalogue(const CatalogueKind& kind, const std::string& name) {
  const std::string& key = kind.name_key;
  // A catalogue name names a file of data/KIND/, never a path out of it.
  if (name.empty() || name.find('/') != std::string::npos || name.front() == '.')
    throw SceneError(key + " = \"" + name + "\": not a catalogue name (no '/', no leading '.')");
  // A file name has at most 255 bytes; longer, the file system refuses to look it up.
  if (name.size() > 200)
    throw SceneError(key + ": not a catalogue name (" + std::to_string(name.size()) +
                     " characters; at most 200)");
  const auto path = data_directory() / kind.folder / (name + ".toml");
  std::error_code lookup_error;
  if (!std::filesystem::exists(path, lookup_error))
    throw SceneError(key + " = \"" + name + "\": no such file " + path.string());
  toml::table table;
  try {
    table = toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    throw SceneError(path.string() + ": malformed TOML: " + std::string(e.description()));
  }
  for (const auto& [k, v] : table) {
    const std::string field(k.str());
    if (field != "description" &&
        std::find(kind.fields.begin(), kind.fields.end(), field) == kind.fields.end())
      throw SceneError(path.string() + ": unknown key '" + field + "'");
  }
  return table;
}

// Sets the fields of one catalogue the scene does not set.
void fill_from_catalogue(const CatalogueKind& kind, Scene& scene) {
  const bool all_set =
      std::all_of(kind.fields.begin(), kind.fields.end(),
                  [&](const std::string& f) { return scene.is_set(kind.prefix + f); });
  if (all_set) return;
  const std::string name = scene.string(kind.name_key);
  const toml::table table = read_catalogue(kind, name);
  const std::string file = "data/" + kind.folder + "/" + name + ".toml";
  for (const std::string& field : kind.fields) {
    const std::string key = kind.prefix + field;
    if (scene.is_set(key)) continue;
    const bool integer = std::find(kind.integer_fields.begin(), kind.integer_fields.end(), field) !=
                         kind.integer_fields.end();
    if (integer) {
      const auto v = table[field].value<std::int64_t>();
      if (!v) throw SceneError(file + ": missing integer '" + field + "'");
      check_limits(key, double(*v), file);
      scene.set(key, static_cast<long long>(*v));
      continue;
    }
    std::optional<double> v = table[field].value<double>();
    if (!v && !table.contains(field)) v = optional_bearing_field(field);
    if (!v) throw SceneError(file + ": missing number '" + field + "'");
    check_limits(key, *v, file);
    scene.set(key, *v);
  }
}

}  // namespace

Scene with_catalogue_values(const Scene& scene) {
  Scene resolved = scene;
  for (const CatalogueKind& kind : catalogue_kinds()) fill_from_catalogue(kind, resolved);
  return resolved;
}

}  // namespace bearingsim::app
