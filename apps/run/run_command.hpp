// What `bearingsim run` does, shared by the CLI and the Python package (python/), so the two
// run a scene the same way and fail with the same one-line messages.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "run/run.hpp"
#include "scene/scene.hpp"

namespace bearingsim::app {

struct RunRequest {
  std::string scene_path;              // empty: the embedded default scene
  std::vector<std::string> overrides;  // KEY=VALUE, as --set takes them
  RunOptions options;
  bool allow_large_memory = false;
};

// A diagnosis baseline (docs/model.md §11.3) is an earlier run of the same bearing at the
// same load and speed, sampled alike and at least as long: its folder holds a results.h5 and
// a scene.toml whose keys agree. Throws SceneError naming --baseline (exit 2).
void check_baseline(const std::filesystem::path& dir, const Scene& scene);

// Loads the scene with its overrides, checks the memory estimate and the output folders
// before the set-up (which can take seconds), then runs it. Bad input throws SceneError or
// output::OutputPathError (the CLI's exit 2) before anything is written.
RunOutcome run_request(const RunRequest& request);

// A message as one line, whatever it quotes: control characters (a newline in a --set
// value) shown escaped. The CLI prints it after "bearingsim: error: ".
std::string one_line(const std::string& message);

}  // namespace bearingsim::app
