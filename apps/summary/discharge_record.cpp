#include "summary/discharge_record.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <variant>

namespace bearingsim::app {

using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// {mean, min, max} of the finite values, null when there are none.
json spread(const std::vector<double>& values) {
  double sum = 0.0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
  std::size_t n = 0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    sum += v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    ++n;
  }
  if (n == 0) return nullptr;
  return {{"mean", sum / double(n)}, {"min", lo}, {"max", hi}};
}

// One dataset of a group: its values, its shape and its H5MD unit (docs/output.md, "H5MD";
// empty for a count, an index or a ratio).
struct Dataset {
  const char* name;
  std::variant<const std::vector<double>*, const std::vector<std::int64_t>*> values;
  output::Shape shape;
  const char* unit;
};

void write_datasets(output::H5File& file, const std::string& group,
                    const std::vector<Dataset>& datasets) {
  for (const Dataset& d : datasets) {
    const std::string path = group + "/" + d.name;
    std::visit([&](const auto* values) { file.write_dataset(path, *values, d.shape); }, d.values);
    if (*d.unit != '\0') file.set_attribute(path, "unit", d.unit);
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

DischargeRecord::DischargeRecord(const coupling::DriveSettings& settings, int balls, int stride,
                                 double from, double tolerance)
    : settings_(settings), balls_(balls), stride_(stride), from_(from - tolerance) {}

void DischargeRecord::on_sample(const coupling::BearingCircuit& circuit, double t) {
  if (t < from_) return;
  if (eligible_++ % stride_ == 0) solve_window(circuit, t);
}

bool DischargeRecord::divider_held(const coupling::DriveSignal& signal) const {
  return signal.discharges.empty() || signal.discharges.front().time > period();
}

void DischargeRecord::solve_window(const coupling::BearingCircuit& circuit, double t) {
  const auto start = std::chrono::steady_clock::now();
  try {
    // The chain of windows restarts from rest after a failed one (last_end_ empty then).
    std::optional<coupling::DriveState> previous;
    if (settings_.inherit_charge) previous.swap(last_end_);
    const coupling::DriveState* from = previous ? &*previous : nullptr;
    coupling::DriveSignal signal = circuit.drive_transient(settings_, nullptr, from);
    if (from || !divider_held(signal)) {
      // The films broke down within the first switching period, or the window went on from
      // the last one's charges: the divider is measured on one period from rest with the
      // films holding.
      coupling::DriveSettings divider = settings_;
      divider.breakdown = false;
      divider.periods = 1;
      signal.measured_voltage_ratio = circuit.drive_transient(divider).measured_voltage_ratio;
    }
    solve_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (settings_.inherit_charge) last_end_ = signal.end;
    add_window(t, signal, circuit.contacts(), from == nullptr);
  } catch (const std::exception& e) {
    solve_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    errors_.push_back("at t = " + std::to_string(t) + " s: " + e.what());
  }
}

void DischargeRecord::add_window(double t, const coupling::DriveSignal& signal,
                                 const std::vector<coupling::LubricatedContact>& contacts,
                                 bool from_rest) {
  if (time_.empty()) {
    time_ = signal.time;
    common_mode_ = signal.common_mode;  // the same staircase in every window
  }
  window_time_.push_back(t);
  bearing_capacitance_.push_back(signal.bearing_capacitance);
  bvr_closed_.push_back(signal.bearing_voltage_ratio);
  bvr_measured_.push_back(signal.measured_voltage_ratio);
  critical_voltage_.push_back(signal.critical_voltage);
  window_discharges_.push_back(
      std::int64_t(std::count_if(signal.discharges.begin(), signal.discharges.end(),
                                 [](const coupling::DriveDischarge& d) { return !d.continued; })));
  window_from_rest_.push_back(from_rest ? 1 : 0);
  const std::size_t n = 2 * std::size_t(balls_);
  for (std::size_t i = 0; i < n; ++i) {
    const bool has = i < contacts.size() && i < signal.thresholds.size();
    threshold_.push_back(has ? signal.thresholds[i] : kNaN);
    const bool loaded = has && contacts[i].load > 0.0;
    load_.push_back(loaded ? contacts[i].load : kNaN);
    speed_.push_back(loaded ? contacts[i].entrainment_speed : kNaN);
    film_minimum_.push_back(loaded ? contacts[i].film.minimum : kNaN);
  }
  bearing_voltage_.insert(bearing_voltage_.end(), signal.bearing.begin(), signal.bearing.end());
  bearing_current_.insert(bearing_current_.end(), signal.bearing_current.begin(),
                          signal.bearing_current.end());
  for (const coupling::DriveDischarge& d : signal.discharges) {
    if (d.continued)
      continue_discharge(d);
    else
      events_.push_back({t, from_rest, d});
  }
}

void DischargeRecord::continue_discharge(const coupling::DriveDischarge& d) {
  for (auto e = events_.rbegin(); e != events_.rend(); ++e) {
    if (e->d.ball != d.ball || e->d.race != d.race) continue;
    e->d.duration += d.duration;
    e->d.charge += d.charge;
    e->d.energy += d.energy;
    e->d.peak_current = std::max(e->d.peak_current, d.peak_current);
    e->d.current_density = std::max(e->d.current_density, d.current_density);
    return;
  }
}

void DischargeRecord::write(output::H5File& file) const {
  if (window_time_.empty()) return;
  const std::size_t w = window_time_.size(), z = std::size_t(balls_), p = time_.size();
  const std::string drive = "/observables/drive";
  write_datasets(file, drive,
                 {{"window_time", &window_time_, {w}, "s"},
                  {"bearing_capacitance", &bearing_capacitance_, {w}, "F"},
                  {"bvr_closed_form", &bvr_closed_, {w}, ""},
                  {"bvr_measured", &bvr_measured_, {w}, ""},
                  {"discharges", &window_discharges_, {w}, ""},
                  {"from_rest", &window_from_rest_, {w}, ""},
                  {"critical_voltage", &critical_voltage_, {w}, "V"},
                  {"threshold", &threshold_, {w, z, 2}, "V"},
                  {"contact_load", &load_, {w, z, 2}, "N"},
                  {"entrainment_speed", &speed_, {w, z, 2}, "m s-1"},
                  {"film_minimum", &film_minimum_, {w, z, 2}, "m"},
                  {"time", &time_, {p}, "s"},
                  {"common_mode", &common_mode_, {p}, "V"},
                  {"bearing_voltage", &bearing_voltage_, {w, p}, "V"},
                  {"bearing_current", &bearing_current_, {w, p}, "A"}});
  file.set_attribute(drive, "meaning",
                     "one inverter-drive transient per window (from rest where from_rest = 1, "
                     "else going on from the last window's end; on the network as "
                     "sampled at window_time): time [s] within the window, common_mode and "
                     "bearing_voltage [V] (winding and inner ring), bearing_current [A] (mean "
                     "over each report interval), per contact (columns race 0 = outer, 1 = "
                     "inner) threshold [V], contact_load [N], entrainment_speed [m/s], "
                     "film_minimum [m]; NaN where a contact has no film");
  file.set_attribute(drive, "periods", std::int64_t(settings_.periods));
  file.set_attribute(drive, "inherit_charge", std::int64_t(settings_.inherit_charge ? 1 : 0));
  file.set_attribute(drive, "recovery_time_s", settings_.recovery_time);
  file.set_attribute(drive, "switching_frequency_hz", settings_.inverter.switching_frequency);
  const std::size_t n = events_.size();
  std::vector<double> window(n), time(n), run_time(n), duration(n), voltage(n), peak(n), charge(n),
      energy(n), density(n);
  std::vector<std::int64_t> ball(n), race(n);
  for (std::size_t k = 0; k < n; ++k) {
    const coupling::DriveDischarge& d = events_[k].d;
    window[k] = events_[k].window_time;
    time[k] = d.time;
    run_time[k] = events_[k].window_time + d.time;
    duration[k] = d.duration;
    voltage[k] = d.voltage;
    peak[k] = d.peak_current;
    charge[k] = d.charge;
    energy[k] = d.energy;
    density[k] = d.current_density;
    ball[k] = d.ball;
    race[k] = d.race;
  }
  const std::string g = "/observables/discharges";
  write_datasets(file, g,
                 {{"window_time", &window, {n}, "s"},
                  {"time", &time, {n}, "s"},
                  {"run_time", &run_time, {n}, "s"},
                  {"duration", &duration, {n}, "s"},
                  {"ball", &ball, {n}, ""},
                  {"race", &race, {n}, ""},
                  {"voltage", &voltage, {n}, "V"},
                  {"peak_current", &peak, {n}, "A"},
                  {"charge", &charge, {n}, "C"},
                  {"energy", &energy, {n}, "J"},
                  {"current_density", &density, {n}, "A m-2"}});
  file.set_attribute(g, "meaning",
                     "one row per discharge: its window's time and its time within the window "
                     "[s] (run_time their sum), duration [s], ball, race (0 = outer, 1 = inner), "
                     "voltage at breakdown [V], peak current [A], charge [C], energy [J], "
                     "apparent current density (peak current over the Hertz area) [A/m^2]");
}

json DischargeRecord::summary() const {
  const double T = period(), windows = double(window_time_.size());
  const double simulated = windows * settings_.periods * T;
  std::vector<double> energy, charge, peak, density;
  std::size_t after_switch_on = 0, harmful = 0;
  for (const Event& e : events_) {
    energy.push_back(e.d.energy);
    charge.push_back(e.d.charge);
    peak.push_back(e.d.peak_current);
    density.push_back(e.d.current_density);
    if (e.d.time >= T || !e.from_rest) ++after_switch_on;
    if (e.d.current_density > settings_.harmful_current_density) ++harmful;
  }
  const double total_energy = std::accumulate(energy.begin(), energy.end(), 0.0);
  const double count = double(events_.size());
  double worst = 0.0, voltage = 0.0, current = 0.0;
  bool compared = false;
  for (std::size_t k = 0; k < bvr_measured_.size(); ++k)
    if (std::isfinite(bvr_measured_[k]) && bvr_closed_[k] > 0.0) {
      worst = std::max(worst, std::abs(bvr_measured_[k] / bvr_closed_[k] - 1.0));
      compared = true;
    }
  for (double v : bearing_voltage_) voltage = std::max(voltage, std::abs(v));
  for (double i : bearing_current_) current = std::max(current, std::abs(i));
  // The simulated time outside the windows' switch-on periods.
  const double switch_ons =
      double(std::accumulate(window_from_rest_.begin(), window_from_rest_.end(), std::int64_t(0)));
  const double steady = (windows * settings_.periods - switch_ons) * T;
  json energy_json = spread(energy);
  if (!energy.empty()) {
    energy_json["total"] = total_energy;
    energy_json["median"] = median(energy);
  }
  const electrics::InverterDrive& inv = settings_.inverter;
  const electrics::MotorCapacitances& m = settings_.motor;
  json s = {
      {"windows", window_time_.size()},
      {"window_periods", settings_.periods},
      {"simulated_s", simulated},
      {"count", events_.size()},
      {"rate_per_s", simulated > 0.0 ? json(count / simulated) : json(nullptr)},
      {"after_switch_on",
       {{"count", after_switch_on},
        {"rate_per_s", steady > 0.0 ? json(double(after_switch_on) / steady) : json(nullptr)}}},
      {"energy_J", energy_json},
      {"energy_per_s_W", simulated > 0.0 ? json(total_energy / simulated) : json(nullptr)},
      {"charge_C", spread(charge)},
      {"peak_current_A", spread(peak)},
      {"current_density_A_per_m2", spread(density)},
      {"harmful_current_density_A_per_m2", settings_.harmful_current_density},
      {"harmful_share", count > 0.0 ? json(double(harmful) / count) : json(nullptr)},
      {"threshold_V", spread(threshold_)},
      {"critical_voltage_V", spread(critical_voltage_)},
      {"film_minimum_m", spread(film_minimum_)},
      {"bearing_capacitance_F", spread(bearing_capacitance_)},
      {"bearing_voltage_ratio",
       {{"closed_form", spread(bvr_closed_)},
        {"measured", spread(bvr_measured_)},
        {"max_relative_difference", compared ? json(worst) : json(nullptr)}}},
      {"bearing_voltage_max_V", voltage},
      {"bearing_current_max_A", current},
      {"drive",
       {{"dc_link_voltage_V", inv.dc_link_voltage},
        {"switching_frequency_hz", inv.switching_frequency},
        {"rise_time_s", inv.rise_time},
        {"modulation_index", inv.modulation_index},
        {"output_frequency_hz", inv.output_frequency},
        {"winding_rotor_capacitance_F", m.winding_rotor},
        {"winding_frame_capacitance_F", m.winding_frame},
        {"rotor_frame_capacitance_F", m.rotor_frame},
        {"bearings", m.bearings},
        {"breakdown_field_V_per_m", settings_.breakdown_field},
        {"threshold_floor_V", settings_.threshold_floor},
        {"arc_voltage_V", settings_.arc_voltage},
        {"arc_resistance_ohm", settings_.arc_resistance},
        {"extinction_current_A", settings_.extinction_current},
        {"recovery_time_s", settings_.recovery_time},
        {"inherit_charge", settings_.inherit_charge}}},
      {"solve_s", solve_s_},
      {"errors", errors_.size()}};
  if (!errors_.empty()) s["error"] = errors_.front();
  return s;
}

}  // namespace bearingsim::app
