// Benchmark: the cost of one electrical sample (micro-contacts → spots → network → R) with
// each backend, on the loads of a loaded 6208 (5 conducting balls, 3–4 spots per race).
// Build: cmake --build build --target bench_coupling; run: build/bin/bench_coupling
// [backend [samples]] (all three backends by default; a backend and a sample count make a
// short run to profile, e.g. `valgrind --tool=callgrind bench_coupling native 2000`).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "coupling/bearing_circuit.hpp"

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
}
