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
        recorded_signal(*in.options.baseline_dir, el.statistics_from, 0.5 * plan.dt, el.lubricated);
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
  summary["diagnosis"] =
      diagnosis_summary(run.samples, el.sample_rate, kin, run.name, run.unit, el.statistics_from,
                        &in.file, diagnosis_settings(in.scene, run), baseline);
}

}  // namespace bearingsim::app
