// The bearing as an electrical network, sampled on its own clock (docs/model.md §6.4–6.5): at each
// sample the balls' micro-contact loads become spots, the conduction law sets the network's
// values, and a backend gives the resistance between the inner and the outer ring.
//
// The clocks follow preCICE: the mechanical solver steps at dt, the coupling window is the
// sampling period (the contact loads of a sample are held over its window), and output
// frames have their own interval. The coupling is one-way (electrics does not act back on
// mechanics); a two-way scheme would exchange data at the same window boundaries.
#pragma once

#include <cmath>
#include <complex>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "coupling/conduction_law.hpp"
#include "coupling/contact_spots.hpp"
#include "coupling/lubrication.hpp"
#include "electrics/backend.hpp"
#include "electrics/drive/common_mode.hpp"
#include "electrics/network.hpp"

namespace bearingsim::coupling {

// Samples at t_k = k/rate, each on the mechanical step nearest to it.
class SamplingClock {
 public:
  SamplingClock(double rate_hz, double dt);
  double rate_hz() const { return rate_; }
  double period_s() const { return 1.0 / rate_; }
  long long step_of_sample(long long k) const { return std::llround(double(k) / rate_ / dt_); }
  bool is_sample_step(long long step) const;

 private:
  double rate_, dt_;
};

struct ElectricalSample {
  long long step = 0;
  double time = 0.0;
  double resistance = 0.0;  // [Ω] between the rings; +inf when no ball conducts
  int conducting_balls = 0;
  std::vector<double> ball_resistance;  // [Ω] per ball, +inf when it does not conduct
  bool open() const { return !std::isfinite(resistance); }

  // Lubricated contacts only (BearingCircuit with a FilmModel); empty or zero otherwise.
  // `resistance` is then the DC resistance (capacitors open: the film's resistance in full
  // film) and `impedance` the one at the measurement frequency, (+inf, 0) when open.
  bool lubricated = false;
  std::complex<double> impedance{0.0, 0.0};  // [Ω]
  double capacitance = 0.0;  // [F] Im(1/Z)/ω: the bearing's capacitance at that frequency
  // Per ball and race, index 2·ball + race (race 0 = outer, 1 = inner as in mechanics):
  std::vector<double> lambda;  // Λ; NaN for an unloaded contact
  std::vector<int> regime;     // Regime as an int; -1 for an unloaded (open) contact
};

// The lubricated contacts' model: the settings and the two races' contact geometry.
struct FilmModel {
  LubricationSettings settings;
  ContactGeometry inner, outer;
};

// A measurement bridge across the bearing: a sine voltage source of `amplitude` at
// `frequency` driving the inner ring through `resistance`, the outer ring grounded, from rest
// for `periods` periods at `points_per_period` (a transient analysis of the backend).
struct BridgeSettings {
  double resistance = 1e6;    // [Ω]
  double amplitude = 1.0;     // [V]
  double frequency = 1000.0;  // [Hz]
  int periods = 5;
  int points_per_period = 200;
};
struct BridgeSignal {
  std::vector<double> time, drive, bearing;  // [s], [V] source and inner ring (bearing) voltage
  // The bearing voltage's fundamental over the last period (Fourier projection), against
  // the drive's phase; and what the impedance predicts for the steady state, Z/(Z + R).
  double amplitude = 0.0, phase_deg = 0.0;
  double predicted_amplitude = 0.0, predicted_phase_deg = 0.0;
};

// An inverter drive across the bearing (docs/model.md, "Bearing currents"): the common-mode
// voltage on the motor's winding, the stray capacitances dividing it onto the shaft (the
// inner ring), the outer ring on the grounded frame, the other bearings of the machine as
// copies of this one's capacitance; each lubricated contact's film breaks down at
// breakdown_field·h_min (not below threshold_floor) and conducts through an arc.
struct DriveSettings {
  electrics::InverterDrive inverter;
  electrics::MotorCapacitances motor;
  int periods = 10;                      // switching periods simulated, from rest
  int points_per_period = 200;           // report times per period
  double breakdown_field = 15e6;         // [V/m] of the film (dielectric strength)
  double threshold_floor = 0.0;          // [V] the smallest threshold of a contact
  double arc_voltage = 0.0;              // [V]
  double arc_resistance = 1.0;           // [Ω]
  double extinction_current = 1e-3;      // [A]
  double harmful_current_density = 1e5;  // [A/m²] 0.1 A/mm²: damage starts above it
  bool breakdown = true;                 // false: the films hold (the divider alone)
  double recovery_time = 0.0;            // [s] a film holds this long after its arc
  bool inherit_charge = false;           // windows go on from the last one's end (DriveState)
};
// Where a drive transient ended: the time since the drive switched on, every node's voltage
// by name (the charges it leaves), and by film capacitor the arcs still burning (their
// sign) and the films still recovering (the time they are held for yet), from which the
// next window goes on (docs/model.md §14.5).
struct DriveState {
  double elapsed = 0.0;  // [s]
  std::map<std::string, double> voltages;
  std::map<std::string, int> burning;
  std::map<std::string, double> held_for;  // [s]
};
struct DriveDischarge {
  int ball = 0, race = 0;  // race as mechanics::RaceId
  double time = 0.0, duration = 0.0, voltage = 0.0, peak_current = 0.0, charge = 0.0, energy = 0.0;
  double current_density = 0.0;  // [A/m²] peak current over the Hertz contact area
  bool continued = false;        // the last window's arc burning on from this one's start
};
struct DriveSignal {
  std::vector<double> time, common_mode, bearing;  // [s], [V] winding and inner ring
  // [A] through the simulated bearing (inner to outer ring), the mean over each report
  // interval ending at time[k] (0 at k = 0): the charge the rotor node passes on to it, by
  // charge conservation at that node (docs/model.md §14.2). A discharge's own peak, far
  // shorter than an interval, is in its DriveDischarge.
  std::vector<double> bearing_current;
  double bearing_capacitance = 0.0;    // [F] C_b at the measurement frequency
  double bearing_voltage_ratio = 0.0;  // BVR, closed form for C_b
  // Before the first breakdown: the largest |v_bearing| over the largest |v_cm| (= BVR when
  // the films hold and their resistances are far above the drive's impedances).
  double measured_voltage_ratio = 0.0;
  std::vector<double> thresholds;  // [V] per gap (2·ball + race), NaN where no film
  // [V] the smallest bearing voltage at which a film breaks down, each ball's two contacts a
  // capacitive divider (a boundary contact a short); +inf when no film can break down.
  double critical_voltage = 0.0;
  std::vector<DriveDischarge> discharges;
  DriveState end;  // the state at the end of the transient
};

class BearingCircuit {
 public:
  // Dry contacts (the paper's): one element set per ball, as the conduction law builds it.
  BearingCircuit(int balls, std::unique_ptr<ConductionLaw> law,
                 std::unique_ptr<electrics::Backend> backend, SpotCalculator spots);
  // Lubricated contacts: per ball a node between two contacts, each a resistor in parallel
  // with a capacitor whose values follow the contact's regime (lubricated_contact); the law
  // gives the metallic part (contact_resistances). The probe carries 1 A DC and 1 A AC.
  BearingCircuit(int balls, std::unique_ptr<ConductionLaw> law,
                 std::unique_ptr<electrics::Backend> backend, SpotCalculator spots, FilmModel film);

  // One sample from the micro-contacts of the current mechanical state. Backend failures
  // throw electrics::BackendError naming the backend. Lubricated contacts need the
  // kinematics (entrainment speeds); dry ones ignore them.
  ElectricalSample sample(std::span<const mechanics::MicroContact> contacts, long long step,
                          double time);
  ElectricalSample sample(std::span<const mechanics::MicroContact> contacts,
                          const BearingKinematics& kinematics, long long step, double time);
  bool lubricated() const { return film_.has_value(); }
  // The contacts of the last lubricated sample, index 2·ball + race.
  const std::vector<LubricatedContact>& contacts() const { return film_contacts_; }

  const electrics::Network& network() const { return network_; }
  electrics::NodeId inner_node() const { return inner_; }
  const ConductionLaw& law() const { return *law_; }
  electrics::Backend& backend() { return *backend_; }
  const std::vector<BallSpots>& spots() const { return spots_; }
  // A standalone SPICE netlist of the network as last sampled; `ngspice -b` prints R (|Z|
  // and phase with lubricated contacts).
  std::string netlist(const std::string& title) const;
  // The network as last sampled under a measurement bridge, solved by `backend`'s transient
  // analysis (the sampling backend's own if null). The prediction needs a lubricated circuit's
  // impedance at the bridge's frequency, computed here by an AC solve.
  BridgeSignal bridge_transient(const BridgeSettings& bridge,
                                electrics::Backend* backend = nullptr) const;
  // The lubricated network as last sampled under the inverter drive (drive_transient.cpp):
  // from rest (the drive switching on), or going on from `from` (a window's end state: the
  // staircase from from->elapsed, every node that has a voltage there starting at it, the
  // others at 0 V).
  DriveSignal drive_transient(const DriveSettings& drive, electrics::Backend* backend = nullptr,
                              const DriveState* from = nullptr) const;

 private:
  int balls_;
  std::unique_ptr<ConductionLaw> law_;
  std::unique_ptr<electrics::Backend> backend_;
  SpotCalculator calculator_;
  electrics::Network network_;
  electrics::NodeId inner_ = 0;
  std::size_t probe_ = 0;  // the probe source's element index
  std::vector<BallSpots> spots_;
  electrics::DcSolution solution_;  // of the last solve, its storage reused by the next
  // Lubricated contacts: the model, per ball and race the resistor and capacitor indices
  // (2·ball + race), the contacts of the last sample and the loads' work array.
  std::optional<FilmModel> film_;
  std::vector<std::size_t> film_resistor_, film_capacitor_;
  std::vector<LubricatedContact> film_contacts_;
  std::vector<double> contact_load_;
  FilmGap inner_gap_, outer_gap_;  // outer_zone = gap: the races' gaps around the ellipse
  double critical_bearing_voltage(const std::vector<double>& thresholds) const;
  ElectricalSample sample_film(std::span<const mechanics::MicroContact> contacts,
                               const BearingKinematics& kinematics, long long step, double time);
};

// One-sided amplitude spectrum of a uniformly sampled signal: mean removed, Hann window,
// amplitudes corrected for the window's coherent gain (a sine of amplitude A reads A).
struct Spectrum {
  std::vector<double> frequency_hz, amplitude;
};
Spectrum amplitude_spectrum(std::span<const double> samples, double rate_hz);
// The `count` strongest local maxima above min_hz, strongest first.
std::vector<double> spectrum_peaks(const Spectrum& spectrum, int count, double min_hz = 0.0);

}  // namespace bearingsim::coupling
