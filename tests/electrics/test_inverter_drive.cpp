// The inverter drive as a source: its common-mode staircase against the PWM's own
// arithmetic, and the motor's capacitive divider against its closed form, natively and in
// ngspice (which reads the staircase as a PWL card).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "electrics/backend.hpp"
#include "electrics/drive/common_mode.hpp"
#include "electrics/netlist.hpp"

namespace bearingsim::electrics {
namespace {

Element source_of(const Waveform& w) {
  Element e{ElementKind::voltage_source, "V", 1, 0, 0.0, 0.0, 0.0, "", {}};
  e.waveform = w;
  return e;
}

// ∫ v dt over [a, b] of a piecewise-linear waveform: exact by the trapezoid rule on its
// corners (and the interval's ends).
double integral(const Waveform& w, double a, double b) {
  const Element e = source_of(w);
  std::vector<double> t = {a};
  for (double c : w.times)
    if (c > a && c < b) t.push_back(c);
  t.push_back(b);
  double sum = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i)
    sum += 0.5 * (source_value_at(e, t[i - 1]) + source_value_at(e, t[i])) * (t[i] - t[i - 1]);
  return sum;
}

}  // namespace

TEST(InverterDrive, CommonModeIsAStaircaseOfThirdsOfTheDcLink) {
  InverterDrive drive;  // 540 V, 10 kHz, 100 ns edges, m = 0.9, 50 Hz
  const Waveform w = common_mode_voltage(drive, 2e-3);
  ASSERT_EQ(w.kind, Waveform::Kind::pwl);
  EXPECT_EQ(w.values.front(), 0.0);  // from rest
  const double vdc = drive.dc_link_voltage;
  double lowest = 0.0, highest = 0.0;
  int plateaus = 0;
  const Element e = source_of(w);
  for (std::size_t i = 1; i + 1 < w.times.size(); ++i) {
    // Between two corners more than an edge apart the voltage is flat: a stair.
    if (w.times[i + 1] - w.times[i] <= 2.0 * drive.rise_time) continue;
    const double v = source_value_at(e, 0.5 * (w.times[i] + w.times[i + 1]));
    const double level = std::round(3.0 * v / vdc * 2.0) / 2.0;  // in thirds of V_dc
    EXPECT_NEAR(v, level * vdc / 3.0, 1e-9 * vdc) << "t = " << w.times[i];
    EXPECT_TRUE(std::abs(level) == 0.5 || std::abs(level) == 1.5) << v;
    lowest = std::min(lowest, v);
    highest = std::max(highest, v);
    ++plateaus;
  }
  EXPECT_GT(plateaus, 100);
  EXPECT_NEAR(lowest, -vdc / 2.0, 1e-9 * vdc);  // zero vector 000
  EXPECT_NEAR(highest, vdc / 2.0, 1e-9 * vdc);  // zero vector 111
}

TEST(InverterDrive, CommonModeAveragesToZeroOverEachCarrierPeriod) {
  // Each leg's pulse holds (1 + m·sin θ_p)/2 of the period; the three sines sum to zero, so
  // over a period v_cm averages (V_dc/2)·(m/3)·Σ sin θ_p = 0 (edges included: each leg's
  // rising and falling ramps are alike).
  InverterDrive drive;
  drive.modulation_index = 0.7;
  drive.output_frequency = 120.0;
  const double T = 1.0 / drive.switching_frequency;
  const Waveform w = common_mode_voltage(drive, 30 * T);
  for (int k = 1; k < 29; ++k)
    EXPECT_NEAR(integral(w, k * T, (k + 1) * T) / T, 0.0, 1e-9 * drive.dc_link_voltage) << k;
}

TEST(InverterDrive, BadDriveParametersAreRefused) {
  InverterDrive drive;
  drive.rise_time = 2.0 / drive.switching_frequency;  // an edge longer than a period
  EXPECT_THROW(common_mode_voltage(drive, 1e-3), std::invalid_argument);
  drive = InverterDrive{};
  drive.dc_link_voltage = -1.0;
  EXPECT_THROW(common_mode_voltage(drive, 1e-3), std::invalid_argument);
  MotorCapacitances motor;
  motor.rotor_frame = 0.0;
  Network net;
  EXPECT_THROW(add_motor(net, motor, Waveform::pwl({0.0, 1e-6}, {0.0, 1.0}), "w", "r"),
               std::invalid_argument);
}

// The rotor's voltage is BVR·v_cm at every instant when only capacitances join winding,
// rotor and frame: a pure capacitive divider (C_wf, across the source, changes nothing).
TEST(InverterDrive, MotorDividerMatchesTheBearingVoltageRatio) {
  InverterDrive drive;
  const double stop = 5.0 / drive.switching_frequency;
  MotorCapacitances motor;  // 100 pF, 5 nF, 1 nF, two bearings
  const double bearing_c = 150e-12;
  Network net;
  add_motor(net, motor, common_mode_voltage(drive, stop), "winding", "rotor");
  net.add_capacitor("Cb1", "rotor", "0", bearing_c, "bearing 1");
  net.add_capacitor("Cb2", "rotor", "0", bearing_c, "bearing 2");
  const double bvr = bearing_voltage_ratio(motor, bearing_c);
  EXPECT_NEAR(bvr, 100.0 / (100.0 + 1000.0 + 300.0), 1e-15);
  const TransientOptions options{.stop_time = stop, .step = 2e-7};
  for (const char* backend : {"native", "ngspice"}) {
    const TransientSolution s = make_backend(backend)->solve_transient(net, options);
    const NodeId winding = net.node("winding"), rotor = net.node("rotor");
    double worst = 0.0;
    for (std::size_t k = 0; k < s.time.size(); ++k)
      worst = std::max(worst, std::abs(s.voltage(k, rotor) - bvr * s.voltage(k, winding)));
    EXPECT_LT(worst / drive.dc_link_voltage, 1e-6) << backend;
  }
}

TEST(InverterDrive, PiecewiseLinearSourcesReadTheSameInANetlist) {
  Network net;
  const auto v = net.add_voltage_source("V1", "in", "0", 0.0);
  net.set_waveform(
      v, Waveform::pwl({0.0, 1e-6, 2e-6, 3e-6, 4e-6, 5e-6}, {0.0, 1.0, 1.0, -0.5, -0.5, 0.25}));
  net.add_resistor("R1", "in", "c", 1e3);
  net.add_capacitor("C1", "c", "0", 1e-9);
  const TransientOptions options{.stop_time = 15e-6, .step = 1e-7};
  const TransientSolution native = make_backend("native")->solve_transient(net, options);
  const TransientSolution spice = make_backend("ngspice")->solve_transient(net, options);
  const NodeId c = net.node("c");
  for (std::size_t k = 0; k < native.time.size(); ++k)
    EXPECT_NEAR(native.voltage(k, c), spice.voltage(k, c), 1e-6) << native.time[k];
  // After the last corner the source holds its last value: the capacitor settles there.
  EXPECT_NEAR(native.voltage(native.time.size() - 1, c), 0.25, 1e-3);  // e^(−10) after 10 τ
  bool continued = false;
  for (const std::string& line : netlist_lines(net)) continued |= line.rfind("+ ", 0) == 0;
  EXPECT_TRUE(continued);  // six corners: a continuation line
}

}  // namespace bearingsim::electrics

namespace bearingsim::electrics {

// A capacitor charged to V0 and left to itself through R: v = V0·e^(−t/τ) (the transient from
// initial node voltages), natively and in ngspice (`.ic` with `uic`).
TEST(InverterDrive, AChargedCapacitorDischargesFromItsInitialVoltage) {
  const double R = 1e3, C = 1e-9, tau = R * C, v0 = 3.0;
  Network net;
  net.add_resistor("R1", "cap", "0", R);
  net.add_capacitor("C1", "cap", "0", C);
  TransientOptions options{.stop_time = 5 * tau, .step = tau / 50};
  options.initial_voltages = {0.0, v0};
  for (const char* backend : {"native", "ngspice"}) {
    const TransientSolution s = make_backend(backend)->solve_transient(net, options);
    double worst = 0.0;
    for (std::size_t k = 0; k < s.time.size(); ++k)
      worst = std::max(worst, std::abs(s.voltage(k, 1) - v0 * std::exp(-s.time[k] / tau)));
    EXPECT_LT(worst, 1e-6 * v0) << backend;
  }
}

// The drive in two windows, the second going on from the first's end (its node voltages and
// the staircase from where it was): the second is the long window's second half, natively
// and in ngspice; the continued staircase is the long one's, corner for corner.
TEST(InverterDrive, AWindowGoingOnFromTheLastOnesEndIsOneLongWindow) {
  InverterDrive drive;
  const double period = 1.0 / drive.switching_frequency, half = 3 * period;
  const Waveform whole = common_mode_voltage(drive, 2 * half);
  const Waveform second = continued_common_mode_voltage(drive, half, half);
  Element a{ElementKind::voltage_source, "V", 1, 0, 0.0, 0.0, 0.0, "", {}};
  Element b = a;
  a.waveform = whole;
  b.waveform = second;
  for (double t = 0.0; t <= half; t += period / 997)
    EXPECT_NEAR(source_value_at(b, t), source_value_at(a, half + t), 1e-9 * 540.0) << t;
  // The motor's divider with a leaky bearing (R·C = 20 µs, a fifth of a period), so that the
  // first window ends far from the capacitive divider's state.
  auto motor_network = [](const Waveform& w) {
    Network net;
    add_motor(net, MotorCapacitances{}, w, "winding", "rotor");
    net.add_capacitor("Cb", "rotor", "0", 200e-12, "bearing");
    net.add_resistor("Rb", "rotor", "0", 1e5, "bearing film");
    return net;
  };
  const Network long_net = motor_network(whole);
  const Network first_net = motor_network(common_mode_voltage(drive, half));
  const Network second_net = motor_network(second);
  const double step = period / 200;
  for (const char* backend : {"native", "ngspice"}) {
    auto solver = make_backend(backend);
    const TransientSolution all =
        solver->solve_transient(long_net, {.stop_time = 2 * half, .step = step});
    const TransientSolution first =
        solver->solve_transient(first_net, {.stop_time = half, .step = step});
    TransientOptions going_on{.stop_time = half, .step = step};
    going_on.initial_voltages = first.node_voltages.back();
    const TransientSolution then = solver->solve_transient(second_net, going_on);
    const NodeId rotor = long_net.node("rotor");
    ASSERT_EQ(then.time.size() + first.time.size() - 1, all.time.size());
    double worst = 0.0, scale = 0.0;
    for (std::size_t k = 0; k < then.time.size(); ++k) {
      const std::size_t j = first.time.size() - 1 + k;
      worst = std::max(worst, std::abs(then.voltage(k, rotor) - all.voltage(j, rotor)));
      scale = std::max(scale, std::abs(all.voltage(j, rotor)));
    }
    EXPECT_LT(worst, 1e-6 * scale) << backend;
    std::printf("%s: the continued window within %.3g of the long one (of %.3g V)\n", backend,
                worst / scale, scale);
  }
}

}  // namespace bearingsim::electrics
