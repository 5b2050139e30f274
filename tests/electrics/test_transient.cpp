// Transient analyses: the native backend's IDA integration against closed-form RC responses,
// and against ngspice's `tran` (in-process and batch) on the same networks, capacitors and
// all.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "electrics/backend.hpp"
#include "electrics/native/ida_solver.hpp"
#include "electrics/netlist.hpp"
#include "test_support.hpp"

namespace bearingsim::electrics {
namespace {

constexpr double pi = std::numbers::pi;

// v(t) = sin(2πft) driving R in series with C (to ground). τ = RC, ω = 2πf.
Network series_rc(double R, double C, const Waveform& drive) {
  Network net;
  const NodeId in = net.add_node("in"), cap = net.add_node("cap");
  const auto source = net.add_voltage_source("V1", in, kGround, 0.0);
  net.set_waveform(source, drive);
  net.add_resistor("R1", in, cap, R);
  net.add_capacitor("C1", cap, kGround, C);
  return net;
}

double worst_over_scale(const TransientSolution& a, const TransientSolution& b) {
  double scale = 0.0, worst = 0.0;
  for (const auto& row : a.node_voltages)
    for (double v : row) scale = std::max(scale, std::abs(v));
  for (std::size_t k = 0; k < a.time.size(); ++k)
    for (std::size_t n = 0; n < a.node_voltages[k].size(); ++n)
      worst = std::max(worst, std::abs(a.node_voltages[k][n] - b.node_voltages[k][n]));
  return worst / scale;
}

}  // namespace

// The capacitor's voltage under v = A·sin(ωt) from rest:
// v_c = A/(1 + (ωτ)²)·(sin ωt − ωτ·cos ωt + ωτ·e^(−t/τ)).
TEST(Transient, NativeRcUnderASineMatchesTheClosedForm) {
  const double R = 1e3, C = 1e-6, tau = R * C, f = 400.0, w = 2 * pi * f;
  const Network net = series_rc(R, C, Waveform::sine(0.0, 1.0, f));
  auto native = make_backend("native");
  const TransientSolution s = native->solve_transient(net, {.stop_time = 5e-3, .step = 1e-5});
  ASSERT_EQ(s.time.size(), 501u);
  double worst = 0.0;
  for (std::size_t k = 0; k < s.time.size(); ++k) {
    const double t = s.time[k];
    const double exact =
        1.0 / (1 + w * w * tau * tau) *
        (std::sin(w * t) - w * tau * std::cos(w * t) + w * tau * std::exp(-t / tau));
    worst = std::max(worst, std::abs(s.voltage(k, net.node("cap")) - exact));
    EXPECT_NEAR(s.voltage(k, net.node("in")), std::sin(w * t),
                1e-8);  // the source fixes it, to the Newton iteration's rtol
  }
  EXPECT_LT(worst, 1e-6);  // of a 0.37 V amplitude; IDA at rtol 1e-8
}

// A step (a 10 µs ramp to 1 V): v_c = 1 − (τ/t_r)·(e^(t_r/τ) − 1)·e^(−t/τ) after the ramp.
TEST(Transient, NativeRcStepResponseMatchesTheClosedForm) {
  const double R = 1e3, C = 1e-6, tau = R * C, rise = 1e-5;
  const Network net = series_rc(R, C, Waveform::pulse(0.0, 1.0, 0.0, rise, rise, 1.0));
  auto native = make_backend("native");
  const TransientSolution s = native->solve_transient(net, {.stop_time = 5e-3, .step = 5e-5});
  double worst = 0.0;
  for (std::size_t k = 1; k < s.time.size(); ++k) {
    const double t = s.time[k];
    const double exact = 1 - tau / rise * std::expm1(rise / tau) * std::exp(-t / tau);
    worst = std::max(worst, std::abs(s.voltage(k, net.node("cap")) - exact));
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(s.voltage(s.time.size() - 1, net.node("cap")), 1 - std::exp(-5.0), 1e-3);
  // ngspice's PULSE, on the same grid.
  const TransientSolution spice =
      make_backend("ngspice")->solve_transient(net, {.stop_time = 5e-3, .step = 5e-5});
  EXPECT_LT(worst_over_scale(s, spice), 1e-5);
  EXPECT_NE(write_netlist(net).find("pulse(0 1 0 1e-05 1e-05 1)"), std::string::npos);
}

TEST(Transient, SourcesMustStartAtZero) {
  Network net = series_rc(1e3, 1e-6, Waveform::sine(0.5, 1.0, 100.0));
  for (const char* backend : {"native", "ngspice"})
    EXPECT_THROW(make_backend(backend)->solve_transient(net, {.stop_time = 1e-3, .step = 1e-5}),
                 std::invalid_argument)
        << backend;
}

// A measurement bridge on a lubricated bearing-like network: a 1 V, 10 kHz sine through a
// 1 MΩ bridge resistor into two balls, each two film contacts (R ∥ C) in series.
// Native IDA against ngspice tran, both at reltol 1e-8: agreement within their tolerances
// (ngspice's is its linear interpolation onto the report times, 1e-7 here).
TEST(Transient, NativeAndNgspiceTranAgreeOnABridgedBearing) {
  Network net;
  const NodeId drive = net.add_node("drive"), inner = net.add_node("inner_ring");
  const auto v = net.add_voltage_source("Vbridge", drive, kGround, 0.0);
  net.set_waveform(v, Waveform::sine(0.0, 1.0, 1e4));
  net.add_resistor("Rbridge", drive, inner, 1e6);
  for (int k = 0; k < 2; ++k) {
    const NodeId ball = net.add_node(testing::numbered("ball", k));
    net.add_resistor(testing::numbered("Rin", k), inner, ball, 3e9 * (k + 1));
    net.add_capacitor(testing::numbered("Cin", k), inner, ball, 40e-12 / (k + 1));
    net.add_resistor(testing::numbered("Rout", k), ball, kGround, 2e9);
    net.add_capacitor(testing::numbered("Cout", k), ball, kGround, 55e-12);
  }
  const TransientOptions options{.stop_time = 3e-4, .step = 1e-6};
  const TransientSolution native = make_backend("native")->solve_transient(net, options);
  const TransientSolution shared = make_backend("ngspice")->solve_transient(net, options);
  const TransientSolution batch = make_backend("ngspice-batch")->solve_transient(net, options);
  ASSERT_EQ(shared.time.size(), native.time.size());
  ASSERT_EQ(batch.time.size(), native.time.size());
  const double a = worst_over_scale(native, shared), b = worst_over_scale(native, batch);
  std::printf("native vs ngspice tran: %.3g, vs ngspice -b: %.3g (of the largest voltage)\n", a, b);
  EXPECT_LT(a, 1e-6);
  EXPECT_LT(b, 1e-6);
}

// Random RC networks (test_support), their sources turned into sines from zero.
TEST(Transient, NativeAndNgspiceTranAgreeOnRandomRcNetworks) {
  for (unsigned seed : {3u, 11u}) {
    Network net = testing::random_network(seed, 8, 6, true);
    for (std::size_t k = 0; k < net.element_count(); ++k) {
      const ElementKind kind = net.element(k).kind;
      if (kind == ElementKind::voltage_source || kind == ElementKind::current_source) {
        net.set_value(k, 0.0);
        net.set_waveform(k, Waveform::sine(0.0, 1.0 + double(k % 3), 2e3 * double(1 + k % 4)));
      }
    }
    const TransientOptions options{.stop_time = 2e-3, .step = 1e-5};
    const TransientSolution native = make_backend("native")->solve_transient(net, options);
    const TransientSolution shared = make_backend("ngspice")->solve_transient(net, options);
    const double d = worst_over_scale(native, shared);
    std::printf("seed %u: native vs ngspice tran %.3g\n", seed, d);
    // Time constants from 1e-10 to 1e-5 s: ngspice's linear interpolation onto the report
    // times (its steps of at most step/50) is what limits the agreement.
    EXPECT_LT(d, 5e-5) << seed;
  }
}

TEST(Transient, NetlistCarriesWaveformsAndCapacitors) {
  const Network net = series_rc(1e3, 1e-6, Waveform::sine(0.0, 1.0, 400.0));
  const std::string text = write_netlist(net);
  EXPECT_NE(text.find("c1 cap 0 1e-06"), std::string::npos) << text;
  EXPECT_NE(text.find("sin(0 1 400 0 0)"), std::string::npos) << text;
}

}  // namespace bearingsim::electrics

namespace {

// The ramp source V(t) = k·t on node 1, R from 1 to 2, C from 2 to ground; unknowns
// (v1, v2, i) with i the source's current into node 1.
bearingsim::electrics::LinearDae ramped_rc(double R, double C, double k) {
  bearingsim::electrics::LinearDae dae;
  dae.size = 3;
  dae.capacitance = {0, 0, 0, 0, C, 0, 0, 0, 0};
  dae.conductance = {1 / R, -1 / R, 1, -1 / R, 1 / R, 0, 1, 0, 0};
  dae.source = [k](double time, std::span<double> b) {
    b[0] = 0.0;
    b[1] = 0.0;
    b[2] = k * time;
  };
  return dae;
}

}  // namespace

// The direct consistent start (where IDACalcIC's Newton iteration does not converge): a
// ramp source V(t) = k·t on node 1, R from 1 to 2, C from 2 to ground, unknowns (v1, v2, i)
// with i the source's current into node 1. With v2 = v0 held at t, the consistent values are
// v1 = k·t, i = −(k·t − v0)/R and v2' = (k·t − v0)/(R·C) (Ohm's law and the capacitor's).
TEST(Transient, ConsistentValuesOfARampedRcByOneDirectSolve) {
  const double R = 1e3, C = 1e-9, k = 1e6, t = 2e-6, v0 = 0.5;
  bearingsim::electrics::LinearDae dae = ramped_rc(R, C, k);
  std::vector<double> x = {0.0, v0, 0.0}, slope = {k, 0.0, 0.0};
  ASSERT_TRUE(bearingsim::electrics::consistent_values(dae, t, {false, true, false}, x, slope));
  EXPECT_NEAR(x[0], k * t, 1e-12);
  EXPECT_NEAR(x[1], v0, 0.0);  // held
  EXPECT_NEAR(x[2], -(k * t - v0) / R, 1e-15);
  EXPECT_NEAR(slope[1], (k * t - v0) / (R * C), 1e-12 * (k * t - v0) / (R * C));
  EXPECT_EQ(slope[0], k);  // the algebraic slope given stays
  // A node with neither a capacitor nor a conductance is singular: nothing is written.
  dae.conductance = {0, 0, 1, 0, 0, 0, 1, 0, 0};
  std::vector<double> y = {7.0, v0, 7.0};
  EXPECT_FALSE(bearingsim::electrics::consistent_values(dae, t, {false, false, false}, y, slope));
  EXPECT_EQ(y[0], 7.0);
}

// The same ramped RC with a milliohm resistor and a femtofarad capacitor, as a metallic
// asperity contact beside a film: the slope's column of C (1e-15 F) and the values' columns
// of G (1e4 S) differ by 19 decades, which an unscaled LU's rank test calls singular; the
// consistent values are the closed form's all the same.
TEST(Transient, ConsistentValuesWhereSiemensAndFaradsDifferByNineteenDecades) {
  const double R = 1e-4, C = 1e-15, k = 1e6, t = 2e-6, v0 = 0.5;
  bearingsim::electrics::LinearDae dae = ramped_rc(R, C, k);
  std::vector<double> x = {0.0, v0, 0.0}, slope = {k, 0.0, 0.0};
  ASSERT_TRUE(bearingsim::electrics::consistent_values(dae, t, {false, true, false}, x, slope));
  EXPECT_NEAR(x[0], k * t, 1e-12);
  EXPECT_NEAR(x[2], -(k * t - v0) / R, 1e-12 * (k * t - v0) / R);
  EXPECT_NEAR(slope[1], (k * t - v0) / (R * C), 1e-9 * (k * t - v0) / (R * C));
}
