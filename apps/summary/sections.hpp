// The standard sections of summary.json (docs/output.md), one summariser each.
#pragma once

#include <vector>

#include "summary/discharge_record.hpp"
#include "summary/physical_summary.hpp"
#include "summary/running_stats.hpp"
#include "summary/summariser.hpp"

namespace bearingsim::app {

// The balls, cage, shaft and ring particles the run moves (what a rate counts).
std::size_t element_count(const mechanics::BearingModel& model);

// "status", "error", "scene", "effects", "elements", "time", "skipped_snapshots_s".
class RunInfoSummariser final : public Summariser {
 public:
  void write(const SummaryInputs& in, nlohmann::json& summary) override;
};

// "load_distribution" (at the end, with the shaft's deflection), "load_distribution_snapshots",
// "load_statistics" (Qmax and the shaft's deflection over the frames of the statistics
// window), "theory" and, with output.effective_law, "theory_effective_law".
class LoadSummariser final : public Summariser {
 public:
  explicit LoadSummariser(double radial_load) : Fr_(radial_load) {}
  void on_frame(const FrameView& frame) override;
  void write(const SummaryInputs& in, nlohmann::json& summary) override;

 private:
  double Fr_;  // [N] the full radial load (what "loaded" is relative to)
  std::vector<double> times_, qmax_, deflection_;
  nlohmann::json snapshots_ = nlohmann::json::array();
};

// "kinematics": the cage speed once the start-up has passed, the kinematic frequencies and
// the frequencies measured from the cage speed and the balls' spin relative to the cage
// (summary/physical_summary.hpp).
class KinematicsSummariser final : public Summariser {
 public:
  void on_frame(const FrameView& frame) override;
  void write(const SummaryInputs& in, nlohmann::json& summary) override;

 private:
  std::vector<double> times_, cage_speed_;
  std::vector<SpinSample> spin_;
};

// "ball_race_stiffness" (contact.ball_race_stiffness: the scales and, with hertz3d, the
// calibration and its wall time) and "theory.point_contact" (the N = 3/2 point-contact
// theory with the scene's clearance) at the end of the run (summary/physical_summary.hpp).
// Writes after LoadSummariser, whose "theory" it extends.
class BallRaceStiffnessSummariser final : public Summariser {
 public:
  void write(const SummaryInputs& in, nlohmann::json& summary) override;
};

// Models with moving particles (mechanics::ParticleFields): "elastic" (the bonded body and,
// with stress, "elastic.stress": von Mises by 10° sector of ψ) and the particle counts in
// "elements".
class ElasticSummariser final : public Summariser {
 public:
  void write(const SummaryInputs& in, nlohmann::json& summary) override;
};

// "electrical": statistics of R(t) over the statistics window.
class ElectricalSummariser final : public Summariser {
 public:
  void on_sample(long long step, double t, const coupling::ElectricalSample& sample) override;
  void write(const SummaryInputs& in, nlohmann::json& summary) override;

 private:
  std::vector<double> times_, resistance_, conducting_;
};

// Lubricated contacts: the film statistics (impedance, Λ, regimes) into "electrical".
class FilmSummariser final : public Summariser {
 public:
  // The circuit whose lubricated contacts the samples describe.
  explicit FilmSummariser(const coupling::BearingCircuit& circuit) : circuit_(&circuit) {}
  void on_sample(long long step, double t, const coupling::ElectricalSample& sample) override;
  void write(const SummaryInputs& in, nlohmann::json& summary) override;

 private:
  struct Entry {
    double time, magnitude, phase_deg, capacitance;
    std::vector<double> lambda, central_film;  // per contact (2·ball + race); NaN: unloaded
    std::vector<int> regime;
  };
  const coupling::BearingCircuit* circuit_;
  std::vector<Entry> entries_;
};

// The spectrum of R(t) over the statistics window (of 1/R with open samples):
// /observables/resistance_spectrum and "electrical.spectrum_*".
class SpectrumSummariser final : public Summariser {
 public:
  void on_sample(long long step, double t, const coupling::ElectricalSample& sample) override;
  void write(const SummaryInputs& in, nlohmann::json& summary) override;

 private:
  std::vector<double> times_, resistance_;
};

// The diagnosis of the statistics window's signal (docs/model.md §11): of |Z| when
// lubricated, else of R (of the conductance with open samples): "diagnosis" and its spectra
// in results.h5 (summary/diagnosis_summary.hpp).
class DiagnosisSummariser final : public Summariser {
 public:
  void on_sample(long long step, double t, const coupling::ElectricalSample& sample) override;
  void write(const SummaryInputs& in, nlohmann::json& summary) override;

 private:
  std::vector<double> times_, resistance_, magnitude_;  // magnitude_: NaN when not lubricated
};

// electrical.bridge.periods > 0: what a measurement bridge across the bearing would show on
// the last sampled network: /observables/bridge and "electrical.bridge".
class BridgeSummariser final : public Summariser {
 public:
  void on_sample(long long step, double t, const coupling::ElectricalSample& sample) override;
  void write(const SummaryInputs& in, nlohmann::json& summary) override;

 private:
  long long samples_ = 0;
  double last_sample_s_ = 0.0;
};

// drive.model = "inverter": a drive transient at every drive window, its discharges:
// /observables/drive, /observables/discharges and "discharges" (summary/discharge_record.hpp).
class DischargeSummariser final : public Summariser {
 public:
  DischargeSummariser(const coupling::BearingCircuit& circuit, const RunPlan& plan);
  void on_sample(long long step, double t, const coupling::ElectricalSample& sample) override;
  void write(const SummaryInputs& in, nlohmann::json& summary) override;

 private:
  const coupling::BearingCircuit* circuit_;
  DischargeRecord record_;
};

}  // namespace bearingsim::app
