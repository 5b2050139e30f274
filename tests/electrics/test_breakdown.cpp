// Films that break down: a contact's capacitance charged through a resistor by a ramp,
// against the closed form of the RC charging and the energy the capacitor holds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "electrics/backend.hpp"

namespace bearingsim::electrics {
namespace {

struct RampedContact {
  double slope = 1e6;    // [V/s] the ramp's rate
  double R = 10e3;       // [Ω] the series resistor
  double C = 100e-12;    // [F] the film (a ball's contact)
  double threshold = 5;  // [V]
  BreakdownGap gap() const {
    BreakdownGap g;
    g.capacitor = "Cfilm";
    g.threshold_voltage = threshold;
    g.arc_voltage = 0.0;
    g.arc_resistance = 1.0;       // τ_arc = 100 ps: the film empties at once
    g.extinction_current = 5e-3;  // above what the ramp feeds through R (≤ 1 mA)
    return g;
  }
  Network network(double stop) const {
    Network net;
    const auto v = net.add_voltage_source("V1", "in", "0", 0.0);
    net.set_waveform(v, Waveform::pwl({0.0, stop}, {0.0, slope * stop}));
    net.add_resistor("R1", "in", "film", R);
    net.add_capacitor("Cfilm", "film", "0", C, "a ball's film");
    return net;
  }
  // v_C(t) = k·(t − τ(1 − e^(−t/τ))) from rest; the breakdown is where it reaches the
  // threshold (solved by bisection: v_C rises monotonically).
  double breakdown_time() const {
    const double tau = R * C;
    auto v = [&](double t) { return slope * (t - tau * (1.0 - std::exp(-t / tau))); };
    double lo = 0.0, hi = 1.0;
    while (v(hi) < threshold) hi *= 2.0;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (v(mid) < threshold ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
};

}  // namespace

TEST(Breakdown, RampedFilmBreaksDownWhereTheRcChargingReachesTheThreshold) {
  const RampedContact contact;
  const double stop = 8e-6;
  TransientOptions options{.stop_time = stop, .step = 1e-8};
  options.gaps = {contact.gap()};
  const TransientSolution s =
      make_backend("native")->solve_transient(contact.network(stop), options);
  ASSERT_GE(s.discharges.size(), 1u);
  const Discharge& first = s.discharges.front();
  const double expected_t = contact.breakdown_time();  // 6.0 µs
  EXPECT_NEAR(first.start, expected_t, 1e-3 * expected_t);
  EXPECT_NEAR(first.voltage, contact.threshold, 1e-6 * contact.threshold);
  // The film empties from the threshold to the extinction voltage: the charge C·ΔV and the
  // energy ½·C·(V_th² − V_ext²) it held go through the arc.
  const double v_ext = contact.gap().extinction_voltage();
  const double charge = contact.C * (contact.threshold - v_ext);
  const double energy = 0.5 * contact.C * (contact.threshold * contact.threshold - v_ext * v_ext);
  EXPECT_NEAR(first.charge, charge, 0.01 * charge);
  EXPECT_NEAR(first.energy, energy, 0.01 * energy);
  // The arc starts at (V_th − V_arc)/R_arc and goes out below I_ext within nanoseconds.
  EXPECT_NEAR(first.peak_current, contact.threshold / 1.0, 0.01 * contact.threshold);
  EXPECT_LT(first.end - first.start, 5e-9);
  EXPECT_GT(first.end, first.start);
}

TEST(Breakdown, TheFilmRecoversAndBreaksDownAgainUnderTheRamp) {
  // After the arc goes out the film holds again and charges anew: further discharges follow,
  // each at the threshold, spaced by the time the RC takes to climb back (shorter than the
  // first charge: the ramp is higher then).
  const RampedContact contact;
  const double stop = 20e-6;
  TransientOptions options{.stop_time = stop, .step = 1e-8};
  options.gaps = {contact.gap()};
  const TransientSolution s =
      make_backend("native")->solve_transient(contact.network(stop), options);
  ASSERT_GE(s.discharges.size(), 3u);
  for (std::size_t k = 1; k < s.discharges.size(); ++k) {
    EXPECT_NEAR(s.discharges[k].voltage, contact.threshold, 1e-6 * contact.threshold);
    EXPECT_GT(s.discharges[k].start, s.discharges[k - 1].end);
  }
  const double first_gap = s.discharges[1].start - s.discharges[0].start;
  const double second_gap = s.discharges[2].start - s.discharges[1].start;
  EXPECT_LT(second_gap, first_gap);
  // Between discharges the film's voltage never passes the threshold.
  const NodeId film = 2;
  for (std::size_t k = 0; k < s.time.size(); ++k)
    EXPECT_LE(std::abs(s.voltage(k, film)), contact.threshold * (1.0 + 1e-6));
}

TEST(Breakdown, GapsThatCannotWorkAreRefused) {
  const RampedContact contact;
  TransientOptions options{.stop_time = 1e-6, .step = 1e-8};
  BreakdownGap bad = contact.gap();
  bad.extinction_current = 10.0;  // V_ext = 10 V above the 5 V threshold
  options.gaps = {bad};
  EXPECT_THROW(make_backend("native")->solve_transient(contact.network(1e-6), options),
               std::invalid_argument);
  bad = contact.gap();
  bad.capacitor = "R1";  // not a capacitor
  options.gaps = {bad};
  EXPECT_THROW(make_backend("native")->solve_transient(contact.network(1e-6), options),
               std::invalid_argument);
}

// A film handed on by an earlier transient (docs/model.md §14.5): C = 1 nF at v0 = 6 V,
// below its 8 V threshold, with an arc of V_arc = 0.5 V and R_arc = 1 kΩ going out below
// I_ext = 1 mA. Burning on from t = 0, v − V_arc = (v0 − V_arc)·e^(−t/τ), τ = R_arc·C = 1 µs,
// until v = V_ext = V_arc + R_arc·I_ext: at t_ext = τ·ln((v0 − V_arc)/(V_ext − V_arc)),
// having passed C·(v0 − V_ext) and taken ½C(v0² − V_ext²) out of the film (∫v·i dt, the arc
// voltage's share included); open, the film holds v0. Cut at 1 µs, the transient hands the
// arc on still burning, and the next one, from v(1 µs), ends it at t_ext − 1 µs.
namespace {
struct HandedOnFilm {
  double C = 1e-9, v0 = 6.0, threshold = 8.0, arc = 0.5, R_arc = 1e3, I_ext = 1e-3;
  double tau() const { return R_arc * C; }
  double extinction() const { return arc + R_arc * I_ext; }
  double t_ext() const { return tau() * std::log((v0 - arc) / (extinction() - arc)); }
  Network network() const {
    Network net;
    net.add_capacitor("Cfilm", "film", "0", C, "a film");
    net.add_resistor("Rleak", "film", "0", 1e12);  // τ = 1000 s: nothing in microseconds
    return net;
  }
  TransientOptions options(double stop, double v_start, int burning) const {
    TransientOptions o{.stop_time = stop, .step = 1e-8};
    BreakdownGap g;
    g.capacitor = "Cfilm";
    g.threshold_voltage = threshold;
    g.arc_voltage = arc;
    g.arc_resistance = R_arc;
    g.extinction_current = I_ext;
    g.burning_at_start = burning;
    o.gaps = {g};
    o.initial_voltages = {0.0, v_start};  // ground, film
    return o;
  }
};
}  // namespace

TEST(Breakdown, AnArcHandedOnBurnsOnUntilItsCurrentFallsBelowExtinction) {
  const HandedOnFilm f;
  const Network net = f.network();
  for (const std::string backend : {"native", "ngspice"}) {
    SCOPED_TRACE(backend);
    const double tol = backend == "native" ? 1e-9 : f.options(1, 0, 0).step;
    // Open: the film holds its charge below the threshold.
    const TransientSolution held =
        make_backend(backend)->solve_transient(net, f.options(4e-6, f.v0, 0));
    EXPECT_TRUE(held.discharges.empty());
    EXPECT_NEAR(held.node_voltages.back()[1], f.v0, 1e-5 * f.v0);
    // Burning on from t = 0.
    const TransientSolution on =
        make_backend(backend)->solve_transient(net, f.options(4e-6, f.v0, 1));
    ASSERT_EQ(on.discharges.size(), 1u);
    const Discharge& d = on.discharges[0];
    EXPECT_TRUE(d.continued);
    EXPECT_EQ(d.start, 0.0);
    EXPECT_NEAR(d.end, f.t_ext(), tol);
    EXPECT_NEAR(d.charge, f.C * (f.v0 - f.extinction()), 0.01 * f.C * (f.v0 - f.extinction()));
    const double energy = 0.5 * f.C * (f.v0 * f.v0 - f.extinction() * f.extinction());
    EXPECT_NEAR(d.energy, energy, 0.01 * energy);
    EXPECT_NEAR(on.node_voltages.back()[1], f.extinction(), 1e-3 * f.extinction());
    ASSERT_EQ(on.gap_end.size(), 1u);
    EXPECT_EQ(on.gap_end[0].burning, 0);
    // Cut at 1 µs while it burns, then handed on.
    const double cut = 1e-6;
    const TransientSolution first =
        make_backend(backend)->solve_transient(net, f.options(cut, f.v0, 1));
    ASSERT_EQ(first.gap_end.size(), 1u);
    EXPECT_EQ(first.gap_end[0].burning, 1);
    ASSERT_EQ(first.discharges.size(), 1u);
    EXPECT_EQ(first.discharges[0].end, cut);
    const double v_cut = first.node_voltages.back()[1];
    EXPECT_NEAR(v_cut, f.arc + (f.v0 - f.arc) * std::exp(-cut / f.tau()), 1e-4 * v_cut);
    const TransientSolution second =
        make_backend(backend)->solve_transient(net, f.options(3e-6, v_cut, 1));
    ASSERT_EQ(second.discharges.size(), 1u);
    EXPECT_TRUE(second.discharges[0].continued);
    EXPECT_NEAR(second.discharges[0].end, f.t_ext() - cut, tol);
    EXPECT_NEAR(first.discharges[0].charge + second.discharges[0].charge,
                f.C * (f.v0 - f.extinction()), 0.01 * f.C * (f.v0 - f.extinction()));
    std::printf("%s: handed-on arc out at %.6g s (closed form %.6g s)\n", backend.c_str(), d.end,
                f.t_ext());
  }
}

// A film handed on while recovering is held whatever its voltage until then: at 10 V above
// its 8 V threshold it breaks down exactly when the hold ends, at 10 V, and its own recovery
// after the arc is handed on to the next transient as held_until = end + t_rec. ngspice
// (the hold a PWL step that ends on a breakpoint, the recovery XSPICE's delayed buffer):
// the same times within one report step.
TEST(Breakdown, AFilmHandedOnRecoveringIsHeldUntilItsRecoveryEnds) {
  const HandedOnFilm f;
  const Network net = f.network();
  for (const std::string backend : {"native", "ngspice", "ngspice-batch"}) {
    SCOPED_TRACE(backend);
    const double tol = backend == "native" ? 1e-12 : f.options(1, 0, 0).step;
    const double arc = f.tau() * std::log((10.0 - f.arc) / (f.extinction() - f.arc));
    TransientOptions o = f.options(6e-6, 10.0, 0);
    o.gaps[0].held_until = 2e-6;
    o.gaps[0].recovery_time = 5e-6;
    const TransientSolution s = make_backend(backend)->solve_transient(net, o);
    ASSERT_EQ(s.discharges.size(), 1u);
    const Discharge& d = s.discharges[0];
    EXPECT_FALSE(d.continued);
    EXPECT_NEAR(d.start, 2e-6, tol);
    EXPECT_NEAR(d.voltage, 10.0, backend == "native" ? 1e-6 : 1e-3);
    EXPECT_NEAR(d.end - d.start, arc, backend == "native" ? 1e-9 : tol);
    ASSERT_EQ(s.gap_end.size(), 1u);
    EXPECT_EQ(s.gap_end[0].burning, 0);
    EXPECT_NEAR(s.gap_end[0].held_until, 2e-6 + arc + 5e-6, tol);
    // Held on without a recovery of its own: struck at 2 µs all the same, and free at the end.
    o.gaps[0].recovery_time = 0.0;
    const TransientSolution free = make_backend(backend)->solve_transient(net, o);
    ASSERT_EQ(free.discharges.size(), 1u);
    EXPECT_NEAR(free.discharges[0].start, 2e-6, tol);
    EXPECT_EQ(free.gap_end[0].held_until, 0.0);
    std::printf("%s: held film struck at %.6g s (hold ends at 2e-06 s), held on until %.6g s\n",
                backend.c_str(), d.start, s.gap_end[0].held_until);
  }
}

// An open film handed on above its threshold (a window's films thinner than the last one's
// that left the charge): it breaks down at t = 0, a new discharge, whose arc goes out at
// τ·ln((v0 − V_arc)/(V_ext − V_arc)) having passed C·(v0 − V_ext) and taken
// ½C(v0² − V_ext²). (Its root function v − V_th starts positive and never crossed zero: the
// native transient held 12 V on an 8 V film to the end.)
TEST(Breakdown, AnOpenFilmAboveItsThresholdAtTheStartBreaksDownAtOnce) {
  const HandedOnFilm f;
  const Network net = f.network();
  const double v0 = 12.0;
  const double t_ext = f.tau() * std::log((v0 - f.arc) / (f.extinction() - f.arc));
  const double charge = f.C * (v0 - f.extinction());
  const double energy = 0.5 * f.C * (v0 * v0 - f.extinction() * f.extinction());
  for (const std::string backend : {"native", "ngspice", "ngspice-batch"}) {
    SCOPED_TRACE(backend);
    const double tol = backend == "native" ? 1e-9 : f.options(1, 0, 0).step;
    for (const double v : {v0, -v0}) {
      const TransientSolution s =
          make_backend(backend)->solve_transient(net, f.options(4e-6, v, 0));
      ASSERT_EQ(s.discharges.size(), 1u) << v;
      const Discharge& d = s.discharges[0];
      EXPECT_FALSE(d.continued);
      EXPECT_EQ(d.start, 0.0);
      EXPECT_NEAR(d.voltage, v0, 1e-6 * v0);
      EXPECT_NEAR(d.end, t_ext, tol);
      EXPECT_NEAR(d.charge, charge, 0.01 * charge);
      EXPECT_NEAR(d.energy, energy, 0.01 * energy);
      EXPECT_NEAR(std::abs(s.node_voltages.back()[1]), f.extinction(), 1e-3 * f.extinction());
    }
    // At its threshold exactly it breaks down too (native: ngspice's switch compares its
    // VT + VH, the threshold to rounding); just below, it holds.
    if (backend == "native") {
      EXPECT_EQ(make_backend(backend)
                    ->solve_transient(net, f.options(4e-6, f.threshold, 0))
                    .discharges.size(),
                1u);
    }
    EXPECT_TRUE(make_backend(backend)
                    ->solve_transient(net, f.options(4e-6, 0.999 * f.threshold, 0))
                    .discharges.empty());
  }
}

}  // namespace bearingsim::electrics

namespace bearingsim::electrics {

// The same circuit in ngspice, the gap as two voltage-controlled switches with hysteresis:
// the discharges come at the same times, within one report step, and the film's voltage is
// the same at every report time. ngspice's own time points resolve each arc: its charge is
// the native arc's within 1 %, its energy within 2 % (the trapezoid of v·i, which decays as
// e^(−2t/τ) over a 100 ps arc, over-reads on ngspice's few points inside it: 1.3 % here).
TEST(Breakdown, NgspiceSwitchesAgreeWithTheNativeArcOnTheEventTimes) {
  const RampedContact contact;
  const double stop = 20e-6, step = 1e-8;
  TransientOptions options{.stop_time = stop, .step = step};
  options.gaps = {contact.gap()};
  const Network net = contact.network(stop);
  const TransientSolution native = make_backend("native")->solve_transient(net, options);
  for (const char* backend : {"ngspice", "ngspice-batch"}) {
    const TransientSolution spice = make_backend(backend)->solve_transient(net, options);
    ASSERT_EQ(spice.discharges.size(), native.discharges.size()) << backend;
    double worst_start = 0.0, worst_charge = 0.0, worst_energy = 0.0;
    for (std::size_t k = 0; k < native.discharges.size(); ++k) {
      const Discharge &n = native.discharges[k], &p = spice.discharges[k];
      EXPECT_NEAR(p.start, n.start, step) << backend << k;
      EXPECT_LE(p.end - p.start, step) << backend << k;
      EXPECT_NEAR(p.voltage, n.voltage, 0.01 * n.voltage) << backend << k;
      worst_start = std::max(worst_start, std::abs(p.start - n.start));
      worst_charge = std::max(worst_charge, std::abs(p.charge / n.charge - 1.0));
      worst_energy = std::max(worst_energy, std::abs(p.energy / n.energy - 1.0));
    }
    EXPECT_LT(worst_charge, 0.01) << backend;
    EXPECT_LT(worst_energy, 0.02) << backend;
    std::printf("%s: %zu discharges, start within %.3g s, charge within %.3g, energy within %.3g\n",
                backend, native.discharges.size(), worst_start, worst_charge, worst_energy);
    // (A report time inside a sub-nanosecond arc reads the film half emptied: each solver
    // has its own instant there, so those few are left out.)
    double worst = 0.0;
    for (std::size_t i = 0; i < native.time.size(); ++i) {
      bool in_arc = false;
      for (const Discharge& d : native.discharges)
        in_arc |= native.time[i] >= d.start && native.time[i] <= d.end;
      if (!in_arc) worst = std::max(worst, std::abs(spice.voltage(i, 2) - native.voltage(i, 2)));
    }
    EXPECT_LT(worst, 1e-3 * contact.threshold) << backend;
  }
}

}  // namespace bearingsim::electrics

namespace bearingsim::electrics {

// ngspice in-process keeps one simulator: a transient without gaps (interpolated onto the
// report times) before one with gaps must leave the second's discharges as they are alone.
TEST(Breakdown, NgspiceInProcessForgetsTheTransientBefore) {
  const RampedContact contact;
  const double stop = 20e-6, step = 1e-8;
  TransientOptions options{.stop_time = stop, .step = step};
  options.gaps = {contact.gap()};
  const Network net = contact.network(stop);
  auto spice = make_backend("ngspice");
  const TransientSolution alone = spice->solve_transient(net, options);
  TransientOptions linear = options;
  linear.gaps.clear();
  spice->solve_transient(net, linear);
  const TransientSolution after = spice->solve_transient(net, options);
  ASSERT_EQ(after.discharges.size(), alone.discharges.size());
  for (std::size_t k = 0; k < alone.discharges.size(); ++k)
    EXPECT_EQ(after.discharges[k].start, alone.discharges[k].start) << k;
}

}  // namespace bearingsim::electrics

namespace bearingsim::electrics {

// A recovery time longer than the film takes to climb back to its threshold: every discharge
// after the first starts exactly when the last one's recovery ends (the film is above its
// threshold by then), t_k = end_(k−1) + t_rec. One shorter than the climb changes nothing.
TEST(Breakdown, AFilmThatRecoversSlowlyBreaksDownWhenItsRecoveryEnds) {
  const RampedContact contact;
  const double stop = 20e-6;
  TransientOptions options{.stop_time = stop, .step = 1e-8};
  options.gaps = {contact.gap()};
  const TransientSolution instant =
      make_backend("native")->solve_transient(contact.network(stop), options);
  ASSERT_GE(instant.discharges.size(), 3u);
  // The times the film takes to climb back (they shorten as the ramp rises).
  double longest = 0.0, shortest = stop;
  for (std::size_t k = 1; k < instant.discharges.size(); ++k) {
    const double climb = instant.discharges[k].start - instant.discharges[k - 1].end;
    longest = std::max(longest, climb);
    shortest = std::min(shortest, climb);
  }
  const double climb = longest;
  options.gaps[0].recovery_time = 2.0 * climb;
  const TransientSolution slow =
      make_backend("native")->solve_transient(contact.network(stop), options);
  ASSERT_GE(slow.discharges.size(), 2u);
  EXPECT_NEAR(slow.discharges[0].start, instant.discharges[0].start, 1e-12);
  for (std::size_t k = 1; k < slow.discharges.size(); ++k) {
    EXPECT_NEAR(slow.discharges[k].start, slow.discharges[k - 1].end + 2.0 * climb, 1e-12) << k;
    EXPECT_GT(slow.discharges[k].voltage, contact.threshold) << k;  // held above it
  }
  EXPECT_LT(slow.discharges.size(), instant.discharges.size());
  options.gaps[0].recovery_time = 0.5 * shortest;
  const TransientSolution quick =
      make_backend("native")->solve_transient(contact.network(stop), options);
  ASSERT_EQ(quick.discharges.size(), instant.discharges.size());
  for (std::size_t k = 0; k < quick.discharges.size(); ++k)
    EXPECT_NEAR(quick.discharges[k].start, instant.discharges[k].start, 1e-10) << k;
  // ngspice, the recovery in XSPICE's digital parts (a buffer falling t_rec after the arc):
  // the same discharges, each within one report step of the native one, and each recovery
  // ending t_rec after its own arc went out within one step.
  options.gaps[0].recovery_time = 2.0 * climb;
  for (const char* backend : {"ngspice", "ngspice-batch"}) {
    const TransientSolution spice =
        make_backend(backend)->solve_transient(contact.network(stop), options);
    ASSERT_EQ(spice.discharges.size(), slow.discharges.size()) << backend;
    double worst = 0.0;
    for (std::size_t k = 0; k < slow.discharges.size(); ++k) {
      EXPECT_NEAR(spice.discharges[k].start, slow.discharges[k].start, options.step)
          << backend << k;
      worst = std::max(worst, std::abs(spice.discharges[k].start - slow.discharges[k].start));
      if (k > 0) {
        EXPECT_NEAR(spice.discharges[k].start, spice.discharges[k - 1].end + 2.0 * climb,
                    options.step)
            << backend << k;
      }
    }
    std::printf("%s: %zu discharges with a recovery of %.3g s, starts within %.3g s of native\n",
                backend, spice.discharges.size(), 2.0 * climb, worst);
  }
}

}  // namespace bearingsim::electrics
