#include "run/run.hpp"

#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>

#include "electrics/backend.hpp"
#include "output/json_file.hpp"
#include "output/run_folder.hpp"
#include "run/build.hpp"
#include "run/electrical_sampler.hpp"
#include "run/progress.hpp"
#include "run/provenance.hpp"
#include "run/recorder.hpp"
#include "run/schedule.hpp"
#include "scene/catalogue.hpp"
#include "summary/sections.hpp"
#include "support/interrupt.hpp"

namespace bearingsim::app {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) {
  g_signal.store(sig);
  // A solve in an external process stops too, and a long CVODE step.
  support::request_interrupt();
}

// Installs SIGINT/SIGTERM handlers for the run's lifetime: the loop then stops cleanly and
// keeps what it wrote.
struct SignalGuard {
  struct sigaction old_int {
  }, old_term{};
  SignalGuard() {
    g_signal.store(0);
    support::clear_interrupt();
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
};

std::string rate_text(double element_steps_per_s) {
  std::ostringstream os;
  os.precision(3);
  os << element_steps_per_s / 1e6 << " M element-steps/s";
  return os.str();
}

// The time loop: the schedule says which steps have events; frames go to the recorder and
// the summarisers, samples through the circuit to both, checks may end the run.
class RunLoop {
 public:
  RunLoop(const RunPlan& plan, RunSchedule& schedule, RunParts& parts, Recorder& recorder,
          Summarisers& summarisers, ElectricalSampler* sampler, const RunOptions& options)
      : plan_(plan),
        out_dir_(options.out_dir),
        schedule_(schedule),
        model_(*parts.model),
        integrator_(*parts.integrator),
        recorder_(recorder),
        summarisers_(summarisers),
        sampler_(sampler),
        progress_(options.quiet, plan.output.progress_interval, options.on_progress),
        elements_(double(element_count(model_))) {}

  LoopResult run() {
    SignalGuard signals;
    model_.request_recording();
    integrator_.set_coupling_window(schedule_.coupling_window_steps());
    integrator_.init(model_, plan_.dt);
    const StepEvents start = schedule_.advance(0);
    frame(0, start.snapshot);
    loop_start_ = Clock::now();
    if (start.sample) sample(0);
    long long step = 0;
    while (step < schedule_.total_steps() && !result_.backend_failed) {
      if (schedule_.records_at(step + 1)) model_.request_recording();
      try {
        integrator_.step(model_);
      } catch (const mechanics::Interrupted&) {  // a signal, inside a long CVODE step
        result_.status = "interrupted";
        break;
      } catch (const std::runtime_error& e) {
        // A solver failure: one line for stderr and the summary, its full text in run.log.
        result_.error = "solver: " + output::condense_to_run_log(out_dir_, e.what());
        result_.status = "failed";
        break;
      }
      ++step;
      if (step != schedule_.next_event_step()) continue;
      const StepEvents events = schedule_.advance(step);
      if (events.frame) frame(step, events.snapshot);
      if (events.sample && !sample(step)) break;
      if (events.check && !check(step)) break;
    }
    progress_.finish();
    result_.loop_s = seconds_since(loop_start_);
    result_.steps = step;
    if (recorder_.last_frame_step() != step) {  // the final state is always a frame
      model_.request_recording();
      model_.compute_forces();
      frame(step, schedule_.events_at(step).snapshot);
    }
    return result_;
  }

 private:
  void frame(long long step, bool snapshot) {
    recorder_.write_frame(step, model_);
    const FrameView view{step, model_.time(), snapshot, model_};
    for (auto& s : summarisers_) s->on_frame(view);
  }

  // An electrical backend that fails stops the run; what was written is kept.
  bool sample(long long step) {
    try {
      const coupling::ElectricalSample s = sampler_->take(step, model_);
      recorder_.write_sample(step, model_.time(), s);
      for (auto& summariser : summarisers_) summariser->on_sample(step, model_.time(), s);
      return true;
    } catch (const electrics::BackendError& e) {
      if (g_signal.load() != 0) {  // the solve was stopped by the interruption itself
        result_.status = "interrupted";
        return false;
      }
      result_.error = "electrical backend '" + e.backend() +
                      "' failed at t = " + std::to_string(model_.time()) + " s: " + e.what();
      result_.status = "failed";
      result_.backend_failed = true;
      return false;
    }
  }

  // Whether the run goes on: the model's state, signals, progress, settling.
  bool check(long long step) {
    if (std::string problem = model_.check_state(); !problem.empty()) {
      std::ostringstream os;
      os << "watchdog: " << problem << " at step " << step << ", t = " << model_.time() << " s";
      result_.error = os.str();
      result_.status = "failed";
      return false;
    }
    if (g_signal.load() != 0) {
      result_.status = "interrupted";
      return false;
    }
    const double elapsed = seconds_since(loop_start_);
    progress_.update(double(step) / double(schedule_.total_steps()),
                     rate_text(elapsed > 0 ? elements_ * double(step) / elapsed : 0.0));
    if (plan_.stop_when_settled && model_.time() > plan_.bearing.drive.load_ramp) {
      const auto e = model_.energy();
      const double Fr = std::hypot(plan_.bearing.drive.load_x, plan_.bearing.drive.load_y);
      const double residual = std::hypot(model_.shaft_force_x(), model_.shaft_force_y());
      if (residual < plan_.settle_tolerance * std::max(1.0, Fr) &&
          e.kinetic < plan_.settle_tolerance * std::max(1e-30, e.potential)) {
        result_.settled = true;
        return false;
      }
    }
    return true;
  }

  const RunPlan& plan_;
  std::filesystem::path out_dir_;
  RunSchedule& schedule_;
  mechanics::BearingModel& model_;
  mechanics::Integrator& integrator_;
  Recorder& recorder_;
  Summarisers& summarisers_;
  ElectricalSampler* sampler_;
  Progress progress_;
  double elements_;
  Clock::time_point loop_start_;
  LoopResult result_;
};

// DIR/run.log (docs/output.md): what made the run and where from at its start, how it ended
// at its end; a failure's full solver text goes between (condense_to_run_log). A killed run
// leaves the first part.
void start_run_log(const std::filesystem::path& dir, const Provenance& provenance,
                   const Scene& scene) {
  std::ofstream log(dir / "run.log", std::ios::app);
  log << provenance_comment(provenance).substr(2) << "scene " << scene.origin() << "\n";
  for (const std::string& o : scene.overrides()) log << "  --set " << o << "\n";
  log << "output " << dir.string() << "\n";
}

void finish_run_log(const std::filesystem::path& dir, const LoopResult& result, const json& summary,
                    double wall_s) {
  std::ofstream log(dir / "run.log", std::ios::app);
  const std::string frames =
      summary.contains("output")
          ? std::to_string(summary["output"].value("frames", 0)) + " frames in results.h5"
          : "no frames";
  const double simulated =
      summary.contains("time") ? summary["time"].value("simulated_s", 0.0) : 0.0;
  char line[256];
  std::snprintf(line, sizeof line, "%s after %.3f s of wall time: %lld steps, t = %.9g s, %s\n",
                result.status.c_str(), wall_s, result.steps, simulated, frames.c_str());
  log << line;
  if (!result.error.empty()) log << "error: " << result.error << "\n";
  log << "wrote scene.toml, results.h5, summary.json"
      << (summary.contains("output") && summary["output"].contains("xdmf") ? ", results.xdmf" : "")
      << ", run.log\n";
}

// Nothing is written before the scene has been accepted; then the folder is this run's
// (docs/output.md): locked, an earlier run cleared, the scene as it runs written.
// scene.toml is the resolved scene: every key with the value it ran with (defaults and the
// catalogues' values included), so that the folder re-runs on its own (docs/output.md).
output::RunFolder claim_output_folder(const Scene& resolved, const RunOptions& options,
                                      const Provenance& provenance) {
  output::RunFolder folder = output::RunFolder::claim(options.out_dir, options.overwrite);
  output::write_text_atomically(
      options.out_dir / "scene.toml",
      provenance_comment(provenance) + "# The scene as it ran (" + resolved.origin() +
          "), every value resolved: defaults and catalogue values included\n" +
          resolved.effective_toml());
  start_run_log(options.out_dir, provenance, resolved);
  return folder;
}

// Whether the scene holds anything its healthy twin leaves out (docs/model.md §11.3).
bool has_faults(const Scene& scene) {
  return !scene.defects().empty() || scene.number("load.unbalance") != 0.0 ||
         scene.number("load.sine_Fr") != 0.0 || scene.number("load.sine_Fx") != 0.0 ||
         !scene.number_list("load.table").empty();
}

// The same bearing, load, speed, packing and time step without defects and abnormal loads.
Scene healthy_twin(const Scene& scene) {
  Scene twin = scene;
  twin.remove_defects();
  for (const char* key : {"load.unbalance", "load.sine_Fr", "load.sine_Fx"}) twin.set(key, 0.0);
  twin.set("load.table", std::vector<double>{});
  twin.set("diagnosis.baseline", std::string("none"));
  return twin;
}

// diagnosis.baseline = "healthy_twin": the twin runs first, into OUT/healthy_twin, and is the
// diagnosis's baseline; its wall time [s] goes to `twin_s`.
RunOptions with_healthy_twin(const Scene& scene, const RunOptions& options, double& twin_s) {
  RunOptions out = options;
  if (options.baseline_dir || scene.string("diagnosis.baseline") != "healthy_twin" ||
      !has_faults(scene))
    return out;
  const auto start = Clock::now();
  RunOptions twin;
  twin.out_dir = options.out_dir / "healthy_twin";
  twin.quiet = options.quiet;
  twin.overwrite = true;
  if (!options.quiet)
    std::fprintf(stderr, "bearingsim: the healthy twin first (diagnosis.baseline), into %s\n",
                 twin.out_dir.string().c_str());
  const RunOutcome outcome = run_scene(healthy_twin(scene), twin);
  twin_s = seconds_since(start);
  if (outcome.status == "complete") out.baseline_dir = twin.out_dir;
  return out;
}

int exit_code_of(const LoopResult& r) {
  return r.status == "complete"      ? exit_ok
         : r.status == "interrupted" ? exit_interrupted
         : r.backend_failed          ? exit_bad_input
                                     : exit_run_failed;
}

}  // namespace

double peak_rss_mb() {
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

RunOutcome run_scene(const Scene& scene, const RunOptions& options) {
  const auto wall_start = Clock::now();
  const Provenance provenance = provenance_now();
  const Scene resolved = with_catalogue_values(scene);
  RunPlan plan = plan_run(resolved);
  RunParts parts = build_run(plan, options.quiet);
  const output::RunFolder folder = claim_output_folder(resolved, options, provenance);
  double twin_s = 0.0;
  const RunOptions run_options = with_healthy_twin(scene, options, twin_s);
  RunSchedule schedule = RunSchedule::for_plan(plan);
  Recorder recorder(options.out_dir / "results.h5", resolved, plan, *parts.model,
                    schedule.frame_interval_s(), provenance, parts.defects);
  std::optional<ElectricalSampler> sampler;
  if (parts.circuit) sampler.emplace(*parts.circuit, plan, run_options);
  Summarisers summarisers = make_summarisers(plan, *parts.model, parts.circuit.get());

  RunLoop loop(plan, schedule, parts, recorder, summarisers, sampler ? &*sampler : nullptr,
               run_options);
  const LoopResult result = loop.run();

  json summary;
  const SummaryInputs inputs{scene,
                             plan,
                             run_options,
                             *parts.model,
                             *parts.integrator,
                             parts.circuit.get(),
                             result,
                             parts.dt_critical,
                             parts.calibration_s,
                             parts.initial_state,
                             recorder.file()};
  for (auto& s : summarisers) s->write(inputs, summary);
  // The network at the end, only where the run reached its duration (a watchdog stop, an
  // interruption or a settled stop would give another time's).
  if (sampler && result.status == "complete" && !result.settled)
    sampler->write_final_netlist(*parts.model);
  const double steps = double(result.steps);
  summary["timing"] = {
      {"wall_s", seconds_since(wall_start)},
      {"loop_s", result.loop_s},
      {"packing_s", parts.packing_s},
      {"steps_per_s", result.loop_s > 0 ? steps / result.loop_s : 0.0},
      {"element_steps_per_s",
       result.loop_s > 0 ? double(element_count(*parts.model)) * steps / result.loop_s : 0.0}};
  if (twin_s > 0.0) summary["timing"]["healthy_twin_s"] = twin_s;
  summary["memory"] = {{"peak_rss_mb", peak_rss_mb()}};
  summary["provenance"] = provenance_json(provenance);
  if (!recorder.defects_summary().is_null()) summary["defects"] = recorder.defects_summary();
  summary["output"] = recorder.finish(result.status, result.error);
  output::write_json_atomically(options.out_dir / "summary.json", summary);
  finish_run_log(options.out_dir, result, summary, seconds_since(wall_start));

  RunOutcome outcome;
  outcome.status = result.status;
  outcome.error = result.error;
  outcome.exit_code = exit_code_of(result);
  outcome.settled = result.settled;
  outcome.end_time = parts.model->time();
  outcome.summary = std::move(summary);
  return outcome;
}

}  // namespace bearingsim::app
