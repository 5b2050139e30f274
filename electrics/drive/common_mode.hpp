// An inverter-fed motor as the source of bearing voltages (docs/model.md, "Bearing currents"):
// the common-mode voltage of a two-level three-phase inverter with sinusoidal PWM, and the
// motor's stray capacitances that divide it onto the shaft.
#pragma once

#include <vector>

#include "electrics/network.hpp"

namespace bearingsim::electrics {

struct InverterDrive {
  double dc_link_voltage = 540.0;     // V_dc [V]
  double switching_frequency = 10e3;  // carrier frequency [Hz]
  double rise_time = 100e-9;          // of each switching edge [s]; < one carrier period
  double modulation_index = 0.9;      // m of the sinusoidal PWM, in [0, 1]
  double output_frequency = 50.0;     // fundamental of the phase voltages [Hz]
  void validate() const;              // throws std::invalid_argument naming the field
};

// The common-mode voltage v_cm = (v_a + v_b + v_c)/3 of the phase legs (each ±V_dc/2 about the
// DC link's midpoint) from t = 0 to `stop`, as a piecewise-linear waveform: a staircase of
// steps of V_dc/3 between ±V_dc/2, each edge a linear ramp over the rise time. Regular-sampled
// PWM on a triangular carrier: in carrier period k each leg is high for d·T centred in the
// period, d = (1 + m·sin(2π f₁ t_k − 2π p/3))/2 at the period's centre t_k. The staircase
// starts from rest: a ramp from 0 to −V_dc/2 over the first rise time (the drive switching
// on), since a transient starts with every source at 0.
Waveform common_mode_voltage(const InverterDrive& drive, double stop);
// The same staircase from `elapsed` s after the drive switched on to elapsed + stop, shifted
// to start at t = 0 (a drive that goes on: its value at 0 is where it was at `elapsed`).
Waveform continued_common_mode_voltage(const InverterDrive& drive, double elapsed, double stop);

// The motor's stray capacitances around its bearings: winding–rotor, winding–frame and
// rotor–frame [F] (the classical capacitive divider).
struct MotorCapacitances {
  double winding_rotor = 100e-12;
  double winding_frame = 5e-9;
  double rotor_frame = 1e-9;
  int bearings = 2;  // bearings in parallel between rotor and frame
  void validate() const;
};

// BVR = C_wr / (C_wr + C_rf + n·C_b): the share of the common-mode voltage on each bearing,
// n bearings of capacitance C_b each, the frame grounded (closed form of the divider).
double bearing_voltage_ratio(const MotorCapacitances& motor, double bearing_capacitance);

// Adds the drive and the motor to a network: a voltage source `name` from `winding` to ground
// carrying the common-mode waveform, C_wr from `winding` to `rotor`, C_wf from `winding` to
// ground and C_rf from `rotor` to ground. The bearings (from `rotor` to ground) are the
// caller's. Returns the source's element index.
std::size_t add_motor(Network& network, const MotorCapacitances& motor, const Waveform& drive,
                      const std::string& winding, const std::string& rotor);

}  // namespace bearingsim::electrics
