// The run's `diagnosis` (docs/model.md §11; docs/output.md): the signal's Welch
// and envelope spectra into results.h5 and the characteristic lines into the summary.
#pragma once

#include <nlohmann/json.hpp>

#include <span>
#include <string>
#include <vector>

#include "diagnosis/diagnosis.hpp"
#include "mechanics/theory.hpp"
#include "output/h5file.hpp"

namespace bearingsim::app {

diagnosis::BearingFrequencies bearing_frequencies(const mechanics::KinematicFrequencies& k);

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
