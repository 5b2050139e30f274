#include "run/run_command.hpp"

#include <cstdio>
#include <filesystem>

#include "output/run_folder.hpp"
#include "run/memory_estimate.hpp"
#include "run/setup.hpp"

namespace bearingsim::app {

void check_baseline(const std::filesystem::path& dir, const Scene& scene) {
  const std::string where = "--baseline " + dir.string();
  for (const char* file : {"results.h5", "scene.toml"})
    if (!std::filesystem::is_regular_file(dir / file))
      throw SceneError(where + ": no " + file + " (the folder of an earlier run)");
  const Scene base = Scene::from_file(dir / "scene.toml");
  for (const char* key : {"shaft.speed", "load.Fr", "load.Fx", "electrical.sample_rate"})
    if (base.number(key) != scene.number(key))
      throw SceneError(where + ": its " + key + " = " + std::to_string(base.number(key)) +
                       ", this scene's " + std::to_string(scene.number(key)) +
                       " (a baseline runs at the same load and speed)");
  for (const char* key : {"bearing.name", "electrical.model", "lubrication.model"})
    if (base.string(key) != scene.string(key))
      throw SceneError(where + ": its " + key + " = " + base.string(key) + ", this scene's " +
                       scene.string(key));
  // The baseline's extremes are the impact thresholds: over a shorter record they are lower,
  // and the run's own noise would strike.
  if (base.number("time.duration") < scene.number("time.duration"))
    throw SceneError(where +
                     ": its time.duration = " + std::to_string(base.number("time.duration")) +
                     " s, this scene's " + std::to_string(scene.number("time.duration")) +
                     " s (a baseline at least as long as the run)");
}

RunOutcome run_request(const RunRequest& request) {
  const Scene scene = Scene::load(request.scene_path, request.overrides);
  check_memory(plan_run(scene), request.allow_large_memory);
  output::check_run_folder(request.options.out_dir, request.options.overwrite, "--out");
  if (request.options.netlists_dir)
    output::check_output_folder(*request.options.netlists_dir, "--netlists");
  if (request.options.baseline_dir) check_baseline(*request.options.baseline_dir, scene);
  return run_scene(scene, request.options);
}

std::string one_line(const std::string& message) {
  std::string line;
  for (const char ch : message) {
    if (ch == '\n') {
      line += "\\n";
    } else if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", static_cast<unsigned char>(ch));
      line += escaped;
    } else {
      line += ch;
    }
  }
  return line;
}

}  // namespace bearingsim::app
