#include <cmath>
#include <filesystem>
#include <limits>

#include "mechanics/theory.hpp"
#include "run/run.hpp"
#include "run/setup.hpp"
#include "summary/diagnosis_summary.hpp"
#include "summary/sections.hpp"

namespace bearingsim::app {

void DiagnosisSummariser::on_sample(long long, double t, const coupling::ElectricalSample& s) {
  times_.push_back(t);
  resistance_.push_back(s.resistance);
  magnitude_.push_back(s.lubricated ? std::abs(s.impedance)
                                    : std::numeric_limits<double>::quiet_NaN());
}

namespace {

// The signal of the statistics window as the diagnosis reads it: |Z| when lubricated, else
// R, or the conductance 1/R (0 when open) if any sample is open.
struct DiagnosedSignal {
  std::vector<double> samples;
  std::string name, unit;
};

DiagnosedSignal diagnosed_signal(const std::vector<double>& times,
                                 const std::vector<double>& resistance,
                                 const std::vector<double>& magnitude, double from_s,
                                 double half_step, bool lubricated) {
  std::vector<double> window, finite_magnitude;
  bool any_open = false;
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (times[i] < from_s - half_step) continue;
    window.push_back(resistance[i]);
    any_open = any_open || !std::isfinite(resistance[i]);
    if (i < magnitude.size() && std::isfinite(magnitude[i]))
      finite_magnitude.push_back(magnitude[i]);
  }
  if (lubricated && finite_magnitude.size() == window.size() && !window.empty())
    return {finite_magnitude, "impedance magnitude", "Ohm"};
  if (!any_open) return {window, "resistance", "Ohm"};
  for (double& v : window) v = std::isfinite(v) ? 1.0 / v : 0.0;
  return {window, "conductance", "S"};
}

// An earlier run's signal (--baseline DIR, or the healthy twin's folder): its R(t) and, when
// lubricated, |Z|(t), read back from its results.h5 over the same window.
DiagnosedSignal baseline_signal(const std::filesystem::path& dir, double from_s, double half_step,
                                bool lubricated) {
  const output::H5File file = output::H5File::open_read_only(dir / "results.h5");
  const output::Series<double> r = file.read_double_series("/observables/resistance");
  std::vector<double> magnitude;
  if (lubricated) {
    const output::Series<double> z = file.read_double_series("/observables/impedance");
    for (std::size_t i = 0; i < z.frames(); ++i) magnitude.push_back(z.value.values[2 * i]);
  }
  return diagnosed_signal(r.time, r.value.values, magnitude, from_s, half_step, lubricated);
}

}  // namespace

void DiagnosisSummariser::write(const SummaryInputs& in, nlohmann::json& summary) {
  const auto& plan = in.plan;
  const auto& el = plan.electrical;
  const DiagnosedSignal run = diagnosed_signal(times_, resistance_, magnitude_, el.statistics_from,
                                               0.5 * plan.dt, el.lubricated);
  if (run.samples.size() < 8) return;
  const auto kin = mechanics::kinematic_frequencies(plan.bearing.drive.speed, in.model.balls(),
                                                    plan.bearing.geometry.ball_radius,
                                                    plan.bearing.geometry.pitch_radius());
  DiagnosisBaseline baseline;
  if (in.options.baseline_dir) {
    DiagnosedSignal b =
        baseline_signal(*in.options.baseline_dir, el.statistics_from, 0.5 * plan.dt, el.lubricated);
    if (b.name == run.name) {
      baseline.samples = std::move(b.samples);
      baseline.source = in.options.baseline_dir->string();
    } else {
      baseline.problem = "the baseline's signal is its " + b.name + ", the run's its " + run.name;
    }
  } else if (in.scene.string("diagnosis.baseline") == "healthy_twin") {
    // Nothing to take away: the run is its own healthy twin.
    baseline.samples = run.samples;
    baseline.source = "self";
  }
  diagnosis::DiagnosisSettings settings;
  settings.rise_db = in.scene.number("diagnosis.rise_db");
  settings.min_impacts = int(in.scene.integer("diagnosis.min_impacts"));
  settings.impact_alpha = in.scene.number("diagnosis.impact_alpha");
  settings.impact_window_s = in.scene.number("diagnosis.impact_window");
  settings.impact_sign = run.name == "conductance" ? -1 : +1;
  summary["diagnosis"] = diagnosis_summary(run.samples, el.sample_rate, kin, run.name, run.unit,
                                           el.statistics_from, &in.file, settings, baseline);
}

}  // namespace bearingsim::app
