// The diagnosis on synthetic signals whose lines are known: impulse trains exciting a
// decaying resonance (a spall's impacts), modulated as a load zone would, in Gaussian
// noise. The expected frequencies are those the signal was built with.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "diagnosis/diagnosis.hpp"

namespace bearingsim::diagnosis {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double rate = 50e3;

// 6208 at 500 rad/s (outer ring fixed): shaft 79.58 Hz, FTF 31.51, BPFO 283.6,
// BPFI 432.6, BSF 183.1 Hz.
BearingFrequencies f6208() {
  return {79.577, 31.51, 283.6, 432.6, 183.1};
}

std::vector<double> noise(std::size_t n, double sigma, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> g(0.0, sigma);
  std::vector<double> x(n);
  for (double& v : x) v = g(gen);
  return x;
}

// Impacts at rate f_impact, each ringing a 9 kHz resonance that decays in ~0.2 ms, of
// amplitude modulation(t); added to x.
template <class Modulation>
void add_impacts(std::vector<double>& x, double f_impact, double amplitude, Modulation modulation) {
  const double f_res = 9000.0, decay = 5000.0;
  const double period = 1.0 / f_impact;
  const double duration = double(x.size()) / rate;
  for (double t0 = 0.3 * period; t0 < duration; t0 += period) {
    const double a = amplitude * modulation(t0);
    const auto first = std::size_t(std::ceil(t0 * rate));
    for (std::size_t i = first; i < x.size(); ++i) {
      const double tau = double(i) / rate - t0;
      if (tau > 10.0 / decay) break;
      x[i] += a * std::exp(-decay * tau) * std::sin(2 * pi * f_res * tau);
    }
  }
}

const LineResult& line(const Diagnosis& d, const std::string& name) {
  for (const LineResult& l : d.lines)
    if (l.spec.name == name) return l;
  throw std::runtime_error("no line " + name);
}

TEST(Welch, SineReadsItsAmplitudeAndAveragingSteadiesTheFloor) {
  const std::size_t n = 100000;
  std::vector<double> x = noise(n, 1.0, 3);
  for (std::size_t i = 0; i < n; ++i) x[i] += 2.0 * std::sin(2 * pi * 1250.0 * double(i) / rate);
  const Spectrum one = welch_spectrum(x, rate, n);
  const Spectrum many = welch_spectrum(x, rate, 5000);
  EXPECT_EQ(one.segments, 1);
  EXPECT_EQ(many.segments, 39);  // 50 % overlap: 2·100000/5000 − 1
  EXPECT_DOUBLE_EQ(many.resolution_hz, 10.0);
  // 1250 Hz sits on a bin of both: the Hann-corrected amplitude reads 2.
  const auto k = std::size_t(1250.0 / many.resolution_hz);
  EXPECT_NEAR(many.amplitude[k], 2.0, 0.05);
  // Noise bins: the relative spread of the amplitudes falls as 1/sqrt(segments) (a
  // single periodogram's amplitude is Rayleigh: spread 0.52 of its mean).
  auto spread = [](const Spectrum& s, double from, double to) {
    double sum = 0, sum2 = 0;
    int m = 0;
    for (std::size_t i = 0; i < s.amplitude.size(); ++i)
      if (s.frequency_hz[i] > from && s.frequency_hz[i] < to) {
        sum += s.amplitude[i];
        sum2 += s.amplitude[i] * s.amplitude[i];
        ++m;
      }
    const double mean = sum / m;
    return std::sqrt(sum2 / m - mean * mean) / mean;
  };
  EXPECT_NEAR(spread(one, 3000, 20000), 0.52, 0.05);
  EXPECT_LT(spread(many, 3000, 20000), 0.52 / std::sqrt(39.0) * 1.6);
}

TEST(Envelope, AmplitudeModulatedCarrierGivesItsModulation) {
  // A·(1 + m·cos 2π·fm·t)·sin 2π·fc·t: the envelope is A·(1 + m cos), its spectrum a line
  // of A·m at fm.
  const std::size_t n = 50000;
  const double A = 1.5, m = 0.4, fm = 120.0, fc = 10000.0;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = double(i) / rate;
    x[i] = A * (1 + m * std::cos(2 * pi * fm * t)) * std::sin(2 * pi * fc * t);
  }
  const std::vector<double> env = band_envelope(x, rate, 8000.0, 12000.0);
  // Away from the tapered ends the envelope is A·(1 + m cos).
  for (std::size_t i = n / 10; i < n - n / 10; i += 997) {
    const double t = double(i) / rate;
    EXPECT_NEAR(env[i], A * (1 + m * std::cos(2 * pi * fm * t)), 0.01 * A);
  }
  const Spectrum s = welch_spectrum(env, rate, 5000);
  const Peak p = find_peak(s, fm, 0.02);
  EXPECT_NEAR(p.measured_hz, fm, 0.5);
  EXPECT_NEAR(p.amplitude, A * m, 0.03 * A * m);
}

TEST(Kurtogram, PicksTheBandOfTheImpacts) {
  std::vector<double> x = noise(20000, 0.05, 5);
  add_impacts(x, 283.6, 1.0, [](double) { return 1.0; });
  const Band b = most_impulsive_band(x, rate, 2000.0, 3);
  EXPECT_LE(b.low_hz, 9000.0);
  EXPECT_GE(b.high_hz, 9000.0);
  EXPECT_GT(b.kurtosis, 1.0);
  // Gaussian noise alone: the spectral kurtosis of every band is near 0.
  const Band quiet = most_impulsive_band(noise(20000, 1.0, 6), rate, 2000.0, 3);
  EXPECT_LT(quiet.kurtosis, 0.3);
}

TEST(Diagnosis, OuterRaceImpactsAreBpfoOnly) {
  // 0.1 s: the must-show run's length.
  std::vector<double> x = noise(5000, 0.1, 7);
  add_impacts(x, 283.6, 1.0, [](double) { return 1.0; });
  const Diagnosis d = diagnose(x, rate, f6208());
  ASSERT_EQ(d.detected, std::vector<std::string>{"BPFO"});
  const LineResult& bpfo = line(d, "BPFO");
  EXPECT_NEAR(bpfo.fundamental.measured_hz, 283.6, 0.02 * 283.6);
  EXPECT_GE(bpfo.fundamental.snr_db, d.settings.threshold_db);
  EXPECT_NEAR(bpfo.harmonics[0].expected_hz, 2 * 283.6, 1e-9);
  // The segment resolves a third of FTF (31.5/3 = 10.5 Hz), which 0.1 s (10 Hz) allows.
  EXPECT_LE(d.resolution_hz, 31.51 / 3.0);
  EXPECT_GE(d.resolution_hz, 10.0);
  EXPECT_EQ(d.direct.segments, 1);
}

TEST(Diagnosis, InnerRaceImpactsAreBpfiWithShaftSidebandsNotBpfo) {
  // The spall turns with the shaft through the load zone: its impacts are modulated at
  // the shaft frequency, which puts sidebands at BPFI ± shaft.
  const BearingFrequencies f = f6208();
  std::vector<double> x = noise(5000, 0.1, 8);
  add_impacts(x, f.bpfi_hz, 1.0,
              [&](double t) { return std::max(0.0, std::cos(2 * pi * f.shaft_hz * t)) + 0.1; });
  const Diagnosis d = diagnose(x, rate, f);
  const LineResult& bpfi = line(d, "BPFI");
  EXPECT_TRUE(bpfi.detected());
  EXPECT_NEAR(bpfi.fundamental.measured_hz, f.bpfi_hz, 0.02 * f.bpfi_hz);
  EXPECT_GE(bpfi.lower_sideband.snr_db, d.settings.threshold_db);
  EXPECT_GE(bpfi.upper_sideband.snr_db, d.settings.threshold_db);
  EXPECT_NEAR(bpfi.lower_sideband.measured_hz, f.bpfi_hz - f.shaft_hz, 0.02 * f.bpfi_hz);
  EXPECT_FALSE(line(d, "BPFO").detected());
}

// The sidebands' level in closed form. Impacts at BPFI of strength g(θ), θ the spall's shaft
// phase from the load direction, put lines in the envelope spectrum at BPFI + k·f_shaft in
// proportion to c_k = (1/2π)∫g(θ)·e^(−ikθ)dθ (the impacts' phases fill [0, 2π) evenly since
// BPFI/f_shaft is not an integer). For a gate g = 1 on the arcs θ1 < |θ| < θ2 and 0 elsewhere
// (squared envelope or not: g² = g) c_k/c_0 = (sin kθ2 − sin kθ1)/(k·(θ2 − θ1)). The 2D
// model's inner spall strikes only near the load zone's edges (docs/studies.md): θ1 = 46°,
// θ2 = 90° gives ± f_shaft at 0.366 of BPFI (−8.7 dB) and ± 2·f_shaft at 0.649 (−3.8 dB);
// a gate over the whole load zone (θ1 = 0) gives 2/π (−3.9 dB) and 0.
double gate_ratio_db(int k, double from, double to) {
  return 20 * std::log10(std::abs(std::sin(k * to) - std::sin(k * from)) / (k * (to - from)));
}

TEST(Diagnosis, ShaftSidebandsStandAsTheLoadZoneGatePutsThem) {
  const BearingFrequencies f = f6208();
  for (const auto& [from_deg, to_deg] : {std::pair{46.0, 90.0}, std::pair{0.0, 90.0}}) {
    const double from = from_deg * pi / 180, to = to_deg * pi / 180;
    std::vector<double> x = noise(50000, 0.01, 21);  // 1 s: 432 impacts, 21 Welch segments
    add_impacts(x, f.bpfi_hz, 1.0, [&](double t) {
      const double theta = std::remainder(2 * pi * f.shaft_hz * t, 2 * pi);
      return std::abs(theta) > from && std::abs(theta) < to ? 1.0 : 0.0;
    });
    const Diagnosis d = diagnose(x, rate, f);
    const LineResult& bpfi = line(d, "BPFI");
    ASSERT_TRUE(bpfi.detected()) << from_deg;
    const double carrier = bpfi.fundamental.amplitude;
    auto relative_db = [&](const Peak& p) { return 20 * std::log10(p.amplitude / carrier); };
    // 1 dB: the peak's interpolated amplitude between bins, and the noise under a line
    // 0.37 of the carrier's height.
    EXPECT_NEAR(relative_db(bpfi.lower_sideband), gate_ratio_db(1, from, to), 1.0) << from_deg;
    EXPECT_NEAR(relative_db(bpfi.upper_sideband), gate_ratio_db(1, from, to), 1.0) << from_deg;
    if (from_deg > 0) {
      for (double side : {-2.0, 2.0}) {
        const Peak p = find_peak(d.envelope, f.bpfi_hz + side * f.shaft_hz, d.settings.tolerance);
        EXPECT_NEAR(relative_db(p), gate_ratio_db(2, from, to), 1.0) << side;
      }
    }
  }
}

TEST(Diagnosis, BallImpactsOnBothRacesAre2xBsf) {
  const BearingFrequencies f = f6208();
  std::vector<double> x = noise(15000, 0.1, 9);
  add_impacts(x, 2 * f.bsf_hz, 1.0, [](double) { return 1.0; });
  const Diagnosis d = diagnose(x, rate, f);
  EXPECT_TRUE(line(d, "2xBSF").detected());
  EXPECT_FALSE(line(d, "BPFO").detected());
  EXPECT_FALSE(line(d, "BPFI").detected());
  EXPECT_NEAR(line(d, "2xBSF").fundamental.measured_hz, 2 * f.bsf_hz, 0.02 * 2 * f.bsf_hz);
}

TEST(Diagnosis, BallImpactsCarriedThroughTheLoadZoneAreTheBallNotTheCage) {
  // A ball's spall strikes both races (2xBSF) only while the cage carries the ball through
  // the load zone: the impacts are modulated at FTF, which puts FTF in the envelope and
  // sidebands at 2xBSF ± FTF. The fault is the ball's.
  const BearingFrequencies f = f6208();
  std::vector<double> x = noise(15000, 0.1, 17);
  add_impacts(x, 2 * f.bsf_hz, 1.0,
              [&](double t) { return std::max(0.0, std::cos(2 * pi * f.ftf_hz * t)) + 0.1; });
  const Diagnosis d = diagnose(x, rate, f);
  const LineResult& ball = line(d, "2xBSF");
  EXPECT_TRUE(ball.detected());
  EXPECT_NEAR(ball.fundamental.measured_hz, 2 * f.bsf_hz, 0.02 * 2 * f.bsf_hz);
  EXPECT_NEAR(ball.upper_sideband.expected_hz, 2 * f.bsf_hz + f.ftf_hz, 1e-9);
  EXPECT_GE(ball.upper_sideband.snr_db, d.settings.threshold_db);
  EXPECT_GE(ball.lower_sideband.snr_db, d.settings.threshold_db);
  EXPECT_EQ(d.faults, std::vector<std::string>{"ball"});
}

TEST(Diagnosis, FaultsNamedFromTheLines) {
  using V = std::vector<std::string>;
  EXPECT_EQ(faults_of({"BPFO"}), V{"outer_race"});
  EXPECT_EQ(faults_of({"BPFI"}), V{"inner_race"});
  EXPECT_EQ(faults_of({"FTF"}), V{"cage"});
  EXPECT_EQ(faults_of({"FTF", "2xBSF"}), V{"ball"});
  EXPECT_EQ(faults_of({"BSF"}), V{"ball"});
  EXPECT_EQ(faults_of({"shaft", "BPFO"}), (V{"outer_race", "rotating_load"}));
  EXPECT_TRUE(faults_of({}).empty());
}

TEST(Diagnosis, UnbalanceIsTheShaftLine) {
  // A load turning with the shaft: a resistance that falls with the load, R ∝ 1/(1 + a·cos)
  // (harmonics from the nonlinearity), in noise.
  const BearingFrequencies f = f6208();
  std::vector<double> x = noise(15000, 0.01, 10);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] += 1.0 / (1.0 + 0.3 * std::cos(2 * pi * f.shaft_hz * double(i) / rate));
  const Diagnosis d = diagnose(x, rate, f);
  ASSERT_EQ(d.detected, std::vector<std::string>{"shaft"});
  EXPECT_NEAR(line(d, "shaft").fundamental.measured_hz, f.shaft_hz, 0.02 * f.shaft_hz);
}

TEST(Diagnosis, HealthyDetectsNothingEvenWithASmoothBallPassLine) {
  // Noise plus the smooth variation of a healthy bearing (the loaded balls changing at
  // BPFO: varying compliance): not impulsive, so the envelope shows no line.
  const BearingFrequencies f = f6208();
  for (unsigned seed : {11u, 12u, 13u, 14u}) {
    std::vector<double> x = noise(15000, 0.1, seed);
    for (std::size_t i = 0; i < x.size(); ++i)
      x[i] += 0.2 * std::sin(2 * pi * f.bpfo_hz * double(i) / rate);
    const Diagnosis d = diagnose(x, rate, f);
    EXPECT_TRUE(d.detected.empty()) << "seed " << seed << ": " << d.detected.front();
  }
}

TEST(Diagnosis, ALineTheResolutionCannotSeparateIsUnresolved) {
  // 20 ms: 50 Hz bins; FTF (31.5 Hz) is below three bins, and its impacts, however
  // strong, are never reported as found.
  const BearingFrequencies f = f6208();
  std::vector<double> x = noise(1000, 0.1, 15);
  add_impacts(x, f.ftf_hz, 1.0, [](double) { return 1.0; });
  const Diagnosis d = diagnose(x, rate, f);
  EXPECT_NEAR(d.resolution_hz, 50.0, 1e-9);
  const LineResult& ftf = line(d, "FTF");
  EXPECT_EQ(ftf.status, "unresolved");
  EXPECT_FALSE(ftf.detected());
  EXPECT_EQ(std::count(d.detected.begin(), d.detected.end(), "FTF"), 0);
}

TEST(Diagnosis, NoHarmonicNoDetection) {
  // A pure tone at BPFO in the envelope (sinusoidal modulation of the carrier) has no
  // harmonic: the rule needs one to confirm.
  const BearingFrequencies f = f6208();
  std::vector<double> x = noise(15000, 0.05, 16);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = double(i) / rate;
    x[i] += (1 + 0.5 * std::cos(2 * pi * f.bpfo_hz * t)) * std::sin(2 * pi * 9000.0 * t);
  }
  DiagnosisSettings s;
  s.squared_envelope = false;  // squared, a sine modulation has a 2x harmonic of its own
  s.band_low_hz = 7000;
  s.band_high_hz = 11000;
  const Diagnosis d = diagnose(x, rate, f, s);
  const LineResult& bpfo = line(d, "BPFO");
  EXPECT_GE(bpfo.fundamental.snr_db, s.threshold_db);  // the line is there
  EXPECT_FALSE(bpfo.detected());                       // but unconfirmed
}

}  // namespace
}  // namespace bearingsim::diagnosis

namespace bearingsim::diagnosis {
namespace {

// A healthy bearing of the physical models, schematically: the loaded balls change at BPFO
// (varying compliance) as a two-level square wave, with noise whose strength follows it.
// The impacts a spall adds: a ball losing its load raises the resistance for ~0.15 ms.
std::vector<double> varying_compliance(std::size_t n, unsigned seed) {
  std::vector<double> x = noise(n, 1.0, seed);
  const double bpfo = f6208().bpfo_hz;
  for (std::size_t i = 0; i < n; ++i) {
    const bool more_balls = std::sin(2 * pi * bpfo * double(i) / rate) > 0.0;
    x[i] = (more_balls ? 62.0 : 68.0) + (more_balls ? 1.5 : 0.8) * x[i];
  }
  return x;
}

void add_contact_losses(std::vector<double>& x, double f_impact, double height, double first_s,
                        std::function<bool(double)> in_load_zone) {
  const double duration = double(x.size()) / rate;
  for (double t0 = first_s; t0 < duration; t0 += 1.0 / f_impact) {
    if (!in_load_zone(t0)) continue;
    const auto first = std::size_t(t0 * rate);
    for (std::size_t i = first; i < std::min(x.size(), first + 8); ++i) x[i] += height;
  }
}

TEST(ImpactTiming, ExcursionsAreTimedAtTheirExtremeAndOpenSamplesAreBeyond) {
  std::vector<double> x(100, 1.0);
  x[10] = 3.0, x[11] = 5.0, x[12] = 2.5;  // one excursion, its extreme at 11
  x[40] = std::numeric_limits<double>::infinity();
  x[70] = std::numeric_limits<double>::quiet_NaN();
  x[90] = 0.2;  // below: only an impact of the conductance's kind
  const auto up = impact_times(x, 1000.0, 2.0, +1);
  ASSERT_EQ(up.size(), 3u);
  EXPECT_DOUBLE_EQ(up[0], 0.011);
  EXPECT_DOUBLE_EQ(up[1], 0.040);
  EXPECT_DOUBLE_EQ(up[2], 0.070);
  const auto down = impact_times(x, 1000.0, 0.5, -1);
  ASSERT_EQ(down.size(), 1u);
  EXPECT_DOUBLE_EQ(down[0], 0.090);
}

TEST(ImpactTiming, ImpactsWithinOnePeriodOfTheLineAreNotTimed) {
  // Two impacts 12.5 ms apart against FTF (31.5 Hz, a 31.7 ms period): the window
  // f0 ± 1/span would reach −48.5 Hz, and near 0 Hz any times are in phase (r → 1).
  const std::vector<double> two{0.010, 0.0225};
  const ImpactTiming few = impact_timing(two, 31.5, 0.02);
  EXPECT_FALSE(few.timed);
  EXPECT_EQ(few.impacts, 2);
  EXPECT_EQ(few.resultant, 0.0);
  EXPECT_EQ(few.p_value, 1.0);
  // One impact spans nothing.
  EXPECT_FALSE(impact_timing(std::vector<double>{0.01}, 432.6, 0.02).timed);
  // The same two impacts against BPFI (span·f = 5.4) are timed, at a positive frequency
  // within f0 ± 1/span = 432.6 ± 80 Hz, where f·12.5 ms is whole (400 or 480 Hz) r = 1.
  const ImpactTiming bpfi = impact_timing(two, 432.6, 0.02);
  EXPECT_TRUE(bpfi.timed);
  EXPECT_GT(bpfi.frequency_hz, 432.6 - 80.0 - 1e-9);
  EXPECT_LT(bpfi.frequency_hz, 432.6 + 80.0 + 1e-9);
  EXPECT_GT(bpfi.resultant, 0.99);  // the scan steps 1/(20·span) = 4 Hz: r ≥ cos(π·2 Hz·span)
}

TEST(ImpactTiming, TheScanStaysWhereTheTimesCoverATurn) {
  // Nine envelope impacts of a healthy 6208 on another packing (rolling, 0.1 s) over 32.3 ms,
  // against FTF (31.44 Hz): the window 31.44 ± 1/span reaches 0.5 Hz, where their phases
  // cover a sixtieth of a turn and r = 0.999 (p 2e-5: a cage fault in a healthy bearing).
  // Above 1/span = 30.9 Hz they are spread: r 0.73, p ~0.02.
  const std::vector<double> t{0.03108, 0.03156, 0.03444, 0.03458, 0.03808,
                              0.04504, 0.06294, 0.06318, 0.06342};
  const double span = t.back() - t.front();
  const ImpactTiming ftf = impact_timing(t, 31.44, 0.02);
  EXPECT_TRUE(ftf.timed);
  EXPECT_GE(ftf.frequency_hz, 1.0 / span - 1e-9);
  EXPECT_LT(ftf.resultant, 0.8);
  EXPECT_GT(ftf.p_value, 1e-3);
}

TEST(ImpactTiming, AnEventThatCrossesSeveralTimesCountsOnce) {
  // The same nine envelope impacts: three events crossed the threshold two or three times
  // within 0.5 ms (0.24 ms apart at 63 ms), in one phase of any line below 1 kHz. Counted
  // nine times they time BPFO at p 4.9e-4, below the rule's 5e-4; as the five events they
  // are (one per half period of BPFI, 1.16 ms), p 0.012.
  const std::vector<double> t{0.03108, 0.03156, 0.03444, 0.03458, 0.03808,
                              0.04504, 0.06294, 0.06318, 0.06342};
  const std::vector<double> events = one_per_event(t, 0.5 / 432.55);
  EXPECT_EQ(events, (std::vector<double>{0.03108, 0.03444, 0.03808, 0.04504, 0.06294}));
  EXPECT_LT(impact_timing(t, 283.64, 0.02).p_value, 5e-4);
  EXPECT_GT(impact_timing(events, 283.64, 0.02).p_value, 5e-3);
  // A chain of crossings each within the dead time of the last is one event; none is lost
  // when they are apart.
  EXPECT_EQ(one_per_event(std::vector<double>{0.010, 0.0108, 0.0116, 0.0124}, 1e-3),
            std::vector<double>{0.010});
  EXPECT_EQ(one_per_event(std::vector<double>{0.01, 0.02, 0.03}, 1e-3),
            (std::vector<double>{0.01, 0.02, 0.03}));
}

TEST(ImpactTiming, PeriodicImpactsWithMissingBeatsLockAndRandomOnesHoldTheirProbability) {
  // Impacts on every third beat of 432.6 Hz (a spall through the load zone now and then):
  // all in phase, r = 1; Zar's p for N = 10 and R = N: exp(√(1 + 4N) − (1 + 2N)).
  std::vector<double> t;
  for (int k = 0; k < 10; ++k) t.push_back(0.003 + 3.0 * k / 432.6);
  const ImpactTiming locked = impact_timing(t, 0.99 * 432.6, 0.02);
  EXPECT_NEAR(locked.resultant, 1.0, 1e-3);
  EXPECT_NEAR(locked.frequency_hz, 432.6, 0.5);
  // p of the scan: Zar's p at one frequency, times Davies' factor for the scanned window.
  const double p_one = std::exp(std::sqrt(41.0) - 21.0);
  const double span = t.back() - t.front();
  const double scanned = 2.0 * std::max(0.02 * 0.99 * 432.6, 1.0 / span) * span;
  EXPECT_NEAR(locked.p_value,
              p_one * (1.0 + std::sqrt(pi / 3.0) * scanned * std::sqrt(-std::log(p_one))),
              0.05 * locked.p_value);
  // Uniform random times: a calibrated p is below 0.01 in about 1 % of the draws (within
  // half of it: Zar's p and Davies' bound are approximations for 10 impacts),
  // whatever the scan (without Davies' factor: 5.6 % at 0.1 s, 12 % at 0.3 s).
  std::mt19937 gen(5);
  for (double duration : {0.1, 0.3}) {
    std::uniform_real_distribution<double> u(0.0, duration);
    int below = 0;
    const int draws = 4000;
    for (int i = 0; i < draws; ++i) {
      std::vector<double> r(10);
      for (double& v : r) v = u(gen);
      std::sort(r.begin(), r.end());
      below += impact_timing(r, 432.6, 0.02).p_value < 0.01;
    }
    EXPECT_LE(double(below) / draws, 0.015) << duration << " s";
    EXPECT_GE(double(below) / draws, 0.003) << duration << " s";
  }
}

TEST(Baseline, HealthyAgainstAnotherHealthyRecordDetectsNothing) {
  // The square wave at BPFO stands in the plain rule; against a baseline of the same
  // bearing (another noise record) nothing rises and nothing strikes.
  for (unsigned seed : {21u, 22u, 23u}) {
    const std::vector<double> x = varying_compliance(5000, seed);
    const std::vector<double> base = varying_compliance(5000, seed + 100);
    const Diagnosis d = diagnose_against_baseline(x, base, rate, f6208());
    EXPECT_TRUE(d.against_baseline);
    EXPECT_TRUE(d.detected.empty()) << "seed " << seed << ": " << d.detected.front();
  }
}

TEST(Baseline, ContactLossesInTheLoadZoneAreBpfiNotTheVaryingComplianceBpfo) {
  // An inner-race spall meets a loaded ball only while the shaft carries it through the
  // load zone (half of each turn): 0.1 s, ~20 impacts at BPFI.
  const BearingFrequencies f = f6208();
  std::vector<double> x = varying_compliance(5000, 31);
  add_contact_losses(x, f.bpfi_hz, 15.0, 0.0011,
                     [&](double t) { return std::cos(2 * pi * f.shaft_hz * t) > 0.0; });
  const Diagnosis d = diagnose_against_baseline(x, varying_compliance(5000, 131), rate, f);
  EXPECT_EQ(d.detected, std::vector<std::string>{"BPFI"});
  EXPECT_EQ(d.faults, std::vector<std::string>{"inner_race"});
  const LineResult& bpfi = line(d, "BPFI");
  EXPECT_NEAR(bpfi.timing.frequency_hz, f.bpfi_hz, 0.02 * f.bpfi_hz);
  EXPECT_LT(bpfi.timing.p_value, 0.5 * d.settings.impact_alpha);
  // The impacts come in the half turn of the load zone: timed at the shaft frequency too.
  EXPECT_GT(impact_timing(d.impact_times_s, f.shaft_hz, 0.02).resultant, 0.5);
}

TEST(Baseline, ARotatingLoadIsTheShaftLineThatRoseOverTheBaseline) {
  // R modulated by ±10 % at the shaft frequency (a load turning with the shaft), R ∝ 1/(1 +
  // a·cos) giving the harmonic; its noise lifted with it beyond the baseline's range.
  const BearingFrequencies f = f6208();
  std::vector<double> x = varying_compliance(5000, 41);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] *= 1.0 / (1.0 + 0.1 * std::cos(2 * pi * f.shaft_hz * double(i) / rate));
  const Diagnosis d = diagnose_against_baseline(x, varying_compliance(5000, 141), rate, f);
  EXPECT_EQ(d.detected, std::vector<std::string>{"shaft"});
  EXPECT_GE(line(d, "shaft").rise_db, d.settings.rise_db);
  // The excursions of the noise the rotating load lifts beyond the baseline's range come
  // at the shaft's phase: timed at the shaft, they name no defect.
  EXPECT_GT(impact_timing(d.impact_times_s, f.shaft_hz, 0.02).resultant,
            line(d, "BPFO").timing.resultant);
}

TEST(Baseline, ARotatingLoadWithoutHarmonicsIsStillTheShaftLine) {
  // An unbalance of a tenth of the load modulates R by ±3.3 % nearly as a sine: Holm's
  // R ∝ Q^(−1/3) on the quasi-static ball loads of the 6208 puts 2x at 6 % of 1x, at the
  // floor of a 0.1 s run (docs/model.md §11.3). A pure sine here: no harmonic stands, the
  // line rose over the baseline, and that is the confirmation.
  const BearingFrequencies f = f6208();
  std::vector<double> x = varying_compliance(5000, 42);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] *= 1.0 + 0.033 * std::cos(2 * pi * f.shaft_hz * double(i) / rate);
  const Diagnosis d = diagnose_against_baseline(x, varying_compliance(5000, 142), rate, f);
  const LineResult& shaft = line(d, "shaft");
  for (const Peak& h : shaft.harmonics) EXPECT_LT(h.snr_db, d.settings.harmonic_threshold_db);
  EXPECT_GE(shaft.rise_db, d.settings.rise_db);
  EXPECT_EQ(d.detected, std::vector<std::string>{"shaft"});
  EXPECT_EQ(d.faults, std::vector<std::string>{"rotating_load"});
}

// The chatter of the balls at the load zone's edges, schematically: a lightly loaded ball
// flicking in and out of contact lifts R by `flick` on about half the samples, switching
// every two or three samples, and now and then (one sample in 500) by `spike`.
void add_edge_chatter(std::vector<double>& x, double flick, double spike, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  bool open = false;
  for (double& v : x) {
    if (u(gen) < 0.4) open = !open;
    if (open) v += flick;
    if (u(gen) < 0.002) v += spike;
  }
}

TEST(Baseline, ContactLossesUnderTheEdgeBallsChatterAreFoundOnTheAveragedSignal) {
  // A ball losing its contact over an outer-race spall at every pass (BPFO, in the phase of
  // fewer loaded balls) for 14 samples lifts R by 10 (≈ 15 %), less than the single-sample
  // chatter spikes of the healthy record (+6 flicks, +15 spikes): sample by sample few stand
  // beyond the baseline's extreme, averaged over 0.1 ms (5 samples) the losses do, and only
  // they.
  const BearingFrequencies f = f6208();
  auto healthy = [&](unsigned seed) {
    std::vector<double> x = varying_compliance(5000, seed);
    add_edge_chatter(x, 6.0, 15.0, seed + 1000);
    return x;
  };
  std::vector<double> x = healthy(51);
  const double duration = double(x.size()) / rate;
  for (double t0 = 0.7 / f.bpfo_hz; t0 < duration; t0 += 1.0 / f.bpfo_hz) {
    const auto first = std::size_t(t0 * rate);
    for (std::size_t i = first; i < std::min(x.size(), first + 14); ++i) x[i] += 10.0;
  }
  const std::vector<double> base = healthy(151);
  DiagnosisSettings sample_by_sample;
  sample_by_sample.impact_window_s = 0.0;
  const Diagnosis raw = diagnose_against_baseline(x, base, rate, f, sample_by_sample);
  EXPECT_EQ(raw.impact_window, 1u);
  EXPECT_LT(raw.impact_times_s.size(), std::size_t(raw.settings.min_impacts));
  EXPECT_TRUE(std::find(raw.detected.begin(), raw.detected.end(), "BPFO") == raw.detected.end());
  const Diagnosis d = diagnose_against_baseline(x, base, rate, f);
  EXPECT_EQ(d.impact_window, 5u);
  EXPECT_EQ(d.detected, std::vector<std::string>{"BPFO"})
      << d.impact_times_s.size() << " impacts beyond " << d.impact_threshold << "; raw "
      << raw.impact_times_s.size() << " beyond " << raw.impact_threshold;
  EXPECT_NEAR(line(d, "BPFO").timing.frequency_hz, f.bpfo_hz, 0.02 * f.bpfo_hz);
  // The healthy record against another: nothing, averaged or not.
  for (const DiagnosisSettings& s : {sample_by_sample, DiagnosisSettings{}}) {
    const Diagnosis h = diagnose_against_baseline(healthy(52), base, rate, f, s);
    EXPECT_TRUE(h.detected.empty()) << h.detected.front();
  }
}

TEST(MovingAverage, MeansOfConsecutiveSamplesAndAnOpenSampleOpensItsWindows) {
  const std::vector<double> x = {1, 2, 3, std::numeric_limits<double>::infinity(), 5, 6, 7};
  const std::vector<double> m = moving_average(x, 3);
  ASSERT_EQ(m.size(), 5u);
  EXPECT_DOUBLE_EQ(m[0], 2.0);
  for (int i : {1, 2, 3}) EXPECT_TRUE(std::isinf(m[i])) << i;
  EXPECT_DOUBLE_EQ(m[4], 6.0);
  EXPECT_EQ(moving_average(x, 1).size(), x.size());
}

// Impacts ringing a resonance at f_res (decay ~0.2 ms) at random times, `count` per second.
void add_random_rings(std::vector<double>& x, double f_res, double amplitude, double count,
                      unsigned seed) {
  std::mt19937 gen(seed);
  const double duration = double(x.size()) / rate;
  std::uniform_real_distribution<double> u(0.0, duration);
  for (int k = 0; k < int(count * duration); ++k) {
    const double t0 = u(gen);
    for (auto i = std::size_t(std::ceil(t0 * rate)); i < x.size(); ++i) {
      const double tau = double(i) / rate - t0;
      if (tau > 2e-3) break;
      x[i] += amplitude * std::exp(-5000.0 * tau) * std::sin(2 * pi * f_res * tau);
    }
  }
}

TEST(Kurtogram, AgainstABaselineItIsTheBandTheFaultAddsImpulsesIn) {
  // Both records ring at 20 kHz now and then (the healthy machine's own impulses); the run
  // also rings at 9 kHz at BPFO (add_impacts). Alone, the run's most impulsive band is the
  // 20 kHz one (rarer impulses, higher kurtosis); against the baseline, the 9 kHz one.
  auto healthy = [](unsigned seed) {
    std::vector<double> x = noise(10000, 0.05, seed);
    add_random_rings(x, 20000.0, 1.0, 30.0, seed + 7);
    return x;
  };
  std::vector<double> x = healthy(61);
  add_impacts(x, 283.6, 0.5, [](double) { return 1.0; });
  const Band alone = most_impulsive_band(x, rate, 2000.0, 3);
  EXPECT_GE(alone.high_hz, 20000.0);
  EXPECT_LE(alone.low_hz, 20000.0);
  const Band against = most_impulsive_band_against(x, healthy(62), rate, 2000.0, 3);
  EXPECT_LE(against.low_hz, 9000.0);
  EXPECT_GE(against.high_hz, 9000.0);
  EXPECT_LT(against.high_hz, 20000.0);
  EXPECT_GT(against.kurtosis, against.baseline_kurtosis);
}

}  // namespace
}  // namespace bearingsim::diagnosis
