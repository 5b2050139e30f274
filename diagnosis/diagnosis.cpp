#include "diagnosis/diagnosis.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

namespace bearingsim::diagnosis {
namespace {

double snr_db(double amplitude, double floor) {
  if (!(floor > 0.0)) return amplitude > 0.0 ? 300.0 : 0.0;
  return 20.0 * std::log10(std::max(amplitude, 1e-300) / floor);
}

const Spectrum& spectrum_of(const Diagnosis& d, SpectrumKind kind) {
  return kind == SpectrumKind::direct ? d.direct : d.envelope;
}

// Empty when the line can be separated in its spectrum, else why not.
std::string unresolved_reason(const LineSpec& line, const std::vector<LineSpec>& all,
                              const Spectrum& s) {
  const double bin = s.resolution_hz;
  if (s.empty() || !(line.expected_hz > 0.0)) return "no speed or no spectrum";
  if (line.expected_hz < 3.0 * bin) return "below three bins of the spectrum";
  if (line.expected_hz * 1.02 + bin > s.frequency_hz.back()) return "above the Nyquist frequency";
  for (const LineSpec& other : all)
    if (other.name != line.name && other.spectrum == line.spectrum &&
        std::abs(other.expected_hz - line.expected_hz) < 2.0 * bin)
      return "within two bins of " + other.name;
  return {};
}

}  // namespace

std::vector<LineSpec> characteristic_lines(const BearingFrequencies& f) {
  return {
      {"shaft", f.shaft_hz, SpectrumKind::direct, 0.0},
      {"FTF", f.ftf_hz, SpectrumKind::envelope, 0.0},
      {"BPFO", f.bpfo_hz, SpectrumKind::envelope, 0.0},
      {"BPFI", f.bpfi_hz, SpectrumKind::envelope, f.shaft_hz},
      {"BSF", f.bsf_hz, SpectrumKind::envelope, f.ftf_hz},
      {"2xBSF", 2.0 * f.bsf_hz, SpectrumKind::envelope, f.ftf_hz},
  };
}

std::vector<std::string> faults_of(const std::vector<std::string>& detected) {
  auto has = [&](const char* name) {
    return std::find(detected.begin(), detected.end(), name) != detected.end();
  };
  std::vector<std::string> out;
  if (has("BPFO")) out.push_back("outer_race");
  if (has("BPFI")) out.push_back("inner_race");
  const bool ball = has("BSF") || has("2xBSF");
  if (ball) out.push_back("ball");
  // A ball's defect strikes only while the cage carries the ball through the load zone:
  // its envelope carries FTF, which then is the ball's, not a fault of the cage.
  if (has("FTF") && !ball) out.push_back("cage");
  if (has("shaft")) out.push_back("rotating_load");
  return out;
}

double local_floor(const Spectrum& s, std::size_t k, std::size_t guard, std::size_t floor_bins) {
  std::vector<double> around;
  const std::size_t n = s.amplitude.size();
  const std::size_t lo = k > floor_bins ? k - floor_bins : 0;
  const std::size_t hi = std::min(n - 1, k + floor_bins);
  for (std::size_t j = std::max<std::size_t>(lo, 3); j <= hi; ++j)
    if (j + guard < k || j > k + guard) around.push_back(s.amplitude[j]);
  if (around.empty()) return 0.0;
  const auto mid = around.begin() + std::ptrdiff_t(around.size() / 2);
  std::nth_element(around.begin(), mid, around.end());
  return *mid;
}

Peak find_peak(const Spectrum& s, double expected_hz, double tolerance) {
  Peak p;
  p.expected_hz = expected_hz;
  const double bin = s.resolution_hz;
  const std::size_t n = s.amplitude.size();
  if (n < 4 || !(bin > 0.0) || !(expected_hz > 0.0)) return p;
  const double half = std::max(tolerance * expected_hz, bin);
  if (expected_hz + half > s.frequency_hz.back()) return p;
  p.in_range = true;
  const auto first = std::size_t(std::max(1.0, std::ceil((expected_hz - half) / bin)));
  const auto last = std::min(n - 2, std::size_t(std::floor((expected_hz + half) / bin)));
  // The strongest local maximum in the window; without one, the strongest bin.
  std::size_t best = std::size_t(-1), strongest = first;
  for (std::size_t k = first; k <= last; ++k) {
    if (s.amplitude[k] > s.amplitude[strongest]) strongest = k;
    const bool maximum =
        s.amplitude[k] >= s.amplitude[k - 1] && s.amplitude[k] >= s.amplitude[k + 1];
    if (maximum && (best == std::size_t(-1) || s.amplitude[k] > s.amplitude[best])) best = k;
  }
  const bool peak = best != std::size_t(-1);
  const std::size_t k = peak ? best : strongest;
  p.amplitude = s.amplitude[k];
  p.measured_hz = s.frequency_hz[k];
  if (peak && s.amplitude[k - 1] > 0.0 && s.amplitude[k + 1] > 0.0 && s.amplitude[k] > 0.0) {
    const double a = std::log(s.amplitude[k - 1]), b = std::log(s.amplitude[k]),
                 c = std::log(s.amplitude[k + 1]);
    const double denom = a - 2.0 * b + c;
    if (denom < 0.0) {
      const double shift = std::clamp(0.5 * (a - c) / denom, -0.5, 0.5);
      p.measured_hz += shift * bin;
      p.amplitude = std::exp(b - 0.25 * (a - c) * shift);
    }
  }
  const auto guard = std::size_t(std::ceil(half / bin)) + 2;
  p.floor = local_floor(s, k, guard, std::max<std::size_t>(guard + 12, 25));
  p.snr_db = peak ? snr_db(p.amplitude, p.floor) : 0.0;
  return p;
}

namespace {

// The Welch segment: long enough to resolve FTF/resolve_fraction, at most n samples.
std::size_t segment_length(std::size_t n, double rate_hz, const BearingFrequencies& f,
                           const DiagnosisSettings& settings) {
  if (!(f.ftf_hz > 0.0)) return n;
  return std::min(n, smooth_length_at_least(
                         std::size_t(std::ceil(settings.resolve_fraction * rate_hz / f.ftf_hz))));
}

Spectrum envelope_spectrum(std::span<const double> samples, double rate_hz, const Band& band,
                           std::size_t segment, bool squared) {
  if (!(band.high_hz > band.low_hz)) return {};
  std::vector<double> envelope = band_envelope(samples, rate_hz, band.low_hz, band.high_hz);
  if (squared)
    for (double& v : envelope) v *= v;
  return welch_spectrum(envelope, rate_hz, segment);
}

double rise_db(double amplitude, double baseline) {
  if (!(baseline > 0.0)) return amplitude > 0.0 ? 300.0 : 0.0;
  return 20.0 * std::log10(std::max(amplitude, 1e-300) / baseline);
}

// The extreme of the baseline in the impact direction; infinite when the baseline itself
// opens (no excursion can then be told from it).
double impact_threshold(std::span<const double> baseline, int sign) {
  double extreme = -std::numeric_limits<double>::infinity();
  for (double v : baseline) {
    if (!std::isfinite(v)) return std::numeric_limits<double>::infinity() * sign;
    extreme = std::max(extreme, sign * v);
  }
  return sign * extreme;
}

// The smallest p of a line's two impact timings.
double timing_p(const LineResult& r) {
  return std::min(r.timing.p_value, r.envelope_timing.p_value);
}

double timing_hz(const LineResult& r) {
  return r.timing.p_value <= r.envelope_timing.p_value ? r.timing.frequency_hz
                                                       : r.envelope_timing.frequency_hz;
}

// Impacts modulated by the shaft or the cage (a spall carried through the load zone) are
// timed also at their line ± any multiple of those (the gate strobes the impact train: an
// inner-race spall's impacts at BPFI, kept in the load zone once a shaft turn, also lock at
// BPFI − 5·f_shaft, near FTF): a detected line whose timing falls within one resolution
// (1/span of the impacts) of such a combination of a more certain one is that one's.
void explain_sidebands(Diagnosis& d, const BearingFrequencies& f) {
  std::vector<LineResult*> found;
  for (LineResult& r : d.lines)
    if (r.detected() && r.spec.spectrum == SpectrumKind::envelope) found.push_back(&r);
  std::sort(found.begin(), found.end(),
            [](const LineResult* a, const LineResult* b) { return timing_p(*a) < timing_p(*b); });
  const std::vector<double>& t = d.impact_times_s.size() >= d.envelope_impact_times_s.size()
                                     ? d.impact_times_s
                                     : d.envelope_impact_times_s;
  const double span = t.size() > 1 ? t.back() - t.front() : 0.0;
  const double resolution = span > 0.0 ? 1.0 / span : 0.0;
  auto combination_of = [&](double candidate, double line) {
    for (double spacing : {f.shaft_hz, f.ftf_hz}) {
      if (!(spacing > 0.0)) continue;
      const double m = std::round((candidate - line) / spacing);
      if (m != 0.0 && std::abs(candidate - (line + m * spacing)) < resolution) return true;
    }
    return false;
  };
  for (std::size_t i = 1; i < found.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      if (!found[j]->detected() || !combination_of(timing_hz(*found[i]), timing_hz(*found[j])))
        continue;
      found[i]->status = "not_detected";
      found[i]->reason = "a sideband of " + found[j]->spec.name;
      break;
    }
}

// The envelope band's lower edge: band_floor_factor times the highest characteristic line.
double band_floor_hz(const BearingFrequencies& f, const DiagnosisSettings& settings) {
  double highest = 0.0;
  for (const LineSpec& l : characteristic_lines(f)) highest = std::max(highest, l.expected_hz);
  return settings.band_floor_factor * highest;
}

bool band_fixed(const DiagnosisSettings& settings) {
  return settings.band_low_hz > 0.0 && settings.band_high_hz > settings.band_low_hz;
}

}  // namespace

Diagnosis diagnose(std::span<const double> samples, double rate_hz, const BearingFrequencies& f,
                   const DiagnosisSettings& settings) {
  Diagnosis d;
  d.settings = settings;
  const std::size_t n = samples.size();
  if (n < 16 || !(rate_hz > 0.0)) return d;
  const std::size_t segment = segment_length(n, rate_hz, f, settings);
  d.direct = welch_spectrum(samples, rate_hz, segment);
  const std::vector<LineSpec> lines = characteristic_lines(f);
  if (band_fixed(settings)) {
    d.band = {settings.band_low_hz, settings.band_high_hz, 0.0};
  } else {
    d.band = most_impulsive_band(samples, rate_hz, band_floor_hz(f, settings),
                                 settings.kurtogram_levels);
  }
  d.envelope = envelope_spectrum(samples, rate_hz, d.band, segment, settings.squared_envelope);
  d.resolution_hz = d.direct.resolution_hz;
  for (const LineSpec& spec : lines) {
    LineResult r;
    r.spec = spec;
    const Spectrum& s = spectrum_of(d, spec.spectrum);
    r.reason = unresolved_reason(spec, lines, s);
    if (!r.reason.empty()) {
      r.status = "unresolved";
      d.lines.push_back(r);
      continue;
    }
    r.fundamental = find_peak(s, spec.expected_hz, settings.tolerance);
    bool confirmed = false;
    for (int order = 2; order <= settings.harmonics; ++order) {
      Peak h = find_peak(s, order * spec.expected_hz, settings.tolerance);
      if (h.in_range && h.snr_db >= settings.harmonic_threshold_db) confirmed = true;
      r.harmonics.push_back(h);
    }
    if (spec.sideband_hz > 0.0) {
      r.lower_sideband = find_peak(s, spec.expected_hz - spec.sideband_hz, settings.tolerance);
      r.upper_sideband = find_peak(s, spec.expected_hz + spec.sideband_hz, settings.tolerance);
    }
    const bool stands = r.fundamental.snr_db >= settings.threshold_db;
    r.status = stands && confirmed ? "detected" : "not_detected";
    if (r.detected()) d.detected.push_back(spec.name);
    d.lines.push_back(r);
  }
  d.faults = faults_of(d.detected);
  return d;
}

std::vector<double> impact_times(std::span<const double> samples, double rate_hz, double threshold,
                                 int sign) {
  // NaN and ±inf compare false: an open sample is beyond on the resistance side only.
  auto beyond = [&](double v) {
    if (std::isnan(v)) return sign > 0;
    return sign > 0 ? v > threshold : v < threshold;
  };
  std::vector<double> times;
  const std::size_t n = samples.size();
  for (std::size_t i = 0; i < n;) {
    if (!beyond(samples[i])) {
      ++i;
      continue;
    }
    std::size_t extreme = i;
    std::size_t j = i;
    for (; j < n && beyond(samples[j]); ++j) {
      const double v =
          std::isnan(samples[j]) ? std::numeric_limits<double>::infinity() * sign : samples[j];
      const double e = std::isnan(samples[extreme]) ? std::numeric_limits<double>::infinity() * sign
                                                    : samples[extreme];
      if (sign * v > sign * e) extreme = j;
    }
    times.push_back(double(extreme) / rate_hz);
    i = j;
  }
  return times;
}

std::vector<double> one_per_event(std::span<const double> times_s, double dead_s) {
  std::vector<double> events;
  double last = 0.0;
  for (double t : times_s) {
    if (events.empty() || t - last >= dead_s) events.push_back(t);
    last = t;
  }
  return events;
}

std::vector<double> moving_average(std::span<const double> samples, std::size_t window) {
  if (window <= 1) return {samples.begin(), samples.end()};
  if (samples.size() < window) return {};
  std::vector<double> out(samples.size() - window + 1);
  for (std::size_t i = 0; i < out.size(); ++i) {
    double sum = 0.0;
    bool open = false;
    for (std::size_t j = i; j < i + window; ++j) {
      if (!std::isfinite(samples[j])) open = true;
      sum += samples[j];
    }
    out[i] = open ? std::numeric_limits<double>::infinity() : sum / double(window);
  }
  return out;
}

ImpactTiming impact_timing(std::span<const double> times_s, double expected_hz, double tolerance) {
  ImpactTiming t;
  t.impacts = int(times_s.size());
  t.frequency_hz = expected_hz;
  if (times_s.empty() || !(expected_hz > 0.0)) return t;
  const double span = times_s.back() - times_s.front();
  // Impacts within one period of the line cannot be timed at it: the window
  // f0 ± 1/span would reach 0 Hz, where every resultant is 1 (docs/model.md §11.3).
  if (!(span * expected_hz > 1.0)) return t;
  t.timed = true;
  const double half = std::max(tolerance * expected_hz, span > 0.0 ? 1.0 / span : 0.0);
  // Not below 1/span: there the phases of any times cover less than a turn and line up (a
  // cluster of 9 impacts over 32 ms against FTF, 31.4 ± 30.9 Hz, had r = 0.999 at 0.6 Hz).
  const double low = std::max(expected_hz - half, 1.0 / span), high = expected_hz + half;
  const double step = span > 0.0 ? 1.0 / (20.0 * span) : high - low;
  for (double f = low; f <= high + 0.5 * step; f += step) {
    std::complex<double> sum = 0.0;
    for (double tk : times_s) sum += std::polar(1.0, 2.0 * std::numbers::pi * f * tk);
    const double r = std::abs(sum) / double(times_s.size());
    if (r > t.resultant) {
      t.resultant = r;
      t.frequency_hz = f;
    }
  }
  // Zar (Biostatistical Analysis, eq. 27.4): P(R ≥ R_obs) for N uniform phases at one f.
  const double N = double(times_s.size()), R = N * t.resultant;
  const double p_one = std::clamp(
      std::exp(std::sqrt(1.0 + 4.0 * N + 4.0 * (N * N - R * R)) - (1.0 + 2.0 * N)), 0.0, 1.0);
  // The largest of a scan over [low, high]: Davies' up-crossing bound for the Rayleigh statistic
  // Z = −ln p of times spread over `span` (the phase's rate of change has standard deviation
  // 2π·span/√12), P(max Z > z) ≤ p + (high − low)·span·√(π/3)·√z·p (docs/model.md §11.3).
  const double scanned = (high - low) * span;
  t.p_value = p_one > 0.0 ? std::min(1.0, p_one * (1.0 + std::sqrt(std::numbers::pi / 3.0) *
                                                             scanned * std::sqrt(-std::log(p_one))))
                          : 0.0;
  return t;
}

Diagnosis diagnose_against_baseline(std::span<const double> samples,
                                    std::span<const double> baseline, double rate_hz,
                                    const BearingFrequencies& f,
                                    const DiagnosisSettings& settings) {
  if (baseline.size() < 16) return diagnose(samples, rate_hz, f, settings);
  // The envelope band where the run is more impulsive than the baseline: the run's own most
  // impulsive band may be the healthy bearing's (the chatter of the load zone's edge balls).
  DiagnosisSettings in_band = settings;
  Band band;
  if (!band_fixed(settings)) {
    band = most_impulsive_band_against(samples, baseline, rate_hz, band_floor_hz(f, settings),
                                       settings.kurtogram_levels);
    in_band.band_low_hz = band.low_hz;
    in_band.band_high_hz = band.high_hz;
  }
  Diagnosis d = diagnose(samples, rate_hz, f, in_band);
  d.settings = settings;
  if (!band_fixed(settings)) d.band = band;
  if (d.direct.empty()) return d;
  d.against_baseline = true;
  const std::size_t segment = segment_length(samples.size(), rate_hz, f, settings);
  d.baseline_direct = welch_spectrum(baseline, rate_hz, segment);
  d.baseline_envelope =
      envelope_spectrum(baseline, rate_hz, d.band, segment, settings.squared_envelope);
  // The signal impacts on the averaged signal, timed at the middle of their window.
  const std::size_t longest = std::min(samples.size(), baseline.size()) / 4;
  d.impact_window = std::clamp<std::size_t>(
      std::size_t(std::lround(std::max(0.0, settings.impact_window_s) * rate_hz)), 1, longest);
  const std::vector<double> averaged = moving_average(samples, d.impact_window);
  d.impact_threshold =
      impact_threshold(moving_average(baseline, d.impact_window), settings.impact_sign);
  // Strikes of one defect come at least a period of its line apart: excursions within half
  // the shortest line's period are one event (docs/model.md §11.3).
  double highest_hz = 0.0;
  for (const LineSpec& l : characteristic_lines(f))
    highest_hz = std::max(highest_hz, l.expected_hz);
  const double dead_s = highest_hz > 0.0 ? 0.5 / highest_hz : 0.0;
  d.impact_times_s = one_per_event(
      impact_times(averaged, rate_hz, d.impact_threshold, settings.impact_sign), dead_s);
  for (double& t : d.impact_times_s) t += 0.5 * double(d.impact_window - 1) / rate_hz;
  if (d.band.high_hz > d.band.low_hz) {
    auto squared_envelope = [&](std::span<const double> x) {
      std::vector<double> e = band_envelope(x, rate_hz, d.band.low_hz, d.band.high_hz);
      for (double& v : e) v *= v;
      return e;
    };
    d.envelope_impact_threshold = impact_threshold(squared_envelope(baseline), +1);
    d.envelope_impact_times_s = one_per_event(
        impact_times(squared_envelope(samples), rate_hz, d.envelope_impact_threshold, +1), dead_s);
  }
  d.detected.clear();
  LineResult* unconfirmed_shaft = nullptr;
  for (LineResult& r : d.lines) {
    if (r.status == "unresolved") continue;
    const bool direct = r.spec.spectrum == SpectrumKind::direct;
    const Spectrum& base = direct ? d.baseline_direct : d.baseline_envelope;
    auto rise_of = [&](const Peak& p) {
      return rise_db(p.amplitude, find_peak(base, p.expected_hz, settings.tolerance).amplitude);
    };
    r.rise_db = rise_of(r.fundamental);
    r.harmonic_rise_db.clear();
    bool confirmed = false;
    for (const Peak& h : r.harmonics) {
      r.harmonic_rise_db.push_back(h.in_range ? rise_of(h) : 0.0);
      if (h.in_range && h.snr_db >= settings.harmonic_threshold_db) confirmed = true;
    }
    r.timing = impact_timing(d.impact_times_s, r.spec.expected_hz, settings.tolerance);
    r.envelope_timing =
        impact_timing(d.envelope_impact_times_s, r.spec.expected_hz, settings.tolerance);
    bool found = false;
    if (direct) {
      // A load turning with the shaft: the line stands and rose over the baseline. No
      // harmonic is asked for: the rise is the confirmation, and a rotating load's R(t) is
      // nearly a sine (an unbalance of a tenth of the load: 2x at 6 % of 1x, at the
      // spectrum's floor; docs/model.md §11.3). Without one it may yet be a strike's gate
      // (below).
      found = r.fundamental.snr_db >= settings.threshold_db && r.rise_db >= settings.rise_db;
      if (found && !confirmed) unconfirmed_shaft = &r;
    } else {
      // A defect that strikes: impacts beyond the baseline, timed at the line.
      auto timed = [&](const ImpactTiming& t) {
        return t.impacts >= settings.min_impacts && t.p_value < 0.5 * settings.impact_alpha;
      };
      found = timed(r.timing) || timed(r.envelope_timing);
      // Excursions timed more closely at the shaft than at the line are the signal lifted
      // by a load turning with the shaft, not strikes.
      const double shaft_r =
          impact_timing(d.impact_times_s, f.shaft_hz, settings.tolerance).resultant;
      if (found && !timed(r.envelope_timing) && shaft_r >= r.timing.resultant) {
        found = false;
        r.reason = "the impacts are timed at the shaft";
      }
    }
    r.status = found ? "detected" : "not_detected";
  }
  explain_sidebands(d, f);
  // Strikes kept to the load zone by the shaft (an inner-race spall) lift R once a turn: a
  // line at the shaft of their own, whose harmonics may lie below the floor. Beside a
  // detected strike, a shaft line without a harmonic is taken as the strikes' gate.
  if (unconfirmed_shaft)
    for (const LineResult& r : d.lines)
      if (r.detected() && r.spec.spectrum == SpectrumKind::envelope) {
        unconfirmed_shaft->status = "not_detected";
        unconfirmed_shaft->reason = "no harmonic, beside the strikes of " + r.spec.name;
        break;
      }
  for (const LineResult& r : d.lines)
    if (r.detected()) d.detected.push_back(r.spec.name);
  d.faults = faults_of(d.detected);
  return d;
}

}  // namespace bearingsim::diagnosis
