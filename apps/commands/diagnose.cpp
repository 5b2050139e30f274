#include "commands/diagnose.hpp"

#include <cstdio>
#include <iomanip>

#include "mechanics/theory.hpp"
#include "output/json_file.hpp"
#include "output/run_folder.hpp"
#include "run/run_command.hpp"
#include "run/setup.hpp"
#include "summary/diagnosis_summary.hpp"

namespace bearingsim::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void check_run_dir(const fs::path& dir) {
  const std::string where = "RUN " + dir.string();
  if (!fs::is_directory(dir)) throw SceneError(where + ": no such folder");
  for (const char* file : {"results.h5", "scene.toml"})
    if (!fs::is_regular_file(dir / file))
      throw SceneError(where + ": no " + file + " (the folder of a finished run)");
}

// The run is done: only how it is judged can change.
void check_overrides(const std::vector<std::string>& overrides) {
  for (const std::string& o : overrides)
    if (o.rfind("diagnosis.", 0) != 0)
      throw SceneError("--set " + o + ": diagnose takes diagnosis.* keys only (the run is done)");
}

DiagnosedSignal read_signal(const fs::path& dir, const std::string& where, const RunPlan& plan) {
  const auto& el = plan.electrical;
  try {
    return recorded_signal(dir, el.statistics_from, 0.5 * plan.dt, el.lubricated);
  } catch (const std::exception& e) {
    throw SceneError(where + ": its results.h5 holds no electrical signal to diagnose (" +
                     e.what() + ")");
  }
}

}  // namespace

json diagnose_run(const DiagnoseRequest& request) {
  check_run_dir(request.run_dir);
  check_overrides(request.overrides);
  const Scene scene = Scene::load((request.run_dir / "scene.toml").string(), request.overrides);
  std::optional<fs::path> baseline_dir = request.baseline_dir;
  const fs::path twin = request.run_dir / "healthy_twin";
  if (!baseline_dir && scene.string("diagnosis.baseline") == "healthy_twin" &&
      fs::is_regular_file(twin / "results.h5"))
    baseline_dir = twin;
  if (baseline_dir) check_baseline(*baseline_dir, scene);

  const RunPlan plan = plan_run(scene);
  const auto& el = plan.electrical;
  const std::string where = "RUN " + request.run_dir.string();
  const DiagnosedSignal run = read_signal(request.run_dir, where, plan);
  if (run.samples.size() < 8)
    throw SceneError(where + ": " + std::to_string(run.samples.size()) +
                     " samples from t = " + std::to_string(el.statistics_from) +
                     " s (electrical.statistics_from): too few to diagnose");
  DiagnosisBaseline baseline;
  if (baseline_dir) {
    DiagnosedSignal b = read_signal(*baseline_dir, "--baseline " + baseline_dir->string(), plan);
    if (b.name != run.name)
      throw SceneError("--baseline " + baseline_dir->string() + ": its signal is its " + b.name +
                       ", the run's its " + run.name);
    // As check_baseline for the recorded length (an interrupted run's is shorter than its
    // time.duration): the baseline's extremes are the impact thresholds.
    if (b.samples.size() < run.samples.size())
      throw SceneError("--baseline " + baseline_dir->string() + ": its record holds " +
                       std::to_string(b.samples.size()) +
                       " samples from t = " + std::to_string(el.statistics_from) +
                       " s, the run's " + std::to_string(run.samples.size()) +
                       " (a baseline at least as long as the run)");
    baseline.samples = std::move(b.samples);
    baseline.source = baseline_dir->string();
  } else if (scene.string("diagnosis.baseline") == "healthy_twin") {
    baseline.samples = run.samples;  // the run was its own twin (nothing to take away)
    baseline.source = "self";
  }
  const auto kin = mechanics::kinematic_frequencies(
      plan.bearing.drive.speed, plan.bearing.geometry.balls, plan.bearing.geometry.ball_radius,
      plan.bearing.geometry.pitch_radius());
  json out = {{"run", request.run_dir.string()}};
  if (baseline_dir) out["baseline"] = baseline_dir->string();
  out["diagnosis"] =
      diagnosis_summary(run.samples, el.sample_rate, kin, run.name, run.unit, el.statistics_from,
                        nullptr, diagnosis_settings(scene, run), baseline);
  return out;
}

int diagnose_command(const DiagnoseRequest& request, std::ostream& out) {
  const fs::path file =
      request.out_file.empty() ? request.run_dir / "diagnosis.json" : request.out_file;
  const json result = diagnose_run(request);
  output::check_output_file(file, "--out");
  output::write_json_atomically(file, result);
  const json& d = result["diagnosis"];
  out << "line      expected_hz  measured_hz   snr_db  status\n";
  for (const std::string name : {"shaft", "FTF", "BSF", "2xBSF", "BPFO", "BPFI"}) {
    if (!d["lines"].contains(name)) continue;
    const json& line = d["lines"][name];
    char row[160];
    std::snprintf(row, sizeof row, "%-8s %12.2f %12.2f %8.1f  %s", name.c_str(),
                  line.value("expected_hz", 0.0), line.value("measured_hz", 0.0),
                  line.value("snr_db", 0.0), line.value("status", "").c_str());
    out << row;
    if (line.contains("impacts")) {
      const json& i = line["impacts"];
      std::snprintf(row, sizeof row, "  impacts %d / %d, p %.2g / %.2g",
                    i["signal"]["count"].get<int>(), i["envelope"]["count"].get<int>(),
                    i["signal"]["p_value"].get<double>(), i["envelope"]["p_value"].get<double>());
      out << row;
    }
    out << "\n";
  }
  out << "detected: " << (d["detected"].empty() ? "nothing" : d["detected"].dump())
      << (d["faults"].empty() ? "" : ", faults " + d["faults"].dump()) << "; against "
      << (result.contains("baseline") ? result["baseline"].get<std::string>()
                                      : (d.contains("baseline") ? "self" : "no baseline"))
      << "; " << file.string() << "\n";
  return 0;
}

}  // namespace bearingsim::app
