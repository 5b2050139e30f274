// Scenes: TOML files that say what to simulate. Every key a scene may hold is declared
// once, in scene_keys(), with its type, default, unit, limits and meaning; every value is
// checked against its key's row when it is read (file, --set, default, catalogue), and
// the docs (docs/keys.md) are generated from the same table, so they cannot drift.
#pragma once

#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace bearingsim::app {

// A scene that cannot run: the message is one line naming the key and the problem.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class KeyType { number, integer, boolean, string, number_list };

// The values a number, integer or number-list key accepts: the interval from min to max,
// each end closed or open (an infinite end is open). A number must also be finite: no key
// means anything by inf or nan.
struct Limits {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false, max_open = false;

  bool bounded() const;         // not the whole line
  bool admits(double v) const;  // within the interval (nan never is)
  // "[0, 1)", "(0, inf)", "[1, 200]"; "any" for the whole line.
  std::string text() const;
};

struct KeySpec {
  std::string key;  // dotted: "load.Fr"
  KeyType type;
  std::string default_text;  // TOML literal, or a phrase for derived defaults ("catalogue")
  std::string unit;          // SI unit, "-" for none
  std::string doc;
  std::vector<std::string> choices = {};  // allowed strings, when it is an enumeration
  Limits limits = {};                     // numbers, integers and list items
};

// Checks one value against its key's limits (numbers must be finite); throws SceneError
// "WHERE: KEY: must be in [a, b] (got v)" ("WHERE: KEY: must be finite (got inf)").
// `where` is the scene file, "--set", or the catalogue file the value comes from.
void check_limits(const KeySpec& spec, double value, const std::string& where);
// The same for a key of scene_keys() by name (catalogue values: bearing.*, lubrication.*).
void check_limits(const std::string& key, double value, const std::string& where);

const std::vector<KeySpec>& scene_keys();

// The shortest decimal that reads back as the same double, as a TOML float ("1e-07",
// "0.3", "26100.0"): for values written into a scene or an override.
std::string toml_float(double x);
// The keys whose default is a physical model, with the paper's choice (a TOML literal) that
// `scene.models = "paper"` makes their default instead.
const std::map<std::string, std::string>& paper_model_defaults();
// The default as `bearingsim keys` prints it: "\"hertz3d\" (paper models: \"paper\")".
std::string key_default_phrase(const KeySpec& spec);
// The key table as Markdown (the body of docs/keys.md).
std::string scene_keys_markdown();

using SceneValue = std::variant<double, long long, bool, std::string, std::vector<double>>;

// The keys of one [[defects]] entry (an array of tables: any number of defects), declared
// like scene_keys(); written "defects[].kind" in the docs.
const std::vector<KeySpec>& defect_keys();

// One entry of an array of tables, its values checked against its keys.
class SceneTable {
 public:
  SceneTable(const std::vector<KeySpec>* keys, std::string where)
      : keys_(keys), where_(std::move(where)) {}
  double number(const std::string& key) const;
  long long integer(const std::string& key) const;
  std::string string(const std::string& key) const;
  bool is_set(const std::string& key) const { return values_.count(key) > 0; }
  const std::string& where() const { return where_; }  // "defects[1]"
  std::map<std::string, SceneValue>& values() { return values_; }
  const std::map<std::string, SceneValue>& values() const { return values_; }

 private:
  SceneValue value_or_default(const std::string& key) const;
  const std::vector<KeySpec>* keys_;
  std::string where_;
  std::map<std::string, SceneValue> values_;
};

class Scene {
 public:
  // The scene's text (a file, or the embedded default), then `key=value` overrides.
  static Scene from_text(const std::string& toml_text, const std::string& origin,
                         const std::vector<std::string>& overrides = {});
  static Scene from_file(const std::filesystem::path& path,
                         const std::vector<std::string>& overrides = {});
  static Scene embedded_default(const std::vector<std::string>& overrides = {});
  // The CLI's SCENE argument: a file, or the embedded default when the path is empty.
  static Scene load(const std::string& path, const std::vector<std::string>& overrides = {});

  double number(const std::string& key) const;
  long long integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  std::string string(const std::string& key) const;
  std::vector<double> number_list(const std::string& key) const;
  bool is_set(const std::string& key) const { return values_.count(key) > 0; }
  // The [[defects]] entries, in the scene's order.
  const std::vector<SceneTable>& defects() const { return defects_; }
  // The scene without its [[defects]] (a diagnosis baseline's healthy twin).
  void remove_defects() { defects_.clear(); }

  const std::string& origin() const { return origin_; }
  const std::string& text() const { return text_; }  // as read, before overrides
  const std::vector<std::string>& overrides() const { return overrides_; }
  // Every key with its effective value, as TOML (what ran, written beside the results).
  std::string effective_toml() const;
  void set(const std::string& key, SceneValue value);  // checked like an override

 private:
  const KeySpec& spec(const std::string& key) const;
  SceneValue value_or_default(const std::string& key) const;
  std::map<std::string, SceneValue> values_;
  std::vector<SceneTable> defects_;
  std::string origin_, text_;
  std::vector<std::string> overrides_;
};

// The folder holding bearings/, materials/, scenes/: $BEARINGSIM_DATA, else the source
// tree's data/ (compiled in), else ../share/bearingsim/data beside the executable.
std::filesystem::path data_directory();

}  // namespace bearingsim::app
