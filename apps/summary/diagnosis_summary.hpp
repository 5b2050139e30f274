// The run's `diagnosis` (docs/model.md §11; docs/output.md): the signal's Welch
// and envelope spectra into results.h5 and the characteristic lines into the summary.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "diagnosis/diagnosis.hpp"
#include "mechanics/theory.hpp"
#include "output/h5file.hpp"
#include "scene/scene.hpp"

namespace bearingsim::app {

diagnosis::BearingFrequencies bearing_frequencies(const mechanics::KinematicFrequencies& k);

// The signal of the statistics window as the diagnosis reads it (docs/model.md §11): |Z|
// when lubricated, else R, or the conductance 1/R (0 when open) if any sample is open.
struct DiagnosedSignal {
  std::vector<double> samples;
  std::string name, unit;
};

// The samples at times >= from_s − half_step; magnitude: |Z| per sample (NaN when not
// lubricated), may be empty.
DiagnosedSignal diagnosed_signal(const std::vector<double>& times,
                                 const std::vector<double>& resistance,
                                 const std::vector<double>& magnitude, double from_s,
                                 double half_step, bool lubricated);

// A finished run's signal (a baseline's, or the run `bearingsim diagnose` reads), from its
// DIR/results.h5 over the same window: its R(t) and, when lubricated, |Z|(t).
DiagnosedSignal recorded_signal(const std::filesystem::path& dir, double from_s, double half_step,
                                bool lubricated);

// The scene's diagnosis.* settings for this signal (a conductance's impacts are drops).
diagnosis::DiagnosisSettings diagnosis_settings(const Scene& scene, const DiagnosedSignal& signal);

// What the run is compared with (docs/model.md §11.3): the baseline's signal over the same
// window, where it came from ("self", the healthy twin's folder, --baseline DIR), or why it
// could not be used.
struct DiagnosisBaseline {
  std::vector<double> samples;
  std::string source, problem;
};

// signal: the samples of the statistics window (R, or the conductance with open samples,
// or |Z| when lubricated), named by `signal_name`, in H5MD's unit string `signal_unit`
// ("Ohm", "S"); file: where the spectra go (may be null).
nlohmann::json diagnosis_summary(std::span<const double> signal, double rate_hz,
                                 const mechanics::KinematicFrequencies& kinematics,
                                 const std::string& signal_name, const std::string& signal_unit,
                                 double from_s, output::H5File* file,
                                 const diagnosis::DiagnosisSettings& settings = {},
                                 const DiagnosisBaseline& baseline = {});

}  // namespace bearingsim::app
