#include "coupling/bearing_circuit.hpp"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <numbers>
#include <stdexcept>

#include "electrics/netlist.hpp"

namespace bearingsim::coupling {

SamplingClock::SamplingClock(double rate_hz, double dt) : rate_(rate_hz), dt_(dt) {
  if (!(rate_hz > 0.0)) throw std::invalid_argument("the sampling rate must be positive");
  if (!(dt > 0.0)) throw std::invalid_argument("the time step must be positive");
}

bool SamplingClock::is_sample_step(long long step) const {
  // The sample nearest to this step's time; several samples per step collapse into one.
  const long long k = std::llround(double(step) * dt_ * rate_);
  return step_of_sample(k) == step;
}

BearingCircuit::BearingCircuit(int balls, std::unique_ptr<ConductionLaw> law,
                               std::unique_ptr<electrics::Backend> backend, SpotCalculator spots)
    : balls_(balls),
      law_(std::move(law)),
      backend_(std::move(backend)),
      calculator_(std::move(spots)) {
  inner_ = network_.add_node("inner_ring");
  law_->build(network_, inner_, balls_);
  // The probe is part of the network, built once: 1 A from the outer ring (ground) into
  // the inner ring, so that V(inner) is the resistance. Per sample only values change,
  // which is what lets the native backend keep its analysed pattern.
  network_.add_current_source("probe", 0, inner_, 1.0, 0.0, 0.0,
                              "1 A into the inner ring, out of the outer ring: V(inner_ring) = R");
}

ElectricalSample BearingCircuit::sample(std::span<const mechanics::MicroContact> contacts,
                                        long long step, double time) {
  ElectricalSample s;
  s.step = step;
  s.time = time;
  calculator_.compute(contacts, balls_, spots_);
  law_->update(network_, spots_, s.ball_resistance);
  for (double r : s.ball_resistance)
    if (std::isfinite(r)) ++s.conducting_balls;
  // No conducting ball: the rings are not connected, whatever the backend would say.
  if (s.conducting_balls == 0) {
    s.resistance = std::numeric_limits<double>::infinity();
  } else {
    backend_->solve_dc_into(network_, solution_);
    s.resistance = solution_.voltage(inner_);
  }
  return s;
}

std::string BearingCircuit::netlist(const std::string& title) const {
  return electrics::write_resistance_netlist(network_, inner_, 0, title);
}

Spectrum amplitude_spectrum(std::span<const double> samples, double rate_hz) {
  Spectrum out;
  const std::size_t n = samples.size();
  if (n < 4) return out;
  double mean = 0.0;
  for (double v : samples) mean += v;
  mean /= double(n);
  std::vector<double> windowed(n);
  double gain = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * double(i) / double(n - 1)));
    windowed[i] = (samples[i] - mean) * w;
    gain += w;
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  fft.fwd(spectrum, windowed);
  const std::size_t half = n / 2 + 1;
  out.frequency_hz.resize(half);
  out.amplitude.resize(half);
  for (std::size_t k = 0; k < half; ++k) {
    out.frequency_hz[k] = double(k) * rate_hz / double(n);
    const double scale = (k == 0 || (n % 2 == 0 && k == n / 2)) ? 1.0 : 2.0;
    out.amplitude[k] = scale * std::abs(spectrum[k]) / gain;
  }
  return out;
}

std::vector<double> spectrum_peaks(const Spectrum& s, int count, double min_hz) {
  std::vector<std::size_t> maxima;
  for (std::size_t k = 1; k + 1 < s.amplitude.size(); ++k)
    if (s.frequency_hz[k] >= min_hz && s.amplitude[k] > s.amplitude[k - 1] &&
        s.amplitude[k] >= s.amplitude[k + 1])
      maxima.push_back(k);
  std::sort(maxima.begin(), maxima.end(),
            [&](std::size_t a, std::size_t b) { return s.amplitude[a] > s.amplitude[b]; });
  std::vector<double> peaks;
  for (std::size_t i = 0; i < maxima.size() && int(i) < count; ++i)
    peaks.push_back(s.frequency_hz[maxima[i]]);
  return peaks;
}

}  // namespace bearingsim::coupling
