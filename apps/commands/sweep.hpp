// `bearingsim sweep`: one run per combination of the varied keys' values, each in its own
// folder, and a table of the summaries' figures against the values.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "commands/cases.hpp"
#include "run/run.hpp"
#include "scene/scene.hpp"

namespace bearingsim::app {

struct Variation {
  std::string key;
  std::vector<std::string> values;  // as written on the command line (TOML literals)
};

// "load.Fr=-2000,-4000" → {load.Fr, {-2000, -4000}}; throws SceneError when malformed.
Variation parse_variation(const std::string& text);

// One run's settings: (key, value) pairs, and the folder name they make ("k1=v1_k2=v2").
using Combination = std::vector<std::pair<std::string, std::string>>;
std::vector<Combination> combinations(const std::vector<Variation>& variations);
std::string folder_name(const Combination& combination);

struct SweepOptions {
  std::filesystem::path out_dir = "sweep";
  bool quiet = false;
  bool overwrite = false;         // the runs may replace earlier runs in their folders
  int jobs = 1;                   // cases at a time (child processes)
  Shard shard;                    // one part of a batch job array: no table (`bearingsim collect`)
  std::filesystem::path program;  // the CLI the cases run in when jobs > 1 (empty: this one)
  // The sweep's fraction done and its stop (CaseRunOptions: the Python package's).
  std::function<void(double fraction)> on_progress;
  std::function<bool()> stop_requested;
};

// Every scene is checked before the first run starts. A case that does not complete is
// reported in the table and the others still run. Returns the CLI's exit code: that of the
// first case (in table order) that did not complete, else 0. Under MPI the cases are
// spread over the ranks and rank 0 writes the table (cases.hpp).
int run_sweep(const std::string& scene_path, const std::vector<std::string>& overrides,
              const std::vector<Variation>& variations, const SweepOptions& options);

// sweep.csv and sweep.json from the cases' outcomes (in combination order); returns the
// sweep's exit code.
int write_sweep_table(const std::filesystem::path& out_dir,
                      const std::vector<Variation>& variations,
                      const std::vector<CaseResult>& results);

// For study.cpp and collect: the variations as plan.json keeps them, the cases of a set
// of combinations, the exit code of the first case that did not complete.
nlohmann::json variations_json(const std::vector<Variation>& variations);
std::vector<Variation> variations_from_json(const nlohmann::json& j);
std::vector<CaseSpec> case_specs(const std::vector<Combination>& combos);
int first_failure(const std::vector<CaseResult>& results);

}  // namespace bearingsim::app
