// Spectra of a uniformly sampled signal as a vibration analyst takes them (docs/model.md §11): the
// Welch-averaged amplitude spectrum, and the envelope spectrum of the signal band-passed around its
// impulsive high-frequency content (Hilbert envelope).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace bearingsim::diagnosis {

// One-sided amplitude spectrum: a sine of amplitude A on a bin reads A.
struct Spectrum {
  std::vector<double> frequency_hz, amplitude;
  double resolution_hz = 0.0;  // bin spacing rate/segment
  int segments = 0;            // averaged (Welch)
  bool empty() const { return amplitude.empty(); }
};

// Welch's method: Hann-windowed segments of `segment` samples with 50 % overlap, each
// with its mean removed, power averaged, returned as amplitude. segment >= n: one
// segment over the whole signal.
Spectrum welch_spectrum(std::span<const double> samples, double rate_hz, std::size_t segment);

// The largest length <= n whose prime factors are 2, 3 and 5 (fast FFT sizes).
std::size_t smooth_length_at_most(std::size_t n);
std::size_t smooth_length_at_least(std::size_t n);

// The signal band-passed to [low_hz, high_hz] (mean removed, ends tapered, an ideal
// filter in the frequency domain) as its analytic signal; returns its magnitude, the
// Hilbert envelope.
std::vector<double> band_envelope(std::span<const double> samples, double rate_hz, double low_hz,
                                  double high_hz);

struct Band {
  double low_hz = 0.0, high_hz = 0.0;
  double kurtosis = 0.0;  // spectral kurtosis E|z|⁴/(E|z|²)² − 2 of the band's analytic signal
  double baseline_kurtosis = 0.0;  // the same of the baseline (most_impulsive_band_against)
};

// The band, among a dyadic tree of bands over [floor_hz, 0.95·Nyquist] (levels 1..levels,
// 2^level bands each), whose analytic signal is the most impulsive (largest spectral
// kurtosis): a reduced fast kurtogram (Antoni). A Gaussian noise band scores ≈ 0.
Band most_impulsive_band(std::span<const double> samples, double rate_hz, double floor_hz,
                         int levels = 3);

// Against a baseline (the same machine without the fault): the band of the same tree in which
// the run's spectral kurtosis most exceeds the baseline's, the band where the fault adds
// impulses, not where the healthy machine already has them (docs/model.md §11.3).
Band most_impulsive_band_against(std::span<const double> samples, std::span<const double> baseline,
                                 double rate_hz, double floor_hz, int levels = 3);

}  // namespace bearingsim::diagnosis
