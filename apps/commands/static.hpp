// `bearingsim static`: the bearing's static equilibrium solved directly, without time
// stepping: rigid rings by KINSOL in milliseconds (docs/model.md §5.4), elastic rings by
// Newton on the bonded rings with a sparse Cholesky in seconds (§5.6).
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>

#include "scene/scene.hpp"

namespace bearingsim::app {

struct StaticOptions {
  std::filesystem::path out_dir = "out";
  bool quiet = false;
};

// Writes out_dir/summary.json (load_distribution, theory, solver, timing) and returns it.
// Throws SceneError for bad input; a solve that does not converge is reported in the
// summary (status "failed") and by the CLI's exit code 3.
nlohmann::json run_static(const Scene& scene, const StaticOptions& options);

}  // namespace bearingsim::app
