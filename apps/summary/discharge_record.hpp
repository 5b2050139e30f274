// The bearing currents of a run (drive.model = "inverter", docs/model.md §14): a drive
// transient on the lubricated network at every drive window (every drive.sample_stride-th
// electrical sample), its discharges, and what they make of results.h5 (/observables/drive,
// /observables/discharges; docs/output.md) and of summary.json ("discharges").
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "coupling/bearing_circuit.hpp"
#include "output/h5file.hpp"

namespace bearingsim::app {

class DischargeRecord {
 public:
  // A drive window at every stride-th electrical sample from time `from` on (the first one
  // included); `tolerance` [s] is half a mechanical step (samples sit on the step grid).
  DischargeRecord(const coupling::DriveSettings& settings, int balls, int stride, double from,
                  double tolerance);

  // At every electrical sample: a drive window when it is one (solve_window).
  void on_sample(const coupling::BearingCircuit& circuit, double t);

  // Solves the drive transient on `circuit` as last sampled (at time t) and keeps it. A
  // backend or set-up error is kept as the window's error (the run goes on).
  void solve_window(const coupling::BearingCircuit& circuit, double t);
  // The same from a solved transient and the contacts it was solved on.
  void add_window(double t, const coupling::DriveSignal& signal,
                  const std::vector<coupling::LubricatedContact>& contacts, bool from_rest = true);

  std::size_t windows() const { return window_time_.size(); }
  // /observables/drive and /observables/discharges (nothing without windows).
  void write(output::H5File& file) const;
  // summary.json's "discharges".
  nlohmann::json summary() const;

 private:
  coupling::DriveSettings settings_;
  int balls_, stride_;
  double from_;
  long long eligible_ = 0;  // samples from `from` on so far
  double solve_s_ = 0.0;    // wall time of the transients
  std::vector<std::string> errors_;
  // Per window.
  std::vector<double> window_time_, bearing_capacitance_, bvr_closed_, bvr_measured_,
      critical_voltage_;
  std::vector<std::int64_t> window_discharges_, window_from_rest_;
  // drive.inherit_charge: where the last window ended (none after a failed window).
  std::optional<coupling::DriveState> last_end_;
  // Per window, per contact 2·ball + race: NaN where no gap.
  std::vector<double> threshold_, load_, speed_, film_minimum_;
  // Per window, per report time (the same times in every window).
  std::vector<double> time_, common_mode_, bearing_voltage_, bearing_current_;
  // Per discharge.
  struct Event {
    double window_time;
    bool from_rest;  // its window switched the drive on
    coupling::DriveDischarge d;
  };
  std::vector<Event> events_;
  double period() const { return 1.0 / settings_.inverter.switching_frequency; }
  // Whether the films held through the first switching period (its edges measure BVR).
  bool divider_held(const coupling::DriveSignal& signal) const;
  // An arc the last window handed on burning: the rest of that window's discharge on the
  // same film (its duration, charge and energy go on; its peak the larger), not a new one.
  void continue_discharge(const coupling::DriveDischarge& d);
};

}  // namespace bearingsim::app
