// The run driver: scene → packings → DEM loop → HDF5 frames and a JSON summary.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "scene/scene.hpp"

namespace bearingsim::app {

struct RunOptions {
  std::filesystem::path out_dir = "out";
  bool quiet = false;
  // Clear an earlier run's files in out_dir (else such a folder is refused, exit 2).
  bool overwrite = false;
  // One SPICE netlist per electrical sample in [electrical.netlists_from, .._to].
  std::optional<std::filesystem::path> netlists_dir;
  // The netlist of the last sample (the run's final state), for `bearingsim netlist`.
  std::optional<std::filesystem::path> final_netlist;
  // Called with the fraction of the run done, at most every 0.1 s, also when quiet (the
  // Python package's progress callback).
  std::function<void(double fraction)> on_progress;
};

// Exit codes of the CLI.
enum ExitCode : int {
  exit_ok = 0,
  exit_bad_input = 2,
  exit_run_failed = 3,
  exit_interrupted = 130
};

struct RunOutcome {
  int exit_code = exit_ok;
  std::string status;     // "complete", "interrupted", "failed"
  std::string error;      // one line, when failed
  bool settled = false;   // stopped early, settled (time.stop_when_settled)
  double end_time = 0.0;  // [s] the model's time at the end
  nlohmann::json summary;
};

// Throws SceneError for bad input before anything is written to out_dir. Once the run has
// started, a failure (watchdog) or an interruption (SIGINT/SIGTERM) keeps what was written
// and is reported in the outcome and in the summary's "status".
RunOutcome run_scene(const Scene& scene, const RunOptions& options);

// Peak resident set size of this process [MB].
double peak_rss_mb();

}  // namespace bearingsim::app
