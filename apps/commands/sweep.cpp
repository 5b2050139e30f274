#include "commands/sweep.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "commands/cases.hpp"
#include "output/json_file.hpp"
#include "run/setup.hpp"

namespace bearingsim::app {
namespace {

using nlohmann::json;

// The figures a sweep tabulates, by their path in summary.json.
const std::vector<std::pair<std::string, std::string>> kColumns = {
    {"Qmax_N", "/load_distribution/Qmax_N"},
    {"loaded_balls", "/load_distribution/loaded_balls"},
    {"theory_Qmax_N", "/theory/Qmax_N"},
    {"cage_rad_s", "/kinematics/cage_rad_s"},
    {"cage_theory_rad_s", "/kinematics/cage_theory_rad_s"},
    {"R_mean_ohm", "/electrical/R_mean_ohm"},
    {"R_rms_ohm", "/electrical/R_rms_ohm"},
    {"R_std_ohm", "/electrical/R_std_ohm"},
    {"R_min_ohm", "/electrical/R_min_ohm"},
    {"R_max_ohm", "/electrical/R_max_ohm"},
    {"conducting_balls_mean", "/electrical/conducting_balls_mean"},
    {"open_samples", "/electrical/open_samples"},
    // Lubricated contacts (lubrication.model = "film"); empty for dry runs.
    {"impedance_ohm", "/electrical/impedance_ohm"},
    {"phase_deg", "/electrical/phase_deg"},
    {"capacitance_F", "/electrical/capacitance_F"},
    {"lambda_mean", "/electrical/lambda/mean"},
    {"regime", "/electrical/regime"},
    {"wall_s", "/timing/wall_s"},
};

}  // namespace

std::string folder_name(const Combination& combo) {
  std::string name;
  for (const auto& [k, v] : combo) {
    if (!name.empty()) name += "_";
    std::string value = v;
    for (char& c : value)
      if (c == '/' || c == ' ' || c == '"') c = '_';
    name += k + "=" + value;
  }
  return name;
}

std::vector<Combination> combinations(const std::vector<Variation>& variations) {
  std::vector<Combination> combos = {{}};
  for (const Variation& v : variations) {
    std::vector<Combination> next;
    for (const auto& c : combos)
      for (const std::string& value : v.values) {
        auto extended = c;
        extended.emplace_back(v.key, value);
        next.push_back(extended);
      }
    combos = std::move(next);
  }
  return combos;
}

Variation parse_variation(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw SceneError("--vary " + text + ": expected KEY=V1,V2,...");
  Variation v;
  v.key = text.substr(0, eq);
  std::stringstream values(text.substr(eq + 1));
  std::string item;
  while (std::getline(values, item, ','))
    if (!item.empty()) v.values.push_back(item);
  if (v.values.empty()) throw SceneError("--vary " + text + ": no values");
  return v;
}

json variations_json(const std::vector<Variation>& variations) {
  json out = json::array();
  for (const Variation& v : variations) out.push_back({{"key", v.key}, {"values", v.values}});
  return out;
}

std::vector<Variation> variations_from_json(const json& j) {
  std::vector<Variation> out;
  for (const json& v : j)
    out.push_back({v.at("key").get<std::string>(), v.at("values").get<std::vector<std::string>>()});
  return out;
}

std::vector<CaseSpec> case_specs(const std::vector<Combination>& combos) {
  std::vector<CaseSpec> cases;
  for (const auto& combo : combos) {
    CaseSpec c{folder_name(combo), {}};
    for (const auto& [k, v] : combo) c.settings.push_back(k + "=" + v);
    cases.push_back(std::move(c));
  }
  return cases;
}

int first_failure(const std::vector<CaseResult>& results) {
  for (const CaseResult& r : results)
    if (r.status != "not run" && r.exit_code != exit_ok) return r.exit_code;
  return exit_ok;
}

namespace {

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c == '\n' ? ' ' : c;
  }
  return out + "\"";
}

}  // namespace

int write_sweep_table(const std::filesystem::path& out_dir,
                      const std::vector<Variation>& variations,
                      const std::vector<CaseResult>& results) {
  const std::vector<Combination> combos = combinations(variations);
  json rows = json::array();
  std::ofstream csv(out_dir / "sweep.csv.part");
  for (const Variation& v : variations) csv << v.key << ",";
  csv << "status";
  for (const auto& [name, path] : kColumns) csv << "," << name;
  csv << ",error\n";
  for (std::size_t i = 0; i < combos.size(); ++i) {
    const auto& combo = combos[i];
    const CaseResult& outcome = results[i];
    json row;
    for (const auto& [k, v] : combo) {
      row[k] = json::parse(v, nullptr, false).is_discarded() ? json(v) : json::parse(v);
      csv << v << ",";
    }
    row["status"] = outcome.status;
    row["folder"] = folder_name(combo);
    if (!outcome.error.empty()) row["error"] = outcome.error;
    csv << outcome.status;
    for (const auto& [column, path] : kColumns) {
      const json::json_pointer pointer(path);
      const json value = outcome.summary.is_object() && outcome.summary.contains(pointer)
                             ? outcome.summary[pointer]
                             : json(nullptr);
      row[column] = value;
      csv << ",";
      if (!value.is_null()) csv << value.dump();
    }
    csv << "," << csv_text(outcome.error) << "\n";
    rows.push_back(row);
  }
  csv.close();
  std::filesystem::rename(out_dir / "sweep.csv.part", out_dir / "sweep.csv");
  const int exit_code = first_failure(results);
  json table = {{"varied", json::array()}, {"runs", rows}, {"complete", exit_code == exit_ok}};
  for (const Variation& v : variations) table["varied"].push_back(v.key);
  output::write_json_atomically(out_dir / "sweep.json", table);
  return exit_code;
}

int run_sweep(const std::string& scene_path, const std::vector<std::string>& overrides,
              const std::vector<Variation>& variations, const SweepOptions& options) {
  if (variations.empty()) throw SceneError("sweep: give at least one --vary KEY=V1,V2,...");
  if (options.jobs < 1) throw SceneError("--jobs must be >= 1");
  const std::vector<Combination> combos = combinations(variations);
  auto scene_for = [&](const auto& combo) {
    std::vector<std::string> all = overrides;
    for (const auto& [k, v] : combo) all.push_back(k + "=" + v);
    return Scene::load(scene_path, all);
  };
  // Check every scene first: a typo in the last value must not cost the first runs.
  for (const auto& combo : combos) {
    try {
      plan_run(scene_for(combo));
    } catch (const SceneError& e) {
      throw SceneError("sweep " + folder_name(combo) + ": " + e.what());
    }
  }

  const CaseRunOptions run = case_run_options(scene_path, overrides, options, "sweep");
  std::filesystem::create_directories(options.out_dir);
  if (cluster_rank().rank == 0)  // what `bearingsim collect` needs to make the table
    output::write_json_atomically(options.out_dir / "plan.json",
                                  {{"kind", "sweep"}, {"varied", variations_json(variations)}});
  const std::vector<CaseResult> results = run_cases(run, case_specs(combos));
  if (!writes_table(run)) return first_failure(results);
  return write_sweep_table(options.out_dir, variations, results);
}

}  // namespace bearingsim::app
