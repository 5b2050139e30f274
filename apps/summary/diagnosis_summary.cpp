#include "summary/diagnosis_summary.hpp"

#include <cmath>

namespace bearingsim::app {
namespace {

using nlohmann::json;

json peak_json(const diagnosis::Peak& p) {
  if (!p.in_range) return {{"expected_hz", p.expected_hz}, {"in_range", false}};
  return {{"expected_hz", p.expected_hz}, {"measured_hz", p.measured_hz},
          {"amplitude", p.amplitude},     {"floor", p.floor},
          {"snr_db", p.snr_db},           {"in_range", true}};
}

json line_json(const diagnosis::LineResult& r, bool baseline) {
  json j = {
      {"expected_hz", r.spec.expected_hz},
      {"spectrum", r.spec.spectrum == diagnosis::SpectrumKind::direct ? "direct" : "envelope"},
      {"status", r.status},
      {"detected", r.detected()}};
  if (r.status == "unresolved") {
    j["reason"] = r.reason;
    return j;
  }
  const json f = peak_json(r.fundamental);
  for (const char* k : {"measured_hz", "amplitude", "floor", "snr_db"})
    if (f.contains(k)) j[k] = f[k];
  json harmonics = json::array();
  for (std::size_t i = 0; i < r.harmonics.size(); ++i) {
    json h = peak_json(r.harmonics[i]);
    h["order"] = int(i) + 2;
    harmonics.push_back(h);
  }
  j["harmonics"] = harmonics;
  if (!r.reason.empty()) j["reason"] = r.reason;
  if (baseline) {
    j["rise_db"] = r.rise_db;
    for (std::size_t i = 0; i < r.harmonic_rise_db.size() && i < j["harmonics"].size(); ++i)
      j["harmonics"][i]["rise_db"] = r.harmonic_rise_db[i];
    auto timing = [](const diagnosis::ImpactTiming& t) {
      json timed{{"count", t.impacts}, {"resultant", t.resultant}, {"p_value", t.p_value}};
      if (t.timed) timed["frequency_hz"] = t.frequency_hz;  // none when the impacts are too few
      return timed;
    };
    j["impacts"] = {{"signal", timing(r.timing)}, {"envelope", timing(r.envelope_timing)}};
  }
  if (r.spec.sideband_hz > 0.0)
    j["sidebands"] = {{"spacing_hz", r.spec.sideband_hz},
                      {"lower", peak_json(r.lower_sideband)},
                      {"upper", peak_json(r.upper_sideband)}};
  return j;
}

void write_spectrum(output::H5File& file, const std::string& group, const diagnosis::Spectrum& s,
                    const std::string& unit) {
  file.write_dataset(group + "/frequency", s.frequency_hz, {s.frequency_hz.size()});
  file.write_dataset(group + "/amplitude", s.amplitude, {s.amplitude.size()});
  file.set_attribute(group + "/frequency", "unit", "Hz");
  file.set_attribute(group + "/amplitude", "unit", unit);
  file.set_attribute(group, "resolution_hz", s.resolution_hz);
  file.set_attribute(group, "segments", std::int64_t(s.segments));
}

}  // namespace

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

DiagnosedSignal recorded_signal(const std::filesystem::path& dir, double from_s, double half_step,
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

diagnosis::DiagnosisSettings diagnosis_settings(const Scene& scene, const DiagnosedSignal& signal) {
  diagnosis::DiagnosisSettings settings;
  settings.rise_db = scene.number("diagnosis.rise_db");
  settings.min_impacts = int(scene.integer("diagnosis.min_impacts"));
  settings.impact_alpha = scene.number("diagnosis.impact_alpha");
  settings.impact_window_s = scene.number("diagnosis.impact_window");
  settings.impact_sign = signal.name == "conductance" ? -1 : +1;
  return settings;
}

diagnosis::BearingFrequencies bearing_frequencies(const mechanics::KinematicFrequencies& k) {
  return {k.shaft_hz, k.ftf_hz, k.bpfo_hz, k.bpfi_hz, k.bsf_hz};
}

json diagnosis_summary(std::span<const double> signal, double rate_hz,
                       const mechanics::KinematicFrequencies& kinematics,
                       const std::string& signal_name, const std::string& signal_unit,
                       double from_s, output::H5File* file,
                       const diagnosis::DiagnosisSettings& settings,
                       const DiagnosisBaseline& baseline) {
  const bool against = !baseline.samples.empty();
  const diagnosis::Diagnosis d =
      against ? diagnosis::diagnose_against_baseline(signal, baseline.samples, rate_hz,
                                                     bearing_frequencies(kinematics), settings)
              : diagnosis::diagnose(signal, rate_hz, bearing_frequencies(kinematics), settings);
  json lines = json::object();
  for (const diagnosis::LineResult& r : d.lines)
    lines[r.spec.name] = line_json(r, d.against_baseline);
  const auto& s = d.settings;
  json out = {
      {"signal", signal_name},
      {"from_s", from_s},
      {"samples", signal.size()},
      {"resolution_hz", d.resolution_hz},
      {"segments", d.direct.segments},
      {"envelope_band_hz", {d.band.low_hz, d.band.high_hz}},
      {"envelope_band_kurtosis", d.band.kurtosis},
      {"rule",
       {{"threshold_db", s.threshold_db},
        {"harmonic_threshold_db", s.harmonic_threshold_db},
        {"tolerance", s.tolerance},
        {"harmonics", s.harmonics},
        {"text",
         "detected: the strongest peak within max(tolerance, one bin) of the expected "
         "frequency stands threshold_db above the median of the spectrum around it, and one "
         "harmonic (2x.." +
             std::to_string(s.harmonics) +
             "x) stands harmonic_threshold_db above "
             "its own; unresolved (never detected): below three bins, above Nyquist, or within two "
             "bins of another line"}}},
      {"lines", lines},
      {"detected", d.detected},
      {"faults", d.faults}};
  if (d.against_baseline) {
    out["baseline"] = {{"source", baseline.source},
                       {"samples", baseline.samples.size()},
                       {"impact_window_samples", d.impact_window},
                       {"envelope_band_kurtosis", d.band.baseline_kurtosis},
                       {"impact_threshold", d.impact_threshold},
                       {"impact_times_s", d.impact_times_s},
                       {"envelope_impact_threshold", d.envelope_impact_threshold},
                       {"envelope_impact_times_s", d.envelope_impact_times_s}};
    out["rule"]["rise_db"] = s.rise_db;
    out["rule"]["min_impacts"] = s.min_impacts;
    out["rule"]["impact_alpha"] = s.impact_alpha;
    out["rule"]["impact_window_s"] = s.impact_window_s;
    out["rule"]["text"] =
        "against the baseline: shaft is detected when it stands threshold_db above its floor "
        "and rose rise_db over the baseline's peak in the same window (no harmonic asked for: "
        "a rotating load's signal is nearly a sine); FTF, BPFO, BPFI, BSF, 2xBSF when at least "
        "min_impacts impacts (the "
        "signal averaged over impact_window_s beyond the baseline's extreme so averaged, or the "
        "squared envelope beyond the baseline's largest, in the band where the run's spectral "
        "kurtosis most exceeds the baseline's) are timed at the line (Rayleigh test over "
        "max(tolerance, one bin)) with probability below impact_alpha; unresolved as without a "
        "baseline";
  } else if (!baseline.problem.empty()) {
    out["baseline"] = {{"problem", baseline.problem}};
  }
  if (file && !d.direct.empty()) {
    write_spectrum(*file, "/observables/diagnosis/welch", d.direct, signal_unit);
    if (!d.envelope.empty())
      write_spectrum(*file, "/observables/diagnosis/envelope", d.envelope, signal_unit);
    file->set_attribute("/observables/diagnosis", "signal", signal_name);
    file->set_attribute("/observables/diagnosis", "band_low_hz", d.band.low_hz);
    file->set_attribute("/observables/diagnosis", "band_high_hz", d.band.high_hz);
  }
  return out;
}

}  // namespace bearingsim::app
