#include "commands/measurement.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <optional>

#include "commands/compare.hpp"
#include "coupling/bearing_circuit.hpp"
#include "output/h5file.hpp"
#include "output/json_file.hpp"
#include "scene/scene.hpp"

namespace bearingsim::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return std::string(s.substr(first, last - first + 1));
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trimmed(std::string_view(line).substr(start, comma - start)));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

std::optional<double> parse_number(const std::string& text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || text.empty()) return std::nullopt;
  return value;
}

// The columns a file may hold; others are ignored (docs/measurements.md).
struct Columns {
  int time = -1, frequency = -1, resistance = -1, impedance = -1, phase = -1;
};

Columns find_columns(const std::vector<std::string>& header, const std::string& where) {
  Columns c;
  for (int i = 0; i < int(header.size()); ++i) {
    std::string name = header[i];
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char ch) { return char(std::tolower(ch)); });
    int* slot = name == "time_s"           ? &c.time
                : name == "frequency_hz"   ? &c.frequency
                : name == "resistance_ohm" ? &c.resistance
                : name == "impedance_ohm"  ? &c.impedance
                : name == "phase_deg"      ? &c.phase
                                           : nullptr;
    if (slot == nullptr) continue;
    if (*slot >= 0) throw SceneError(where + ": column " + name + " given twice");
    *slot = i;
  }
  if (c.time >= 0 && c.frequency >= 0)
    throw SceneError(where +
                     ": both time_s and frequency_hz (a time series or a spectrum, not both)");
  if (c.time < 0 && c.frequency < 0)
    throw SceneError(where + ": the header names neither time_s nor frequency_hz");
  if (c.time >= 0 && (c.resistance >= 0) == (c.impedance >= 0))
    throw SceneError(where + ": a time series needs one of resistance_ohm, impedance_ohm");
  if (c.frequency >= 0 && c.impedance < 0)
    throw SceneError(where + ": a spectrum needs the column impedance_ohm");
  if (c.frequency >= 0 && c.resistance >= 0)
    throw SceneError(where +
                     ": a spectrum takes impedance_ohm (and phase_deg), not resistance_ohm");
  return c;
}

// What each column must hold; `previous` checks the abscissa increases.
void check_value(const std::string& where, const std::string& column, double v,
                 const std::optional<double>& previous) {
  if (!std::isfinite(v))
    throw SceneError(where + ", column " + column +
                     ": not a finite number (leave open-circuit rows out)");
  if ((column == "time_s" || column == "frequency_hz") && previous && !(v > *previous))
    throw SceneError(where + ", column " + column + ": must increase from row to row");
  if (column == "frequency_hz" && !(v > 0.0))
    throw SceneError(where + ", column " + column + ": must be > 0");
  if ((column == "resistance_ohm" || column == "impedance_ohm") && !(v >= 0.0))
    throw SceneError(where + ", column " + column + ": must be >= 0");
  if (column == "phase_deg" && !(v >= -180.0 && v <= 180.0))
    throw SceneError(where + ", column " + column + ": must lie in [-180, 180]");
}

double mean_of(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / double(v.size());
}

double std_of(const std::vector<double>& v) {
  const double m = mean_of(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return v.empty() ? 0.0 : std::sqrt(s / double(v.size()));
}

// The measured value at t, linearly between its samples (t inside its range).
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double t) {
  const auto it = std::lower_bound(x.begin(), x.end(), t);
  if (it == x.begin()) return y.front();
  if (it == x.end()) return y.back();
  const std::size_t j = std::size_t(it - x.begin());
  if (x[j] == t) return y[j];
  const double w = (t - x[j - 1]) / (x[j] - x[j - 1]);
  return y[j - 1] + w * (y[j] - y[j - 1]);
}

std::vector<SpectralLine> strongest_lines(const coupling::Spectrum& s, int count) {
  std::vector<SpectralLine> lines;
  for (double f : coupling::spectrum_peaks(s, count)) {
    const auto k = std::size_t(std::lower_bound(s.frequency_hz.begin(), s.frequency_hz.end(), f) -
                               s.frequency_hz.begin());
    lines.push_back({f, s.amplitude[k]});
  }
  return lines;
}

// Mean, RMS and the other figures of the two series on the grid (open points left out).
void difference_figures(MeasurementComparison& c) {
  std::vector<double> sim, meas;
  for (std::size_t i = 0; i < c.x.size(); ++i)
    if (std::isfinite(c.simulated[i])) {
      sim.push_back(c.simulated[i]);
      meas.push_back(c.measured[i]);
    }
  c.left_out = c.x.size() - sim.size();
  c.mean_simulated = mean_of(sim);
  c.mean_measured = mean_of(meas);
  c.std_simulated = std_of(sim);
  c.std_measured = std_of(meas);
  double sum = 0.0, squares = 0.0, relative_squares = 0.0;
  for (std::size_t i = 0; i < sim.size(); ++i) {
    const double d = sim[i] - meas[i];
    sum += d;
    squares += d * d;
    relative_squares += meas[i] != 0.0 ? (d / meas[i]) * (d / meas[i])
                                       : (d == 0.0 ? 0.0 : std::numeric_limits<double>::infinity());
    c.max_abs_difference = std::max(c.max_abs_difference, std::abs(d));
    c.max_relative_difference =
        std::max(c.max_relative_difference,
                 meas[i] != 0.0 ? std::abs(d) / std::abs(meas[i])
                                : (d == 0.0 ? 0.0 : std::numeric_limits<double>::infinity()));
  }
  c.mean_difference = sim.empty() ? 0.0 : sum / double(sim.size());
  c.rms_difference = sim.empty() ? 0.0 : std::sqrt(squares / double(sim.size()));
  c.rms_relative_difference = sim.empty() ? 0.0 : std::sqrt(relative_squares / double(sim.size()));
}

double relative_to(double value, double reference) {
  return reference != 0.0 ? value / std::abs(reference) : std::numeric_limits<double>::quiet_NaN();
}

json number_or_null(double v) {
  return std::isnan(v) ? json() : json(v);
}

// The run's R(t) or |Z|(t): its sample times and values.
std::pair<std::vector<double>, std::vector<double>> run_series(const fs::path& dir,
                                                               const std::string& quantity,
                                                               std::string& dataset) {
  const std::string where = "DIR = '" + dir.string() + "'";
  const fs::path h5 = dir / "results.h5";
  if (!fs::exists(h5)) throw SceneError(where + ": no results.h5");
  output::H5File file = output::H5File::open_read_only(h5);
  dataset = quantity == "impedance" ? "/observables/impedance" : "/observables/resistance";
  if (!file.is_group(dataset))
    throw SceneError(where + ": results.h5 has no " + dataset +
                     (quantity == "impedance" ? " (impedance_ohm needs a lubricated run)"
                                              : " (a run without electrical samples)"));
  const output::Series<double> s = file.read_double_series(dataset);
  std::vector<double> value(s.frames());
  const std::size_t stride = quantity == "impedance" ? 2 : 1;  // |Z|, phase
  for (std::size_t i = 0; i < s.frames(); ++i) value[i] = s.value.values[i * stride];
  return {s.time, value};
}

void compare_time_series(MeasurementComparison& c, const fs::path& dir, const std::string& csv,
                         const Measurement& m, const json& summary,
                         const MeasurementOptions& options) {
  auto [t, y] = run_series(dir, m.quantity, c.run_dataset);
  if (t.size() < 2)
    throw SceneError("DIR = '" + dir.string() + "': fewer than 2 electrical samples");
  const double dt_run = (t.back() - t.front()) / double(t.size() - 1);
  const double dt_measured = (m.x.back() - m.x.front()) / double(m.x.size() - 1);
  // The grid: every k-th run sample, k the measurement's spacing in run samples (at least 1),
  // so that the run is never interpolated and the measurement is not sampled finer than it is.
  const std::size_t k =
      std::max<std::size_t>(1, std::size_t(std::floor(dt_measured / dt_run + 1e-6)));
  double from = options.from_s;
  if (from < 0.0) {
    const json* s = summary.contains("electrical") ? &summary["electrical"] : nullptr;
    from = s && s->contains("statistics_from_s") && (*s)["statistics_from_s"].is_number()
               ? (*s)["statistics_from_s"].get<double>()
               : t.front();
  }
  from = std::max({from, m.x.front(), t.front()});
  const double to = std::min(m.x.back(), t.back());
  const double slack = 1e-9 * dt_run;
  std::size_t first = 0;
  while (first < t.size() && t[first] < from - slack) ++first;
  // Of the k run samples that could start the grid, the one nearest a measured time, so a
  // measurement taken at every k-th sample of the run is compared at its own times.
  double nearest = std::numeric_limits<double>::infinity();
  std::size_t start = first;
  for (std::size_t o = 0; o < k && first + o < t.size(); ++o) {
    const double ti = t[first + o];
    const auto it = std::lower_bound(m.x.begin(), m.x.end(), ti);
    double d = it == m.x.end() ? std::numeric_limits<double>::infinity() : *it - ti;
    if (it != m.x.begin()) d = std::min(d, ti - *(it - 1));
    if (d < nearest - slack) nearest = d, start = first + o;
  }
  first = start;
  for (std::size_t i = first; i < t.size() && t[i] <= to + slack; i += k) {
    c.x.push_back(t[i]);
    c.simulated.push_back(y[i]);
    c.measured.push_back(interpolate(m.x, m.value, std::clamp(t[i], m.x.front(), m.x.back())));
  }
  if (c.x.size() < 2)
    throw SceneError("MEASURED = '" + csv + "': its times [" + std::to_string(m.x.front()) + ", " +
                     std::to_string(m.x.back()) +
                     "] s overlap fewer than 2 of the run's samples from " + std::to_string(from) +
                     " s to " + std::to_string(t.back()) + " s");
  c.from = c.x.front();
  c.to = c.x.back();
  c.grid_rate_hz = 1.0 / (double(k) * dt_run);
  difference_figures(c);
  c.lines_computed = c.left_out == 0 && c.x.size() >= 8;
  if (!c.lines_computed) return;
  const auto sim = coupling::amplitude_spectrum(c.simulated, c.grid_rate_hz);
  const auto meas = coupling::amplitude_spectrum(c.measured, c.grid_rate_hz);
  c.line_resolution_hz = c.grid_rate_hz / double(c.x.size());
  c.simulated_lines = strongest_lines(sim, options.lines);
  c.measured_lines = strongest_lines(meas, options.lines);
  for (const SpectralLine& l : c.measured_lines) {
    const auto j = std::size_t(
        std::lower_bound(sim.frequency_hz.begin(), sim.frequency_hz.end(), l.frequency_hz) -
        sim.frequency_hz.begin());
    c.simulated_at_measured_lines.push_back(sim.amplitude[j]);
  }
}

// The run's impedance at its measurement frequency f0 as one parallel R–C (exact at f0),
// evaluated at the measured frequencies (docs/measurements.md).
void compare_spectrum(MeasurementComparison& c, const fs::path& dir, const Measurement& m,
                      const json& summary) {
  const std::string where = "DIR = '" + dir.string() + "'";
  const json e = summary.value("electrical", json::object());
  for (const char* key : {"impedance_ohm", "phase_deg", "measurement_frequency_hz"})
    if (!e.contains(key) || !e[key].is_number())
      throw SceneError(where + ": summary.json has no electrical." + key +
                       " (an impedance spectrum needs a lubricated run)");
  const double f0 = e["measurement_frequency_hz"].get<double>();
  const std::complex<double> z0 = std::polar(
      e["impedance_ohm"].get<double>(), e["phase_deg"].get<double>() * std::numbers::pi / 180.0);
  const std::complex<double> y0 = 1.0 / z0;
  const double G = y0.real(), C = y0.imag() / (2.0 * std::numbers::pi * f0);
  c.run_dataset = "summary.json electrical.{impedance_ohm,phase_deg} at measurement_frequency_hz";
  c.reference_frequency_hz = f0;
  c.equivalent_resistance_ohm = G > 0.0 ? 1.0 / G : std::numeric_limits<double>::infinity();
  c.equivalent_capacitance_F = C;
  double phase_squares = 0.0;
  for (std::size_t i = 0; i < m.x.size(); ++i) {
    const std::complex<double> z =
        1.0 / std::complex<double>(G, 2.0 * std::numbers::pi * m.x[i] * C);
    c.x.push_back(m.x[i]);
    c.simulated.push_back(std::abs(z));
    c.measured.push_back(m.value[i]);
    c.simulated_phase_deg.push_back(std::arg(z) * 180.0 / std::numbers::pi);
    if (!m.phase_deg.empty()) {
      c.measured_phase_deg.push_back(m.phase_deg[i]);
      const double d = c.simulated_phase_deg.back() - m.phase_deg[i];
      phase_squares += d * d;
    }
  }
  c.from = m.x.front();
  c.to = m.x.back();
  c.rms_phase_difference_deg =
      m.phase_deg.empty() ? 0.0 : std::sqrt(phase_squares / double(m.x.size()));
  difference_figures(c);
}

std::string g(double v, int digits = 6) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return text;
}

json lines_json(const std::vector<SpectralLine>& lines) {
  json out = json::array();
  for (const SpectralLine& l : lines)
    out.push_back({{"frequency_hz", l.frequency_hz}, {"amplitude", l.amplitude}});
  return out;
}

}  // namespace

Measurement read_measurement_csv(const fs::path& path) {
  const std::string file = "MEASURED = '" + path.string() + "'";
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw SceneError(file + ": no such file");
  std::ifstream in(path);
  if (!in) throw SceneError(file + ": cannot be read");
  Measurement m;
  std::vector<std::string> header;
  Columns columns;
  std::string line;
  std::optional<double> previous;
  for (int number = 1; std::getline(in, line); ++number) {
    if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a BOM
    const std::string text = trimmed(line);
    if (text.empty() || text[0] == '#') continue;
    const std::string where = file + ": line " + std::to_string(number);
    if (header.empty()) {
      header = split_fields(text);
      columns = find_columns(header, where + " (the header)");
      m.kind = columns.time >= 0 ? Measurement::Kind::time_series : Measurement::Kind::spectrum;
      m.quantity = columns.resistance >= 0 ? "resistance" : "impedance";
      continue;
    }
    const std::vector<std::string> fields = split_fields(text);
    if (fields.size() != header.size())
      throw SceneError(where + ": " + std::to_string(fields.size()) + " fields, the header has " +
                       std::to_string(header.size()));
    auto take = [&](int column, std::vector<double>& into, bool abscissa) {
      if (column < 0) return;
      const auto v = parse_number(fields[column]);
      if (!v)
        throw SceneError(where + ", column " + header[column] + ": '" + fields[column] +
                         "' is not a number");
      check_value(where, header[column], *v, abscissa ? previous : std::nullopt);
      into.push_back(*v);
      if (abscissa) previous = *v;
    };
    take(columns.time >= 0 ? columns.time : columns.frequency, m.x, true);
    take(columns.resistance >= 0 ? columns.resistance : columns.impedance, m.value, false);
    take(columns.phase, m.phase_deg, false);
  }
  if (header.empty()) throw SceneError(file + ": no header line (time_s or frequency_hz, ...)");
  if (m.x.size() < 2) throw SceneError(file + ": fewer than 2 rows of data");
  if (m.kind == Measurement::Kind::time_series) m.phase_deg.clear();
  return m;
}

MeasurementComparison compare_measurement(const fs::path& dir, const fs::path& csv,
                                          const Measurement& measured,
                                          const MeasurementOptions& options) {
  const json summary = read_summary(dir.string(), "DIR");
  MeasurementComparison c;
  c.kind = measured.kind;
  c.quantity = measured.quantity;
  if (measured.kind == Measurement::Kind::time_series)
    compare_time_series(c, dir, csv.string(), measured, summary, options);
  else
    compare_spectrum(c, dir, measured, summary);
  return c;
}

json to_json(const MeasurementComparison& c, const std::string& dir, const std::string& csv) {
  const bool spectrum = c.kind == Measurement::Kind::spectrum;
  json figures = {
      {"points", c.x.size()},
      {"left_out_open", c.left_out},
      {"mean_simulated_ohm", c.mean_simulated},
      {"mean_measured_ohm", c.mean_measured},
      {"std_simulated_ohm", c.std_simulated},
      {"std_measured_ohm", c.std_measured},
      {"mean_difference_ohm", c.mean_difference},
      {"relative_mean_difference", number_or_null(relative_to(c.mean_difference, c.mean_measured))},
      {"rms_difference_ohm", c.rms_difference},
      {"relative_rms_difference", number_or_null(relative_to(c.rms_difference, c.mean_measured))},
      {"max_abs_difference_ohm", c.max_abs_difference},
      {"max_relative_difference", c.max_relative_difference},
      {"rms_relative_difference", c.rms_relative_difference}};
  json out = {{"run", dir},
              {"measured", csv},
              {"kind", spectrum ? "spectrum" : "time_series"},
              {"quantity", c.quantity},
              {"run_dataset", c.run_dataset},
              {"figures", figures}};
  if (spectrum) {
    out["figures"]["rms_phase_difference_deg"] =
        c.measured_phase_deg.empty() ? json() : json(c.rms_phase_difference_deg);
    out["run_equivalent"] = {{"frequency_hz", c.reference_frequency_hz},
                             {"resistance_ohm", c.equivalent_resistance_ohm},
                             {"capacitance_F", c.equivalent_capacitance_F}};
    out["series"] = {{"frequency_hz", c.x},
                     {"simulated_ohm", c.simulated},
                     {"measured_ohm", c.measured},
                     {"simulated_phase_deg", c.simulated_phase_deg},
                     {"measured_phase_deg", c.measured_phase_deg}};
    return output::with_finite_numbers(out);
  }
  out["figures"]["from_s"] = c.from;
  out["figures"]["to_s"] = c.to;
  out["figures"]["grid_rate_hz"] = c.grid_rate_hz;
  json simulated = json::array();
  for (double v : c.simulated) simulated.push_back(std::isfinite(v) ? json(v) : json());
  out["series"] = {{"time_s", c.x}, {"simulated_ohm", simulated}, {"measured_ohm", c.measured}};
  out["lines"] = {{"computed", c.lines_computed},
                  {"resolution_hz", c.line_resolution_hz},
                  {"simulated", lines_json(c.simulated_lines)},
                  {"measured", lines_json(c.measured_lines)},
                  {"simulated_at_measured", c.simulated_at_measured_lines}};
  return output::with_finite_numbers(out);
}

void print_measurement_comparison(std::ostream& out, const MeasurementComparison& c,
                                  const std::string& dir, const std::string& csv) {
  const bool spectrum = c.kind == Measurement::Kind::spectrum;
  const std::string what = spectrum ? "|Z|(f)" : c.quantity == "impedance" ? "|Z|(t)" : "R(t)";
  out << "measured  " << csv << ": " << what << ", " << c.x.size() << " points compared\n";
  out << "run       " << dir << ": " << c.run_dataset << "\n";
  if (spectrum)
    out << "          as one parallel R-C, exact at " << g(c.reference_frequency_hz)
        << " Hz: R = " << g(c.equivalent_resistance_ohm)
        << " Ohm, C = " << g(c.equivalent_capacitance_F) << " F; from " << g(c.from) << " to "
        << g(c.to) << " Hz\n";
  else
    out << "          from " << g(c.from) << " to " << g(c.to) << " s at " << g(c.grid_rate_hz)
        << " Hz; " << c.left_out << " open samples of the run left out\n";
  char row[160];
  std::snprintf(row, sizeof row, "%-32s %16s %16s\n", "", "simulated", "measured");
  out << row;
  std::snprintf(row, sizeof row, "%-32s %16s %16s\n", "mean [Ohm]", g(c.mean_simulated).c_str(),
                g(c.mean_measured).c_str());
  out << row;
  std::snprintf(row, sizeof row, "%-32s %16s %16s\n", "standard deviation [Ohm]",
                g(c.std_simulated).c_str(), g(c.std_measured).c_str());
  out << row;
  auto figure = [&](const char* name, double v, double reference) {
    std::snprintf(row, sizeof row, "%-32s %16s   (%s of the measured mean)\n", name, g(v).c_str(),
                  g(100.0 * relative_to(v, reference), 3).append(" %").c_str());
    out << row;
  };
  figure("mean difference (sim - meas)", c.mean_difference, c.mean_measured);
  figure("RMS of the difference [Ohm]", c.rms_difference, c.mean_measured);
  std::snprintf(row, sizeof row, "%-32s %16s   (largest relative: %s)\n", "max |difference| [Ohm]",
                g(c.max_abs_difference).c_str(), g(c.max_relative_difference, 3).c_str());
  out << row;
  std::snprintf(row, sizeof row, "%-32s %16s\n", "RMS of (sim - meas)/meas",
                g(c.rms_relative_difference, 4).c_str());
  out << row;
  if (spectrum && !c.measured_phase_deg.empty()) {
    std::snprintf(row, sizeof row, "%-32s %16s\n", "RMS of the phase difference [deg]",
                  g(c.rms_phase_difference_deg).c_str());
    out << row;
  }
  if (spectrum) return;
  if (!c.lines_computed) {
    out << "spectral lines: not computed ("
        << (c.left_out ? "open samples in the window" : "fewer than 8 points") << ")\n";
    return;
  }
  out << "spectral lines, strongest first (resolution " << g(c.line_resolution_hz, 4) << " Hz):\n";
  std::snprintf(row, sizeof row, "  %-30s %-30s %s\n", "simulated [Hz, Ohm]", "measured [Hz, Ohm]",
                "simulated at the measured line");
  out << row;
  auto cell = [](const std::vector<SpectralLine>& l, std::size_t k) {
    return k < l.size() ? g(l[k].frequency_hz) + "  " + g(l[k].amplitude, 4) : std::string("-");
  };
  for (std::size_t i = 0; i < std::max(c.simulated_lines.size(), c.measured_lines.size()); ++i) {
    std::snprintf(row, sizeof row, "  %-30s %-30s %s\n", cell(c.simulated_lines, i).c_str(),
                  cell(c.measured_lines, i).c_str(),
                  i < c.simulated_at_measured_lines.size()
                      ? g(c.simulated_at_measured_lines[i], 4).c_str()
                      : "-");
    out << row;
  }
}

bool is_measurement_file(const std::string& path) {
  if (path.size() < 4) return false;
  std::string end = path.substr(path.size() - 4);
  std::transform(end.begin(), end.end(), end.begin(),
                 [](unsigned char ch) { return char(std::tolower(ch)); });
  return end == ".csv";
}

int measurement_compare_command(const std::string& dir, const std::string& csv,
                                const std::string& out_path, const MeasurementOptions& options,
                                std::ostream& out, nlohmann::json* written) {
  if (options.lines < 1 || options.lines > 100)
    throw SceneError("--lines: must be from 1 to 100 (got " + std::to_string(options.lines) + ")");
  if (!std::isfinite(options.from_s)) throw SceneError("--from: must be a finite time in seconds");
  const Measurement measured = read_measurement_csv(csv);
  const MeasurementComparison c = compare_measurement(dir, csv, measured, options);
  const fs::path target = out_path.empty() ? fs::path(dir) / "comparison.json" : fs::path(out_path);
  std::error_code ec;
  if (fs::is_directory(target, ec))
    throw SceneError("--out = '" + target.string() + "': a folder (name the JSON file)");
  const json figures = to_json(c, dir, csv);
  if (written != nullptr) *written = figures;
  try {
    output::write_json_atomically(target, figures);
  } catch (const std::exception& e) {
    throw SceneError("--out = '" + target.string() + "': " + e.what());
  }
  print_measurement_comparison(out, c, dir, csv);
  out << "written " << target.string() << "\n";
  return 0;
}

}  // namespace bearingsim::app
