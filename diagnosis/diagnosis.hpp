// The bearing's characteristic lines found in a signal's spectra, and the rule that says
// which are there (docs/model.md §11): a line is detected when it stands
// `threshold_db` above its local spectral floor within max(2 %, one bin) of its expected
// frequency and one of its harmonics (2x, 3x) stands `harmonic_threshold_db` above its
// own floor. A line the resolution cannot separate (below three bins, or within two bins
// of another characteristic line) is "unresolved": never reported as found.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "diagnosis/spectra.hpp"

namespace bearingsim::diagnosis {

// The kinematic frequencies of a bearing with its outer ring fixed (from the caller's
// kinematics; this library knows no geometry).
struct BearingFrequencies {
  double shaft_hz = 0.0, ftf_hz = 0.0, bpfo_hz = 0.0, bpfi_hz = 0.0, bsf_hz = 0.0;
};

enum class SpectrumKind { direct, envelope };

// A characteristic frequency to look for, and in which spectrum.
struct LineSpec {
  std::string name;  // shaft, FTF, BPFO, BPFI, BSF, 2xBSF
  double expected_hz = 0.0;
  SpectrumKind spectrum = SpectrumKind::envelope;
  double sideband_hz = 0.0;  // > 0: also report the sidebands at ± this (BPFI: the shaft)
};

// shaft in the direct spectrum (an unbalance or a load turning with the shaft modulates
// the signal itself); the others in the envelope spectrum; BPFI with shaft sidebands (the
// spall turns with the shaft through the load zone), BSF and 2xBSF with FTF sidebands (the
// cage carries the ball through it).
std::vector<LineSpec> characteristic_lines(const BearingFrequencies& f);

// What the detected lines say is wrong: BPFO outer_race, BPFI inner_race, BSF or 2xBSF
// ball, FTF cage (but FTF beside a ball line is that ball's passage through the load zone),
// shaft rotating_load (an unbalance, or a load turning with the shaft).
std::vector<std::string> faults_of(const std::vector<std::string>& detected);

struct Peak {
  double expected_hz = 0.0, measured_hz = 0.0;
  double amplitude = 0.0, floor = 0.0, snr_db = 0.0;
  bool in_range = false;  // expected frequency inside the spectrum (below Nyquist)
};

// The impacts' timing at one line (docs/model.md §11.3): the largest mean resultant length
// r = |mean exp(2πi f t_k)| of the impact times t_k over f within tolerance of the line,
// the f it is found at, and the Rayleigh test's probability that r is that large for
// impacts at random times.
struct ImpactTiming {
  int impacts = 0;
  double resultant = 0.0, frequency_hz = 0.0, p_value = 1.0;
  // False when the impacts span no more than one period of the line: near 0 Hz every set of
  // times is in phase, so no frequency is measured (resultant 0, p 1).
  bool timed = false;
};

struct LineResult {
  LineSpec spec;
  Peak fundamental;
  // With a baseline: the fundamental's and each harmonic's rise over the baseline's
  // strongest peak in the same window and band [dB], and the impacts' timing.
  double rise_db = 0.0;
  std::vector<double> harmonic_rise_db;
  ImpactTiming timing, envelope_timing;  // of the signal's and of the envelope's impacts
  std::vector<Peak> harmonics;           // orders 2, 3, ...
  Peak lower_sideband, upper_sideband;
  std::string status;  // detected | not_detected | unresolved
  std::string reason;  // why unresolved
  bool detected() const { return status == "detected"; }
};

struct DiagnosisSettings {
  double threshold_db = 10.0;          // fundamental above its local floor
  double harmonic_threshold_db = 6.0;  // the confirming harmonic above its own floor
  int harmonics = 3;                   // highest order looked at
  double tolerance = 0.02;             // relative search half-width (at least one bin)
  // Welch segment: long enough to resolve FTF/resolve_fraction (the cage line is the
  // lowest a bearing has), at most the whole signal.
  double resolve_fraction = 3.0;
  int kurtogram_levels = 3;
  // The envelope band's lower edge: this many times the highest characteristic line (so
  // that the band holds the impacts' broadband content, not the lines themselves).
  double band_floor_factor = 4.0;
  double band_low_hz = 0.0, band_high_hz = 0.0;  // both > 0: this band, no kurtogram
  // The squared envelope |z|² (Randall and Antoni's recommendation: it weighs the impacts
  // above the noise between them), else |z|.
  bool squared_envelope = true;
  // Against a baseline (docs/model.md §11.3): shaft is detected when it stands threshold_db
  // and rose rise_db over the baseline (no harmonic asked for); a line of a defect that strikes
  // (FTF, BPFO, BPFI, BSF, 2xBSF) when at least min_impacts impacts (excursions beyond everything
  // the baseline showed, of the signal or of its band's squared envelope) are timed at it with a
  // Rayleigh probability below impact_alpha / 2 (two tests).
  double rise_db = 6.0;
  int min_impacts = 5;
  double impact_alpha = 1e-3;
  // The signal impacts are counted on the signal and the baseline averaged over this window
  // (at least one sample): a ball's contact lost over a spall lasts longer than the
  // chatter of the balls at the load zone's edges, which flick in and out of contact from
  // one sample to the next (docs/model.md §11.3). 0.1 ms: a 1 mm spall crossed at ~7 m/s.
  double impact_window_s = 1e-4;
  // +1: an impact raises the signal (resistance, |Z|: a ball losing its contact); −1: it
  // lowers it (conductance).
  int impact_sign = +1;
};

struct Diagnosis {
  Spectrum direct, envelope;
  Band band;
  double resolution_hz = 0.0;  // of the spectra searched
  std::vector<LineResult> lines;
  std::vector<std::string> detected;
  std::vector<std::string> faults;  // faults_of(detected)
  DiagnosisSettings settings;
  // Against a baseline: its spectra (the run's band and segment); the impacts of the signal
  // (beyond the baseline's extreme in the impact direction: a ball losing its load) and of
  // the squared envelope in the band (above the baseline's largest: the strike's ringing),
  // their thresholds and times [s from the first sample].
  bool against_baseline = false;
  Spectrum baseline_direct, baseline_envelope;
  std::size_t impact_window = 1;  // samples averaged before the signal impacts are counted
  double impact_threshold = 0.0, envelope_impact_threshold = 0.0;
  std::vector<double> impact_times_s, envelope_impact_times_s;
};

// The local floor around bin k: the median of the amplitudes within ±floor_bins, leaving
// out the ±guard bins around k and the bins below three bins (the mean's leakage).
double local_floor(const Spectrum& s, std::size_t k, std::size_t guard, std::size_t floor_bins);

// The strongest local maximum within tolerance of expected_hz (interpolated on the
// logarithm of the amplitudes: a Gaussian fit of three bins), with its floor and height.
Peak find_peak(const Spectrum& s, double expected_hz, double tolerance);

Diagnosis diagnose(std::span<const double> samples, double rate_hz, const BearingFrequencies& f,
                   const DiagnosisSettings& settings = {});

// The start of each excursion beyond `threshold` (above it for sign +1, below for −1),
// placed at the excursion's extreme sample [s from the first sample]. Non-finite samples
// (an open circuit) are beyond any finite threshold on the side of an infinite resistance.
std::vector<double> impact_times(std::span<const double> samples, double rate_hz, double threshold,
                                 int sign = +1);

// One time per event: of impacts that follow each other within `dead_s`, only the first (an
// event's ringing or chatter crosses a threshold several times, in the same phase of any
// line, which the Rayleigh test would count as independent strikes).
std::vector<double> one_per_event(std::span<const double> times_s, double dead_s);

// The mean of each run of `window` consecutive samples (n − window + 1 of them; the samples
// themselves for window ≤ 1); a run holding a non-finite sample (an open circuit) is infinite.
std::vector<double> moving_average(std::span<const double> samples, std::size_t window);

// The impacts' timing against one line: the largest resultant over f in
// f0 ± max(tolerance·f0, 1/span) in steps of a twentieth of 1/span, and its
// Rayleigh probability (Zar's approximation); the scan stays above 1/span. Not timed when
// span·f0 ≤ 1 (the scan would reach 0 Hz, where any times are in phase; docs/model.md §11.3).
ImpactTiming impact_timing(std::span<const double> times_s, double expected_hz, double tolerance);

// The diagnosis against a baseline (the same bearing, load and speed without the fault;
// docs/model.md §11.3): the run's own diagnosis in the band where the run is most impulsive
// relative to the baseline (unless the settings fix the band), the baseline's spectra taken
// with that band and the run's segment, each line's rise over them, and the impacts beyond the
// baseline's extreme timed at each line; the status then follows the baseline rule.
Diagnosis diagnose_against_baseline(std::span<const double> samples,
                                    std::span<const double> baseline, double rate_hz,
                                    const BearingFrequencies& f,
                                    const DiagnosisSettings& settings = {});

}  // namespace bearingsim::diagnosis
