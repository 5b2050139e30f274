// `bearingsim sweep`: one run per combination of the varied keys' values, each in its own
// folder, and a table of the summaries' figures against the values.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "run/run.hpp"
#include "scene/scene.hpp"

namespace bearingsim::app {

struct Variation {
  std::string key;
  std::vector<std::string> values;  // as written on the command line (TOML literals)
};

// "load.Fr=-2000,-4000" → {load.Fr, {-2000, -4000}}; throws SceneError when malformed.
Variation parse_variation(const std::string& text);

struct SweepOptions {
  std::filesystem::path out_dir = "sweep";
  bool quiet = false;
};

// Every scene is checked before the first run starts. Returns the CLI's exit code: that of
// the first run that did not complete, else 0.
int run_sweep(const std::string& scene_path, const std::vector<std::string>& overrides,
              const std::vector<Variation>& variations, const SweepOptions& options);

}  // namespace bearingsim::app
