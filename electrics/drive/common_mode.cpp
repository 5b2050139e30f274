#include "electrics/drive/common_mode.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace bearingsim::electrics {

void InverterDrive::validate() const {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(what);
  };
  need(std::isfinite(dc_link_voltage) && dc_link_voltage > 0.0, "dc_link_voltage must be > 0");
  need(std::isfinite(switching_frequency) && switching_frequency > 0.0,
       "switching_frequency must be > 0");
  need(std::isfinite(rise_time) && rise_time > 0.0, "rise_time must be > 0");
  // Two edges of one leg within a period must not overlap: the shortest pulse is (1 − m)/2
  // of a period.
  need(rise_time < 0.5 / switching_frequency, "rise_time must be shorter than half a period");
  need(std::isfinite(modulation_index) && modulation_index >= 0.0 && modulation_index <= 1.0,
       "modulation_index must be in [0, 1]");
  need(std::isfinite(output_frequency) && output_frequency >= 0.0, "output_frequency must be >= 0");
}

namespace {

struct Edge {
  double start;  // [s] the ramp runs over [start, start + rise]
  double step;   // [V] the change of v_cm it makes
};

}  // namespace

Waveform common_mode_voltage(const InverterDrive& drive, double stop) {
  drive.validate();
  if (!(stop > 0.0)) throw std::invalid_argument("common_mode_voltage: stop must be > 0");
  const double period = 1.0 / drive.switching_frequency, rise = drive.rise_time;
  const double third = drive.dc_link_voltage / 3.0;
  std::vector<Edge> edges = {{0.0, -0.5 * drive.dc_link_voltage}};  // switching on
  for (long k = 0; double(k) * period < stop; ++k) {
    const double centre = (double(k) + 0.5) * period;
    for (int phase = 0; phase < 3; ++phase) {
      const double angle = 2.0 * std::numbers::pi * (drive.output_frequency * centre - phase / 3.0);
      const double duty = 0.5 * (1.0 + drive.modulation_index * std::sin(angle));
      const double half_on = 0.5 * duty * period;
      // Legs switch only after the drive is on: a pulse never starts before the first ramp
      // ends.
      const double on = std::max(centre - half_on, rise), off = centre + half_on;
      if (off - on <= 0.0) continue;  // d = 0: the leg stays low through the period
      edges.push_back({on, third});
      edges.push_back({off, -third});
    }
  }
  std::sort(edges.begin(), edges.end(),
            [](const Edge& a, const Edge& b) { return a.start < b.start; });
  // Corners: each ramp's start and end. v_cm there is the sum of every ramp's share.
  std::vector<double> corners;
  corners.reserve(2 * edges.size());
  for (const Edge& e : edges)
    for (double t : {e.start, e.start + rise})
      if (t <= stop) corners.push_back(t);
  if (corners.back() < stop) corners.push_back(stop);
  std::sort(corners.begin(), corners.end());
  corners.erase(std::unique(corners.begin(), corners.end(),
                            [rise](double a, double b) { return b - a < 1e-6 * rise; }),
                corners.end());
  std::vector<double> values;
  values.reserve(corners.size());
  double completed = 0.0;  // the steps of the ramps that ended before this corner
  std::size_t first_open = 0;
  for (double t : corners) {
    while (first_open < edges.size() && edges[first_open].start + rise <= t)
      completed += edges[first_open++].step;
    double v = completed;
    for (std::size_t i = first_open; i < edges.size() && edges[i].start < t; ++i)
      v += edges[i].step * (t - edges[i].start) / rise;
    values.push_back(v);
  }
  return Waveform::pwl(std::move(corners), std::move(values));
}

Waveform continued_common_mode_voltage(const InverterDrive& drive, double elapsed, double stop) {
  if (!(elapsed >= 0.0) || !std::isfinite(elapsed))
    throw std::invalid_argument("common_mode_voltage: elapsed must be >= 0");
  if (elapsed == 0.0) return common_mode_voltage(drive, stop);
  const Waveform whole = common_mode_voltage(drive, elapsed + stop);
  Element source{ElementKind::voltage_source, "V", 1, 0, 0.0, 0.0, 0.0, "", {}};
  source.waveform = whole;
  std::vector<double> times = {0.0}, values = {source_value_at(source, elapsed)};
  for (std::size_t k = 0; k < whole.times.size(); ++k)
    if (whole.times[k] > elapsed) {
      times.push_back(whole.times[k] - elapsed);
      values.push_back(whole.values[k]);
    }
  return Waveform::pwl(std::move(times), std::move(values));
}

void MotorCapacitances::validate() const {
  for (double c : {winding_rotor, winding_frame, rotor_frame})
    if (!(std::isfinite(c) && c > 0.0))
      throw std::invalid_argument("motor capacitances must be > 0");
  if (bearings < 1) throw std::invalid_argument("bearings must be >= 1");
}

double bearing_voltage_ratio(const MotorCapacitances& motor, double bearing_capacitance) {
  return motor.winding_rotor /
         (motor.winding_rotor + motor.rotor_frame + motor.bearings * bearing_capacitance);
}

std::size_t add_motor(Network& network, const MotorCapacitances& motor, const Waveform& drive,
                      const std::string& winding, const std::string& rotor) {
  motor.validate();
  const std::size_t source = network.add_voltage_source("Vcm", winding, "0", 0.0);
  network.set_waveform(source, drive);
  network.add_capacitor("Cwr", winding, rotor, motor.winding_rotor, "winding–rotor");
  network.add_capacitor("Cwf", winding, "0", motor.winding_frame, "winding–frame");
  network.add_capacitor("Crf", rotor, "0", motor.rotor_frame, "rotor–frame");
  return source;
}

}  // namespace bearingsim::electrics
