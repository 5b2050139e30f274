// Lubricated contacts (coupling/lubrication.hpp): Hamrock–Dowson against a hand-computed
// contact, the film's trends, the regimes, the entrainment speed of a rolling ball, and the
// lubricated bearing network against its analytic impedance and ngspice.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "coupling/bearing_circuit.hpp"
#include "coupling/lubrication.hpp"
#include "race_6208.hpp"

using namespace bearingsim;
using namespace bearingsim::coupling;
constexpr double pi = std::numbers::pi;

namespace {

mechanics::Material steel() {
  return {"steel", 210e9, 0.3, 7800, 5.8e7};
}

// 6208 inner contact: r_b = 6.3 mm on R_i = 24 mm, groove conformity 0.52, steel on steel.
ContactGeometry inner_6208() {
  return test::race_6208(true, steel());
}
ContactGeometry outer_6208() {
  return race_contact_geometry(0.0063, 0.0366, -1, 0.52, reduced_modulus(steel(), steel()));
}

Lubricant oil(double viscosity = 0.05) {
  return {"test oil", viscosity, 2e-8, 2.2, 1e10};
}

}  // namespace

// By hand, 6208 inner contact, η0 = 0.05 Pa·s, α = 2e-8 1/Pa, u = 7 m/s, Q = 2500 N:
//   R_x = 6.3·24/(24 + 6.3) mm = 4.990099 mm; groove 0.52·12.6 = 6.552 mm,
//   R_y = 6.3·6.552/(6.552 − 6.3) mm = 163.80 mm;
//   E' = 2/(2·(1 − 0.3²)/210 GPa) = 230.769 GPa;
//   U = 0.05·7/(230.769e9·4.990099e-3) = 3.03935e-10;
//   G = 2e-8·230.769e9 = 4615.38;  W = 2500/(230.769e9·(4.990099e-3)²) = 4.35055e-4;
//   k = 1.0339·(163.80/4.990099)^0.636 = 9.52324;
//   H_c = 2.69·U^0.67·G^0.53·W^−0.067·(1 − 0.61·e^(−0.73k)) = 1.66039e-4
//     → h_c = H_c·R_x = 0.82855 µm;
//   H_min = 3.63·U^0.68·G^0.49·W^−0.073·(1 − e^(−0.68k)) = 1.34393e-4 → h_min = 0.67063 µm.
TEST(Lubrication, HamrockDowsonByHand) {
  const ContactGeometry g = inner_6208();
  EXPECT_NEAR(g.radius_x, 4.990099e-3, 1e-9);
  EXPECT_NEAR(g.radius_y, 0.16380, 1e-5);
  EXPECT_NEAR(g.modulus, 230.769e9, 1e6);
  const FilmThickness f = hamrock_dowson(oil(), g, 2500.0, 7.0);
  EXPECT_NEAR(f.U / 3.03935e-10, 1.0, 1e-5);
  EXPECT_NEAR(f.G / 4615.38, 1.0, 1e-5);
  EXPECT_NEAR(f.W / 4.35055e-4, 1.0, 1e-5);
  EXPECT_NEAR(f.k / 9.52324, 1.0, 1e-5);
  EXPECT_NEAR(f.central / 0.82855e-6, 1.0, 0.01);
  EXPECT_NEAR(f.minimum / 0.67063e-6, 1.0, 0.01);
}

// Hamrock & Brewe's ellipse for the same contact, by hand: ℰ = 1.0003 + 0.5968·R_x/R_y =
// 1.018481, R = 4.842572 mm, a = (6k²ℰQR/(πE'))^(1/3) = 2.09952 mm,
// b = (6ℰQR/(πkE'))^(1/3) = 0.220463 mm, A = πab = 1.454141 mm².
TEST(Lubrication, HertzEllipseByHand) {
  const HertzEllipse e = hertz_ellipse(inner_6208(), 2500.0);
  EXPECT_NEAR(e.semi_major / 2.09952e-3, 1.0, 1e-5);
  EXPECT_NEAR(e.semi_minor / 0.220463e-3, 1.0, 1e-5);
  EXPECT_NEAR(e.area() / 1.454141e-6, 1.0, 1e-5);
}

TEST(Lubrication, FilmThickensWithSpeedAndViscosityNotWithLoad) {
  const ContactGeometry g = inner_6208();
  const double h = hamrock_dowson(oil(), g, 2500.0, 7.0).central;
  // Speed and viscosity enter through U only: h ∝ U^0.67.
  EXPECT_NEAR(hamrock_dowson(oil(), g, 2500.0, 14.0).central / h, std::pow(2.0, 0.67), 1e-12);
  EXPECT_NEAR(hamrock_dowson(oil(0.1), g, 2500.0, 7.0).central / h, std::pow(2.0, 0.67), 1e-12);
  // Four times the load: h ∝ W^−0.067, 9 % thinner only.
  const double ratio = hamrock_dowson(oil(), g, 10000.0, 7.0).central / h;
  EXPECT_NEAR(ratio, std::pow(4.0, -0.067), 1e-12);
  EXPECT_GT(ratio, 0.9);
  EXPECT_LT(ratio, 1.0);
  // No motion, no film.
  EXPECT_EQ(hamrock_dowson(oil(), g, 2500.0, 0.0).central, 0.0);
}

TEST(Lubrication, RegimesAndAsperityFraction) {
  const RegimeThresholds t;
  EXPECT_EQ(lubrication_regime(0.5, t), Regime::boundary);
  EXPECT_EQ(lubrication_regime(2.0, t), Regime::mixed);
  EXPECT_EQ(lubrication_regime(6.0, t), Regime::full_film);
  EXPECT_EQ(asperity_load_fraction(0.5, t), 1.0);
  EXPECT_EQ(asperity_load_fraction(2.0, t), 0.5);
  EXPECT_EQ(asperity_load_fraction(4.0, t), 0.0);
  // Continuous at both thresholds and decreasing between them.
  EXPECT_NEAR(asperity_load_fraction(1.0 + 1e-9, t), 1.0, 1e-12);
  EXPECT_NEAR(asperity_load_fraction(3.0 - 1e-9, t), 0.0, 1e-12);
  for (double l = 1.0; l < 3.0; l += 0.1)
    EXPECT_GE(asperity_load_fraction(l, t), asperity_load_fraction(l + 0.1, t));
  EXPECT_DOUBLE_EQ(film_parameter(0.3e-6, 0.03e-6, 0.04e-6), 6.0);
}

// A ball in pure rolling: the cage at ω_c = ω·R_i/(2R_p), the ball spinning at
// −ω_c·R_p/r_b (it does not slip on the fixed outer race). The oil is entrained at
// ω_c·R_o = (ω − ω_c)·R_i on both races.
TEST(Lubrication, EntrainmentSpeedOfARollingBall) {
  const double Ri = 0.024, Ro = 0.0366, rb = 0.0063, Rp = 0.5 * (Ri + Ro), w = 500.0;
  const double wc = w * Ri / (2 * Rp);
  const double psi = 0.3;  // anywhere round the bearing
  const std::vector<double> x = {Rp * std::cos(psi)}, y = {Rp * std::sin(psi)};
  const std::vector<double> vx = {-wc * Rp * std::sin(psi)}, vy = {wc * Rp * std::cos(psi)};
  const std::vector<double> spin = {-wc * Rp / rb};
  const BearingKinematics k{x, y, vx, vy, spin, 0.0, 0.0, w, Ri, Ro, rb};
  EXPECT_NEAR(entrainment_speed(k, 0, mechanics::outer_race), wc * Ro, 1e-12);
  EXPECT_NEAR(entrainment_speed(k, 0, mechanics::inner_race), (w - wc) * Ri, 1e-12);
  EXPECT_NEAR(wc * Ro, 7.2475, 1e-3);  // the 6208 at 500 rad/s: 7.25 m/s
}

namespace {

// One ball (ball 0) of a 9-ball bearing, loaded on both races, rolling at shaft speed w.
struct OneBall {
  double w;
  std::vector<double> x, y, vx, vy, spin;
  OneBall(double shaft_speed) : w(shaft_speed) {
    const double Ri = 0.024, Ro = 0.0366, rb = 0.0063, Rp = 0.5 * (Ri + Ro);
    const double wc = w * Ri / (2 * Rp);
    x.assign(9, 0.0);
    y.assign(9, 0.0);
    vx.assign(9, 0.0);
    vy.assign(9, 0.0);
    spin.assign(9, 0.0);
    for (int b = 0; b < 9; ++b) {
      const double psi = -pi / 2 + 2 * pi * b / 9;
      x[b] = Rp * std::cos(psi);
      y[b] = Rp * std::sin(psi);
      vx[b] = -wc * Rp * std::sin(psi);
      vy[b] = wc * Rp * std::cos(psi);
      spin[b] = -wc * Rp / rb;
    }
  }
  BearingKinematics kinematics() const {
    return {x, y, vx, vy, spin, 0.0, 0.0, w, 0.024, 0.0366, 0.0063};
  }
};

FilmModel film_model(const Lubricant& lubricant) {
  FilmModel m;
  m.settings.lubricant = lubricant;
  m.settings.ball_roughness = 0.05e-6;
  m.settings.inner_race_roughness = m.settings.outer_race_roughness = 0.1e-6;
  m.settings.measurement_frequency = 1000.0;
  // The tests below are about the fixed outer-zone factor (1.7 × the Hertz zone's film) and
  // leave unloaded balls open; GapZoneAddsTheOilAroundTheEllipseAndTheUnloadedBalls is
  // about the gap model.
  m.settings.outer_zone = OuterZone::factor;
  m.inner = inner_6208();
  m.outer = outer_6208();
  return m;
}

BearingCircuit film_circuit(const std::string& backend, const Lubricant& lubricant) {
  static const std::vector<double> radii(100, 1e-4);
  return BearingCircuit(
      9, make_conduction_law("paper", {5.8e7, 0.0063, pi}), electrics::make_backend(backend),
      SpotCalculator(0.0063, steel(), steel(), radii, radii), film_model(lubricant));
}

using MC = mechanics::MicroContact;
// Ball 0: 2500 N on the inner race (two spots), 2500 N on the outer (two spots).
const std::vector<MC> kContacts = {
    {0, 1, 3, 1500.0}, {0, 1, 4, 1000.0}, {0, 0, 7, 1200.0}, {0, 0, 8, 1300.0}};

}  // namespace

// Full film at 500 rad/s: the ball is two film capacitors (each in parallel with the oil's
// resistance) in series, computed here from the contacts' own film and Hertz area.
TEST(LubricatedCircuit, FullFilmIsTwoFilmCapacitorsInSeries) {
  BearingCircuit c = film_circuit("native", oil());
  const OneBall ball(500.0);
  const ElectricalSample s = c.sample(kContacts, ball.kinematics(), 0, 0.0);
  ASSERT_TRUE(s.lubricated);
  EXPECT_EQ(s.conducting_balls, 1);
  const double omega = 2 * pi * 1000.0;
  std::complex<double> z = 0.0;
  for (int race : {0, 1}) {
    const ContactGeometry g = race == 1 ? inner_6208() : outer_6208();
    const double u =
        race == 1 ? ball.w * 0.024 * (1 - 0.024 / 0.0606) : ball.w * 0.024 / 0.0606 * 0.0366;
    const double hc = hamrock_dowson(oil(), g, 2500.0, u).central;
    const double area = hertz_ellipse(g, 2500.0).area();
    const double C = 1.7 * 8.8541878128e-12 * 2.2 * area / hc, G = area / (1e10 * hc);
    z += 1.0 / std::complex<double>(G, omega * C);
    EXPECT_EQ(s.regime[race], int(Regime::full_film));
    EXPECT_GT(s.lambda[race], 3.0);
    EXPECT_NEAR(c.contacts()[race].entrainment_speed / u, 1.0, 1e-9);
  }
  EXPECT_NEAR(std::abs(s.impedance) / std::abs(z), 1.0, 1e-9);
  EXPECT_NEAR(std::arg(s.impedance), std::arg(z), 1e-9);
  EXPECT_NEAR(std::arg(s.impedance), -pi / 2, 1e-3);  // a capacitor, nearly
  // Tens of picofarads for one ball; the rest of the bearing is open.
  EXPECT_GT(s.capacitance, 10e-12);
  EXPECT_LT(s.capacitance, 100e-12);
  EXPECT_TRUE(std::isnan(s.lambda[2]));
  EXPECT_EQ(s.regime[2], -1);
}

// The gap model (docs/model.md, "Film capacitance beyond the Hertz zone"): each loaded
// contact is the exact Hertz zone plus the oil around it; the 8 unloaded balls, on the pitch
// circle (no gap: the composite roughness), each couple through their two gaps in series.
TEST(LubricatedCircuit, GapZoneAddsTheOilAroundTheEllipseAndTheUnloadedBalls) {
  static const std::vector<double> radii(100, 1e-4);
  FilmModel model = film_model(oil());
  model.settings.outer_zone = OuterZone::gap;
  model.settings.meniscus_gap = 5e-5;
  BearingCircuit c(9, make_conduction_law("paper", {5.8e7, 0.0063, pi}),
                   electrics::make_backend("native"),
                   SpotCalculator(0.0063, steel(), steel(), radii, radii), model);
  const OneBall ball(500.0);
  const ElectricalSample s = c.sample(kContacts, ball.kinematics(), 0, 0.0);
  const double omega = 2 * pi * 1000.0, eps = 8.8541878128e-12 * 2.2;
  std::complex<double> z_loaded = 0.0;
  double unloaded_series_inverse = 0.0;
  for (int race : {0, 1}) {
    const ContactGeometry g = race == 1 ? inner_6208() : outer_6208();
    const FilmGap gap(g);
    const double u =
        race == 1 ? ball.w * 0.024 * (1 - 0.024 / 0.0606) : ball.w * 0.024 / 0.0606 * 0.0366;
    const double hc = hamrock_dowson(oil(), g, 2500.0, u).central;
    const double C =
        eps * (gap.hertz_zone_integral(2500.0, hc) + gap.outer_integral(2500.0, hc, 5e-5));
    const double G = hertz_ellipse(g, 2500.0).area() / (1e10 * hc);
    z_loaded += 1.0 / std::complex<double>(G, omega * C);
    // More than the Hertz zone alone, less than twice it at this meniscus.
    EXPECT_GT(C / (eps * gap.hertz_zone_integral(2500.0, hc)), 1.2);
    EXPECT_LT(C / (eps * gap.hertz_zone_integral(2500.0, hc)), 2.0);
    const double h0 = std::hypot(0.05e-6, 0.1e-6);
    unloaded_series_inverse += 1.0 / (eps * gap.unloaded_integral(h0, 5e-5));
  }
  const std::complex<double> y =
      1.0 / z_loaded + 8.0 * std::complex<double>(0.0, omega / unloaded_series_inverse);
  EXPECT_NEAR(std::abs(s.impedance) / std::abs(1.0 / y), 1.0, 1e-9);
  EXPECT_NEAR(std::arg(s.impedance), std::arg(1.0 / y), 1e-9);
  EXPECT_EQ(s.conducting_balls, 1);
  // The DC resistance is the loaded ball's: the unloaded ones only couple capacitively.
  EXPECT_NEAR(s.resistance / s.ball_resistance[0], 1.0, 1e-9);
}

// At 5 rad/s the film is thinner than the roughness: boundary contact, the paper's metallic
// resistance and no capacitance.
TEST(LubricatedCircuit, BoundaryAtLowSpeedIsThePapersResistance) {
  BearingCircuit film = film_circuit("native", oil());
  const ElectricalSample s = film.sample(kContacts, OneBall(5.0).kinematics(), 0, 0.0);
  EXPECT_EQ(s.regime[0], int(Regime::boundary));
  EXPECT_EQ(s.regime[1], int(Regime::boundary));
  EXPECT_LT(s.lambda[1], 1.0);
  BearingCircuit dry(9, make_conduction_law("paper", {5.8e7, 0.0063, pi}),
                     electrics::make_backend("native"),
                     SpotCalculator(0.0063, steel(), steel(), std::vector<double>(100, 1e-4),
                                    std::vector<double>(100, 1e-4)));
  const double R = dry.sample(kContacts, 0, 0.0).resistance;
  EXPECT_NEAR(s.resistance / R, 1.0, 1e-12);
  EXPECT_NEAR(s.impedance.real() / R, 1.0, 1e-12);
  EXPECT_NEAR(s.impedance.imag(), 0.0, 1e-12 * R);
}

// The same lubricated network, native against ngspice: 1e-6 on |Z| and phase, in full
// film, in the mixed regime and in boundary contact.
TEST(LubricatedCircuit, NativeAndNgspiceAgreeOnTheImpedance) {
  for (double w : {500.0, 60.0, 5.0}) {
    BearingCircuit native = film_circuit("native", oil());
    BearingCircuit ngspice = film_circuit("ngspice", oil());
    const OneBall ball(w);
    std::vector<MC> contacts = kContacts;
    contacts.push_back({3, 1, 10, 800.0});
    contacts.push_back({3, 0, 11, 700.0});
    const ElectricalSample a = native.sample(contacts, ball.kinematics(), 0, 0.0);
    const ElectricalSample b = ngspice.sample(contacts, ball.kinematics(), 0, 0.0);
    EXPECT_NEAR(std::abs(b.impedance) / std::abs(a.impedance), 1.0, 1e-6) << w;
    EXPECT_NEAR(std::arg(b.impedance), std::arg(a.impedance), 1e-6) << w;
    EXPECT_NEAR(b.resistance / a.resistance, 1.0, 1e-6) << w;
  }
}

// A measurement bridge (1 V, 1 kHz through 5 MΩ) on the full-film ball (|Z| ≈ 5.5 MΩ): after
// the start-up (τ ≈ 5 MΩ·29 pF = 0.15 ms, decayed over 10 periods) the bearing's voltage is
// the divider Z/(Z + R) of its impedance, by IDA as by ngspice's tran.
TEST(LubricatedCircuit, BridgeTransientSettlesOnTheImpedanceDivider) {
  BearingCircuit c = film_circuit("native", oil());
  c.sample(kContacts, OneBall(500.0).kinematics(), 0, 0.0);
  BridgeSettings bridge;
  bridge.resistance = 5e6;
  bridge.periods = 10;
  bridge.points_per_period = 50;
  const BridgeSignal native = c.bridge_transient(bridge);
  EXPECT_NEAR(native.amplitude / native.predicted_amplitude, 1.0, 1e-4);
  EXPECT_NEAR(native.phase_deg, native.predicted_phase_deg, 0.01);
  EXPECT_GT(native.predicted_amplitude, 0.5);
  EXPECT_LT(native.predicted_amplitude, 1.0);
  auto ngspice = electrics::make_backend("ngspice");
  const BridgeSignal spice = c.bridge_transient(bridge, ngspice.get());
  ASSERT_EQ(spice.bearing.size(), native.bearing.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < native.bearing.size(); ++k)
    worst = std::max(worst, std::abs(native.bearing[k] - spice.bearing[k]));
  EXPECT_LT(worst / native.amplitude, 1e-5);
  std::printf(
      "bridge: amplitude %.6g V (predicted %.6g), phase %.4f deg (predicted %.4f); "
      "native vs ngspice tran %.2g of the amplitude\n",
      native.amplitude, native.predicted_amplitude, native.phase_deg, native.predicted_phase_deg,
      worst / native.amplitude);
}

// The inverter drive on the full-film ball: while the films hold, the inner ring's voltage
// is the common-mode voltage divided by the motor's capacitances and the bearing's own, the
// closed form BVR = C_wr/(C_wr + C_rf + n·C_b) (the films' resistances, gigaohms, are far
// above the capacitances' impedances at the switching edges).
TEST(LubricatedCircuit, DriveDividesTheCommonModeVoltageByTheBearingVoltageRatio) {
  BearingCircuit c = film_circuit("native", oil());
  c.sample(kContacts, OneBall(500.0).kinematics(), 0, 0.0);
  DriveSettings drive;
  drive.periods = 3;
  drive.breakdown_field = 1e12;  // films that never break down
  const DriveSignal s = c.drive_transient(drive);
  EXPECT_TRUE(s.discharges.empty());
  EXPECT_GT(s.bearing_capacitance, 10e-12);
  EXPECT_NEAR(s.bearing_voltage_ratio, 100e-12 / (100e-12 + 1e-9 + 2.0 * s.bearing_capacitance),
              1e-15);
  EXPECT_NEAR(s.measured_voltage_ratio / s.bearing_voltage_ratio, 1.0, 1e-3);
  // While the films hold, the bearing is its capacitance: the current through it over each
  // report interval is C_b·Δv/Δt (the films' RC, ~0.1 s, leaks below 1e-3 of a period's
  // edges).
  ASSERT_EQ(s.bearing_current.size(), s.time.size());
  double worst = 0.0, largest = 0.0;
  for (std::size_t k = 1; k < s.time.size(); ++k) {
    const double capacitive =
        s.bearing_capacitance * (s.bearing[k] - s.bearing[k - 1]) / (s.time[k] - s.time[k - 1]);
    worst = std::max(worst, std::abs(s.bearing_current[k] - capacitive));
    largest = std::max(largest, std::abs(capacitive));
  }
  EXPECT_GT(largest, 0.0);
  EXPECT_LT(worst, 1e-3 * largest);
}

// With films that break down at 15 V/µm of their thinnest part, the ±23 V the divider puts
// on the bearing breaks them: each discharge starts at its film's threshold (the share of
// the bearing voltage across that film), and its current density is its peak current over
// the contact's Hertz area.
TEST(LubricatedCircuit, DriveBreaksTheFilmsDownAtTheirThresholds) {
  BearingCircuit c = film_circuit("native", oil());
  c.sample(kContacts, OneBall(500.0).kinematics(), 0, 0.0);
  DriveSettings drive;
  drive.periods = 3;
  const DriveSignal s = c.drive_transient(drive);
  ASSERT_FALSE(s.discharges.empty());
  for (const DriveDischarge& d : s.discharges) {
    const std::size_t i = 2 * std::size_t(d.ball) + std::size_t(d.race);
    EXPECT_EQ(d.ball, 0);
    EXPECT_NEAR(d.voltage, s.thresholds[i], 1e-6 * s.thresholds[i]);
    EXPECT_NEAR(s.thresholds[i], 15e6 * c.contacts()[i].film.minimum, 1e-9);
    EXPECT_NEAR(d.current_density, d.peak_current / c.contacts()[i].hertz_area,
                1e-9 * d.current_density);
    EXPECT_GT(d.energy, 0.0);
  }
  // The drive's edges come every few microseconds, so do the discharges: several a period.
  EXPECT_GE(s.discharges.size(), std::size_t(3 * drive.periods));
}

// The bearing's critical voltage (its films' capacitive divider): a breakdown field that puts
// it 2 % above the largest bearing voltage of the films-holding transient gives no
// discharge, 2 % below gives some (the threshold scales with E_bd).
TEST(LubricatedCircuit, DriveDischargesStartWhereTheBearingReachesItsCriticalVoltage) {
  BearingCircuit c = film_circuit("native", oil());
  c.sample(kContacts, OneBall(500.0).kinematics(), 0, 0.0);
  DriveSettings drive;
  drive.periods = 2;
  drive.breakdown_field = 1e12;
  const DriveSignal held = c.drive_transient(drive);
  ASSERT_TRUE(held.discharges.empty());
  double peak = 0.0;
  for (double v : held.bearing) peak = std::max(peak, std::abs(v));
  ASSERT_GT(held.critical_voltage, peak);
  // The divider of the ball's two films: the threshold of one over its share of the voltage.
  double expected = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < 2; ++i) {
    const double ci =
        c.network()
            .element(c.network().element_index(i == 0 ? "c_outer_ball0" : "c_inner_ball0"))
            .value;
    const double cj =
        c.network()
            .element(c.network().element_index(i == 0 ? "c_inner_ball0" : "c_outer_ball0"))
            .value;
    expected = std::min(expected, held.thresholds[i] * (ci + cj) / cj);
  }
  EXPECT_NEAR(held.critical_voltage, expected, 1e-12 * expected);
  drive.breakdown_field = 1e12 * 1.02 * peak / held.critical_voltage;
  EXPECT_TRUE(c.drive_transient(drive).discharges.empty());
  drive.breakdown_field = 1e12 * 0.98 * peak / held.critical_voltage;
  EXPECT_FALSE(c.drive_transient(drive).discharges.empty());
}

// A drive needs the film's capacitance: on dry contacts it is refused.
TEST(LubricatedCircuit, DriveOnDryContactsIsRefused) {
  BearingCircuit dry(9, make_conduction_law("paper", {5.8e7, 0.0063, pi}),
                     electrics::make_backend("native"),
                     SpotCalculator(0.0063, steel(), steel(), std::vector<double>(100, 1e-4),
                                    std::vector<double>(100, 1e-4)));
  EXPECT_THROW(dry.drive_transient(DriveSettings{}), std::invalid_argument);
}
