// Benchmark: the cost of one electrical sample (micro-contacts → spots → network → R) with
// each backend, on the loads of a loaded 6208 (5 conducting balls, 3–4 spots per race); then
// the same with lubricated contacts (ISO VG 68 at 500 rad/s: films, a DC and an AC solve).
// Build: cmake --build build --target bench_coupling; run: build/bin/bench_coupling
// [backend [samples]] (all three backends by default; a backend and a sample count make a
// short run to profile, e.g. `valgrind --tool=callgrind bench_coupling native 2000`).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "coupling/bearing_circuit.hpp"
#include "rolling_6208.hpp"

using namespace bearingsim;

int main(int argc, char** argv) {
  const mechanics::Material steel{"steel", 210e9, 0.3, 7800, 5.8e7};
  const std::vector<double> radii(20000, 1.08e-4);
  const double loads[9] = {3070, 2050, 270, 0, 0, 0, 0, 50, 1700};
  std::vector<mechanics::MicroContact> base;
  for (int b = 0; b < 9; ++b)
    for (int k = 0; loads[b] > 0 && k < 4; ++k) {
      base.push_back({b, mechanics::inner_race, 100 * b + k, loads[b] * (0.1 + 0.1 * k)});
      base.push_back({b, mechanics::outer_race, 100 * b + k, loads[b] * (0.4 - 0.1 * k)});
    }
  std::printf("%-14s %12s %14s\n", "backend", "samples", "us per sample");
  std::vector<std::string> names = {"native", "ngspice", "ngspice-batch"};
  if (argc > 1) names = {argv[1]};
  const int forced_samples = argc > 2 ? std::atoi(argv[2]) : 0;
  for (const std::string& name : names) {
    coupling::BearingCircuit circuit(
        9, coupling::make_conduction_law("paper", {5.8e7, 0.0063, std::numbers::pi}),
        electrics::make_backend(name),
        coupling::SpotCalculator(0.0063, steel, steel, radii, radii));
    const int samples = forced_samples > 0  ? forced_samples
                        : name == "native"  ? 200000
                        : name == "ngspice" ? 2000
                                            : 50;
    std::vector<mechanics::MicroContact> contacts = base;
    double sink = 0.0;
    circuit.sample(contacts, 0, 0.0);  // warm-up: pattern analysis, simulator start
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < samples; ++i) {
      // Loads change every sample, as in a run (values change, the pattern does not).
      for (auto& c : contacts) c.normal_force *= (i % 2 ? 1.001 : 0.999);
      sink += circuit.sample(contacts, i, 0.0).resistance;
    }
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
        samples;
    std::printf("%-14s %12d %14.2f   (R ~ %.4g ohm)\n", name.c_str(), samples, us, sink / samples);
  }

  // The conduction laws on the native backend, interleaved (paper, hertz_constriction, paper,
  // ...) so that a loaded machine's drift falls on both alike; the median round of each.
  {
    const mechanics::Material steel_52100{"steel_52100", 210e9, 0.3, 7810, 4.57e6};
    coupling::ConductionParameters physical{4.57e6, 0.0063, std::numbers::pi};
    const double modulus = coupling::reduced_modulus(steel_52100, steel_52100);
    physical.inner_contact = coupling::race_contact_geometry(0.0063, 0.024, +1, 0.52, modulus);
    physical.outer_contact = coupling::race_contact_geometry(0.0063, 0.0366, -1, 0.52, modulus);
    const int samples = forced_samples > 0 ? forced_samples : 50000, rounds = 7;
    std::vector<double> times[2];
    const char* laws[2] = {"paper", "hertz_constriction"};
    double resistance[2] = {0.0, 0.0};
    for (int round = 0; round < rounds; ++round)
      for (int l = 0; l < 2; ++l) {
        coupling::BearingCircuit circuit(
            9,
            coupling::make_conduction_law(
                laws[l], l == 0 ? coupling::ConductionParameters{5.8e7, 0.0063, std::numbers::pi}
                                : physical),
            electrics::make_backend("native"),
            coupling::SpotCalculator(0.0063, steel, steel, radii, radii));
        std::vector<mechanics::MicroContact> contacts = base;
        double sink = 0.0;
        circuit.sample(contacts, 0, 0.0);
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < samples; ++i) {
          for (auto& c : contacts) c.normal_force *= (i % 2 ? 1.001 : 0.999);
          sink += circuit.sample(contacts, i, 0.0).resistance;
        }
        times[l].push_back(
            std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0)
                .count() /
            samples);
        resistance[l] = sink / samples;
      }
    for (int l = 0; l < 2; ++l) {
      std::sort(times[l].begin(), times[l].end());
      std::printf("%-14s %12d %14.2f   (law %s, median of %d interleaved rounds; R ~ %.4g ohm)\n",
                  "native", samples, times[l][rounds / 2], laws[l], rounds, resistance[l]);
    }
  }

  // Lubricated: the balls in pure rolling at 500 rad/s on the pitch circle.
  const bench::Rolling6208 rolling;
  const coupling::BearingKinematics kinematics = rolling.kinematics();
  coupling::FilmModel film = bench::Rolling6208::film(0.0588, steel);
  for (const std::string& name : names)
    for (const auto zone : {coupling::OuterZone::factor, coupling::OuterZone::gap}) {
      film.settings.outer_zone = zone;
      coupling::BearingCircuit circuit(
          9, coupling::make_conduction_law("paper", {5.8e7, 0.0063, std::numbers::pi}),
          electrics::make_backend(name),
          coupling::SpotCalculator(0.0063, steel, steel, radii, radii), film);
      const int samples = forced_samples > 0  ? forced_samples
                          : name == "native"  ? 50000
                          : name == "ngspice" ? 1000
                                              : 20;
      std::vector<mechanics::MicroContact> contacts = base;
      double sink = 0.0;
      circuit.sample(contacts, kinematics, 0, 0.0);
      const auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < samples; ++i) {
        for (auto& c : contacts) c.normal_force *= (i % 2 ? 1.001 : 0.999);
        sink += std::abs(circuit.sample(contacts, kinematics, i, 0.0).impedance);
      }
      const double us =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
          samples;
      std::printf("%-14s %12d %14.2f   (|Z| ~ %.4g ohm at 1 kHz, lubricated, outer zone %s)\n",
                  name.c_str(), samples, us, sink / samples,
                  zone == coupling::OuterZone::gap ? "gap" : "factor");
    }
}
