// `bearingsim compare DIR MEASURED.csv` (docs/measurements.md): a measured R(t), |Z|(t) or
// impedance spectrum |Z|(f) beside a run's, resampled onto one grid, with error figures
// (mean, RMS of the difference, relative errors) and the strongest spectral lines of both.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace bearingsim::app {

// A measurement file as read: a time series (time_s and resistance_ohm or impedance_ohm) or
// an impedance spectrum (frequency_hz, impedance_ohm and optionally phase_deg).
struct Measurement {
  enum class Kind { time_series, spectrum };
  Kind kind = Kind::time_series;
  std::string quantity;           // "resistance" or "impedance"
  std::vector<double> x;          // time [s] or frequency [Hz], strictly increasing
  std::vector<double> value;      // [Ω]
  std::vector<double> phase_deg;  // spectrum only; empty when the file has no phase column
};

// Reads MEASURED.csv (the format of docs/measurements.md). Throws SceneError (exit 2) with
// one line naming the file and the line or column at fault.
Measurement read_measurement_csv(const std::filesystem::path& path);

struct SpectralLine {
  double frequency_hz = 0.0, amplitude = 0.0;
};

// Both series on one grid and what their differences come to.
struct MeasurementComparison {
  Measurement::Kind kind = Measurement::Kind::time_series;
  std::string quantity, run_dataset;
  std::vector<double> x, simulated, measured;                   // the common grid, both on it
  std::vector<double> simulated_phase_deg, measured_phase_deg;  // spectrum only
  std::size_t left_out = 0;  // grid points where the run was open (R = inf): not compared
  double from = 0.0, to = 0.0, grid_rate_hz = 0.0;  // time series: the window and the grid's rate
  double mean_simulated = 0.0, mean_measured = 0.0;
  double std_simulated = 0.0, std_measured = 0.0;
  double mean_difference = 0.0;  // simulated − measured
  double rms_difference = 0.0;   // sqrt(mean((simulated − measured)²))
  double max_abs_difference = 0.0;
  double max_relative_difference = 0.0;   // max |simulated − measured| / |measured|
  double rms_relative_difference = 0.0;   // sqrt(mean(((simulated − measured) / measured)²))
  double rms_phase_difference_deg = 0.0;  // spectrum with a phase column
  double equivalent_resistance_ohm = 0.0, equivalent_capacitance_F = 0.0;  // spectrum
  double reference_frequency_hz = 0.0;                                     // spectrum
  double line_resolution_hz = 0.0;
  std::vector<SpectralLine> simulated_lines, measured_lines;  // strongest first
  std::vector<double> simulated_at_measured_lines;  // the run's amplitude at each measured line
  bool lines_computed = false;  // false with open samples in the window or too few points
};

struct MeasurementOptions {
  double from_s = -1.0;  // < 0: the run's electrical.statistics_from_s
  int lines = 5;
};

// The run folder DIR (results.h5 and summary.json) against the measurement. Throws
// SceneError naming DIR or MEASURED for what does not fit (no such series in the run, no
// overlap in time, a spectrum against a dry run).
MeasurementComparison compare_measurement(const std::filesystem::path& dir,
                                          const std::filesystem::path& csv,
                                          const Measurement& measured,
                                          const MeasurementOptions& options);

// The figures as comparison.json holds them (docs/measurements.md), series included.
nlohmann::json to_json(const MeasurementComparison& c, const std::string& dir,
                       const std::string& csv);

void print_measurement_comparison(std::ostream& out, const MeasurementComparison& c,
                                  const std::string& dir, const std::string& csv);

// The CLI's `compare DIR MEASURED.csv`: prints the figures and writes them to `out_path`
// (empty: DIR/comparison.json). 0 when written; throws SceneError (exit 2) for bad input.
int measurement_compare_command(const std::string& dir, const std::string& csv,
                                const std::string& out_path, const MeasurementOptions& options,
                                std::ostream& out, nlohmann::json* written = nullptr);

// Whether compare's second argument names a measurement (ends with .csv, any case).
bool is_measurement_file(const std::string& path);

}  // namespace bearingsim::app
