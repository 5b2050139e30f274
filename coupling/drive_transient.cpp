// The bearing under an inverter drive (BearingCircuit::drive_transient): the lubricated
// network as last sampled, the motor's capacitive divider around it, and a breakdown gap on
// every loaded film (docs/model.md, "Bearing currents").
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "coupling/bearing_circuit.hpp"

namespace bearingsim::coupling {

double BearingCircuit::critical_bearing_voltage(const std::vector<double>& thresholds) const {
  // At a fast edge a ball's films in series share its voltage as capacitors: film i carries
  // C_j/(C_i + C_j) of it, all of it when the other contact is metallic (boundary).
  double critical = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < thresholds.size(); ++i) {
    if (!std::isfinite(thresholds[i])) continue;
    const std::size_t j = i ^ 1;  // the ball's other contact
    const LubricatedContact& other = film_contacts_[j];
    const double ci = network_.element(film_capacitor_[i]).value;
    const double cj = network_.element(film_capacitor_[j]).value;
    const bool metallic = other.load > 0.0 && other.regime == Regime::boundary;
    const double share = metallic ? 1.0 : cj / (ci + cj);
    if (share > 0.0) critical = std::min(critical, thresholds[i] / share);
  }
  return critical;
}

DriveSignal BearingCircuit::drive_transient(const DriveSettings& drive, electrics::Backend* backend,
                                            const DriveState* from) const {
  if (!film_)
    throw std::invalid_argument("drive: a drive needs lubricated contacts (lubrication.model)");
  if (drive.periods < 1 || drive.points_per_period < 8 || !(drive.breakdown_field > 0.0))
    throw std::invalid_argument("drive: at least 1 period of 8 points and a breakdown field > 0");
  drive.inverter.validate();
  drive.motor.validate();
  electrics::Backend& solver = backend ? *backend : *backend_;
  const double f = film_->settings.measurement_frequency;
  DriveSignal out;
  // C_b: the bearing's capacitance at the measurement frequency, Im(1/Z)/ω.
  const std::complex<double> z = electrics::impedance_between(solver, network_, inner_, 0, f);
  out.bearing_capacitance =
      std::isfinite(z.real()) ? (1.0 / z).imag() / (2.0 * std::numbers::pi * f) : 0.0;
  out.bearing_voltage_ratio =
      electrics::bearing_voltage_ratio(drive.motor, out.bearing_capacitance);

  electrics::Network net = network_;
  net.set_value(probe_, 0.0);  // the probe is not part of the drive
  net.set_ac(probe_, 0.0, 0.0);
  const double period = 1.0 / drive.inverter.switching_frequency;
  electrics::TransientOptions options;
  options.step = period / drive.points_per_period;
  options.stop_time = period * drive.periods;
  // Volts of the DC link and amperes of the arcs: an absolute tolerance of a nanovolt (and a
  // nanoampere) is far below both, and above what the dense solves' rounding reaches at the
  // restarts (the default 1e-12 is not).
  options.absolute_tolerance = 1e-9;
  // ngspice's Newton test on the branch currents: the source passes (C_wf + C_wr)·(V_dc/3)/
  // t_rise at an edge (9 A in 6208_inverter.toml), and a nanoampere there is below what the
  // matrix of milliohm metallic contacts beside picofarad films holds, so ngspice cut its
  // step to 1e-20 s at the edges of shorted bearings (docs/model.md §14.3): a millionth of
  // the edge current (9 µA here; a discharge ends at drive.extinction_current, 1 mA).
  const double edge_current = (drive.motor.winding_frame + drive.motor.winding_rotor) *
                              drive.inverter.dc_link_voltage / 3.0 / drive.inverter.rise_time;
  options.current_tolerance = 1e-6 * edge_current;
  const double elapsed = from ? from->elapsed : 0.0;
  electrics::add_motor(
      net, drive.motor,
      electrics::continued_common_mode_voltage(drive.inverter, elapsed, options.stop_time),
      "winding", network_.node_name(inner_));
  if (drive.motor.bearings > 1 && out.bearing_capacitance > 0.0)
    net.add_capacitor("c_other_bearings", inner_, 0,
                      (drive.motor.bearings - 1) * out.bearing_capacitance,
                      "the machine's other bearings, each as this one");
  // A gap on every film that carries load: its threshold is the film's dielectric strength
  // over its thinnest part.
  out.thresholds.assign(film_contacts_.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<std::size_t> gap_contact;
  for (std::size_t i = 0; i < film_contacts_.size(); ++i) {
    const LubricatedContact& c = film_contacts_[i];
    if (!drive.breakdown || !(c.load > 0.0) || !(c.film.minimum > 0.0) ||
        !(network_.element(film_capacitor_[i]).value > 0.0))
      continue;
    electrics::BreakdownGap gap;
    gap.capacitor = network_.element(film_capacitor_[i]).name;
    gap.threshold_voltage = std::max(drive.breakdown_field * c.film.minimum, drive.threshold_floor);
    gap.arc_voltage = drive.arc_voltage;
    gap.arc_resistance = drive.arc_resistance;
    gap.extinction_current = drive.extinction_current;
    gap.recovery_time = drive.recovery_time;
    if (from) {  // the film as the last window left it (docs/model.md §14.5)
      if (const auto b = from->burning.find(gap.capacitor); b != from->burning.end())
        gap.burning_at_start = b->second;
      if (const auto h = from->held_for.find(gap.capacitor); h != from->held_for.end())
        gap.held_until = h->second;
    }
    out.thresholds[i] = gap.threshold_voltage;
    options.gaps.push_back(gap);
    gap_contact.push_back(i);
  }
  out.critical_voltage = critical_bearing_voltage(out.thresholds);
  if (from) {
    // Going on: the charges the last window left (docs/model.md §14.5).
    options.initial_voltages.assign(net.node_count(), 0.0);
    for (electrics::NodeId n = 1; n < net.node_count(); ++n) {
      const auto found = from->voltages.find(net.node_name(n));
      if (found != from->voltages.end()) options.initial_voltages[n] = found->second;
    }
  }
  const electrics::TransientSolution t = solver.solve_transient(net, options);
  out.end.elapsed = elapsed + options.stop_time;
  for (electrics::NodeId n = 1; n < net.node_count(); ++n)
    out.end.voltages[net.node_name(n)] = t.node_voltages.back()[n];
  for (std::size_t k = 0; k < t.gap_end.size() && k < options.gaps.size(); ++k) {
    const std::string& film = options.gaps[k].capacitor;
    if (t.gap_end[k].burning != 0) out.end.burning[film] = t.gap_end[k].burning;
    if (t.gap_end[k].held_until > options.stop_time)
      out.end.held_for[film] = t.gap_end[k].held_until - options.stop_time;
  }
  const electrics::NodeId winding = net.node("winding");
  const double first_breakdown =
      t.discharges.empty() ? options.stop_time : t.discharges.front().start;
  double max_cm = 0.0, max_bearing = 0.0;
  for (std::size_t k = 0; k < t.time.size(); ++k) {
    out.time.push_back(t.time[k]);
    out.common_mode.push_back(t.voltage(k, winding));
    out.bearing.push_back(t.voltage(k, inner_));
    if (t.time[k] < first_breakdown) {
      max_cm = std::max(max_cm, std::abs(out.common_mode.back()));
      max_bearing = std::max(max_bearing, std::abs(out.bearing.back()));
    }
  }
  out.measured_voltage_ratio = max_cm > 0.0 ? max_bearing / max_cm : 0.0;
  // The rotor node's charge balance: what C_wr brings in over an interval and C_rf and the
  // other bearings do not take went through this bearing (every capacitor linear).
  const double c_rest =
      drive.motor.rotor_frame +
      (drive.motor.bearings > 1 ? (drive.motor.bearings - 1) * out.bearing_capacitance : 0.0);
  out.bearing_current.assign(out.time.size(), 0.0);
  for (std::size_t k = 1; k < out.time.size(); ++k) {
    const double dv_rotor = out.bearing[k] - out.bearing[k - 1];
    const double dv_wr = out.common_mode[k] - out.common_mode[k - 1] - dv_rotor;
    out.bearing_current[k] =
        (drive.motor.winding_rotor * dv_wr - c_rest * dv_rotor) / (out.time[k] - out.time[k - 1]);
  }
  for (const electrics::Discharge& d : t.discharges) {
    const std::size_t i = gap_contact[d.gap];
    DriveDischarge e;
    e.ball = int(i / 2);
    e.race = int(i % 2);
    e.time = d.start;
    e.duration = d.end - d.start;
    e.voltage = d.voltage;
    e.peak_current = d.peak_current;
    e.charge = d.charge;
    e.energy = d.energy;
    const double area = film_contacts_[i].hertz_area;
    e.current_density = area > 0.0 ? d.peak_current / area : 0.0;
    e.continued = d.continued;
    out.discharges.push_back(e);
  }
  return out;
}

}  // namespace bearingsim::coupling
