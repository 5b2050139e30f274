#include "diagnosis/spectra.hpp"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

namespace bearingsim::diagnosis {
namespace {

constexpr double pi = std::numbers::pi;

bool is_smooth(std::size_t n) {
  for (std::size_t p : {2u, 3u, 5u})
    while (n % p == 0) n /= p;
  return n == 1;
}

// The mean-free signal with cosine tapers over its first and last 2 % (so that the
// circular filter does not ring on the jump between its ends), zero-padded to `padded`.
std::vector<double> tapered(std::span<const double> x, std::size_t padded) {
  const std::size_t n = x.size();
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= double(n);
  std::vector<double> out(padded, 0.0);
  const std::size_t ramp = std::max<std::size_t>(1, n / 50);
  for (std::size_t i = 0; i < n; ++i) {
    double w = 1.0;
    const std::size_t edge = std::min(i, n - 1 - i);
    if (edge < ramp) w = 0.5 * (1.0 - std::cos(pi * double(edge) / double(ramp)));
    out[i] = (x[i] - mean) * w;
  }
  return out;
}

// The analytic signal of the band [low, high] from the spectrum of the padded signal.
std::vector<std::complex<double>> band_analytic(const std::vector<std::complex<double>>& spectrum,
                                                double rate_hz, double low_hz, double high_hz,
                                                Eigen::FFT<double>& fft) {
  const std::size_t m = spectrum.size();
  std::vector<std::complex<double>> band(m, 0.0);
  for (std::size_t k = 1; k < (m + 1) / 2; ++k) {
    const double f = double(k) * rate_hz / double(m);
    if (f >= low_hz && f <= high_hz) band[k] = 2.0 * spectrum[k];  // positive side only
  }
  std::vector<std::complex<double>> z;
  fft.inv(z, band);
  return z;
}

}  // namespace

std::size_t smooth_length_at_least(std::size_t n) {
  while (!is_smooth(n)) ++n;
  return n;
}

std::size_t smooth_length_at_most(std::size_t n) {
  while (n > 1 && !is_smooth(n)) --n;
  return n;
}

Spectrum welch_spectrum(std::span<const double> samples, double rate_hz, std::size_t segment) {
  Spectrum out;
  const std::size_t n = samples.size();
  if (n < 8 || !(rate_hz > 0.0)) return out;
  const std::size_t m = smooth_length_at_most(std::min(segment, n));
  const std::size_t hop = std::max<std::size_t>(1, m / 2);
  std::vector<double> window(m);
  double gain = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    window[i] = 0.5 * (1.0 - std::cos(2.0 * pi * double(i) / double(m)));
    gain += window[i];
  }
  const std::size_t half = m / 2 + 1;
  std::vector<double> power(half, 0.0);
  Eigen::FFT<double> fft;
  std::vector<double> buffer(m);
  std::vector<std::complex<double>> spectrum;
  int segments = 0;
  for (std::size_t start = 0; start + m <= n; start += hop) {
    double mean = 0.0;
    for (std::size_t i = 0; i < m; ++i) mean += samples[start + i];
    mean /= double(m);
    for (std::size_t i = 0; i < m; ++i) buffer[i] = (samples[start + i] - mean) * window[i];
    fft.fwd(spectrum, buffer);
    for (std::size_t k = 0; k < half; ++k) power[k] += std::norm(spectrum[k]);
    ++segments;
  }
  out.segments = segments;
  out.resolution_hz = rate_hz / double(m);
  out.frequency_hz.resize(half);
  out.amplitude.resize(half);
  for (std::size_t k = 0; k < half; ++k) {
    out.frequency_hz[k] = double(k) * out.resolution_hz;
    const double scale = (k == 0 || (m % 2 == 0 && k == m / 2)) ? 1.0 : 2.0;
    out.amplitude[k] = scale * std::sqrt(power[k] / double(segments)) / gain;
  }
  return out;
}

std::vector<double> band_envelope(std::span<const double> samples, double rate_hz, double low_hz,
                                  double high_hz) {
  const std::size_t n = samples.size();
  if (n < 8) return {};
  const std::size_t padded = smooth_length_at_least(n);
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  fft.fwd(spectrum, tapered(samples, padded));
  const auto z = band_analytic(spectrum, rate_hz, low_hz, high_hz, fft);
  std::vector<double> envelope(n);
  for (std::size_t i = 0; i < n; ++i) envelope[i] = std::abs(z[i]);
  return envelope;
}

namespace {

// The spectral kurtosis E|z|⁴/(E|z|²)² − 2 of the analytic signal of every band of the
// dyadic tree over [floor_hz, 0.95·Nyquist] (levels 1..levels, 2^level bands each, in that
// order); an empty list when the signal is too short or the floor above the top.
std::vector<Band> band_tree(std::span<const double> samples, double rate_hz, double floor_hz,
                            int levels) {
  std::vector<Band> out;
  const std::size_t n = samples.size();
  const double top = 0.95 * 0.5 * rate_hz;
  if (n < 8 || !(floor_hz < top)) return out;
  const std::size_t padded = smooth_length_at_least(n);
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  fft.fwd(spectrum, tapered(samples, padded));
  // The tapered ends are left out of the statistics.
  const std::size_t skip = n / 50;
  for (int level = 1; level <= levels; ++level) {
    const int count = 1 << level;
    const double width = (top - floor_hz) / count;
    for (int b = 0; b < count; ++b) {
      const double low = floor_hz + b * width, high = low + width;
      const auto z = band_analytic(spectrum, rate_hz, low, high, fft);
      double m2 = 0.0, m4 = 0.0;
      for (std::size_t i = skip; i < n - skip; ++i) {
        const double p = std::norm(z[i]);
        m2 += p;
        m4 += p * p;
      }
      const double count_used = double(n - 2 * skip);
      m2 /= count_used;
      m4 /= count_used;
      const double sk = m2 > 0.0 ? m4 / (m2 * m2) - 2.0 : -1e300;
      out.push_back({low, high, sk});
    }
  }
  return out;
}

}  // namespace

Band most_impulsive_band(std::span<const double> samples, double rate_hz, double floor_hz,
                         int levels) {
  const std::vector<Band> tree = band_tree(samples, rate_hz, floor_hz, levels);
  if (tree.empty()) return {};
  Band best{0.0, 0.0, -1e300};
  for (const Band& b : tree)
    if (b.kurtosis > best.kurtosis) best = b;
  if (best.kurtosis == -1e300) return {floor_hz, 0.95 * 0.5 * rate_hz, 0.0};
  return best;
}

Band most_impulsive_band_against(std::span<const double> samples, std::span<const double> baseline,
                                 double rate_hz, double floor_hz, int levels) {
  const std::vector<Band> run = band_tree(samples, rate_hz, floor_hz, levels);
  const std::vector<Band> base = band_tree(baseline, rate_hz, floor_hz, levels);
  if (run.empty() || run.size() != base.size())
    return most_impulsive_band(samples, rate_hz, floor_hz, levels);
  std::size_t best = run.size();
  for (std::size_t i = 0; i < run.size(); ++i) {
    if (run[i].kurtosis == -1e300 || base[i].kurtosis == -1e300) continue;
    if (best == run.size() ||
        run[i].kurtosis - base[i].kurtosis > run[best].kurtosis - base[best].kurtosis)
      best = i;
  }
  if (best == run.size()) return most_impulsive_band(samples, rate_hz, floor_hz, levels);
  Band out = run[best];
  out.baseline_kurtosis = base[best].kurtosis;
  return out;
}

}  // namespace bearingsim::diagnosis
