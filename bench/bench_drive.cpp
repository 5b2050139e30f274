// Benchmark: one inverter-drive transient (docs/model.md §14) on the 9-ball lubricated
// network of a loaded 6208 at 500 rad/s (the loads of bench_coupling: 5 loaded balls, films
// from Hamrock–Dowson), the drive of data/scenes/6208_inverter.toml (540 V, 10 kHz, 200
// points per period, 15 V/µm); `periods` switching periods per transient.
// Build: cmake --build build --target bench_drive; run: build/bin/bench_drive [backend
// [periods [rounds]]] (native, 10 periods, 5 rounds by default). For instruction counts:
// `valgrind --tool=callgrind build/bin/bench_drive native 10 1`.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "coupling/bearing_circuit.hpp"
#include "rolling_6208.hpp"

using namespace bearingsim;

int main(int argc, char** argv) {
  const std::string backend = argc > 1 ? argv[1] : "native";
  const int periods = argc > 2 ? std::atoi(argv[2]) : 10;
  const int rounds = argc > 3 ? std::atoi(argv[3]) : 5;
  const mechanics::Material steel{"steel", 210e9, 0.3, 7800, 5.8e7};
  const std::vector<double> radii(20000, 1.08e-4);
  const double loads[9] = {3070, 2050, 270, 0, 0, 0, 0, 50, 1700};
  std::vector<mechanics::MicroContact> contacts;
  for (int b = 0; b < 9; ++b)
    for (int k = 0; loads[b] > 0 && k < 4; ++k) {
      contacts.push_back({b, mechanics::inner_race, 100 * b + k, loads[b] * (0.1 + 0.1 * k)});
      contacts.push_back({b, mechanics::outer_race, 100 * b + k, loads[b] * (0.4 - 0.1 * k)});
    }
  const bench::Rolling6208 rolling;
  const coupling::BearingKinematics kinematics = rolling.kinematics();
  coupling::FilmModel film = bench::Rolling6208::film(0.0196, steel);  // the scene's warm oil
  coupling::BearingCircuit circuit(
      9, coupling::make_conduction_law("paper", {5.8e7, 0.0063, std::numbers::pi}),
      electrics::make_backend(backend),
      coupling::SpotCalculator(0.0063, steel, steel, radii, radii), film);
  circuit.sample(contacts, kinematics, 0, 0.0);
  coupling::DriveSettings drive;
  drive.periods = periods;
  std::vector<double> seconds;
  std::size_t discharges = 0;
  for (int r = 0; r < rounds; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const coupling::DriveSignal s = circuit.drive_transient(drive);
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    discharges = s.discharges.size();
  }
  std::sort(seconds.begin(), seconds.end());
  std::printf("%s: %d periods, %zu discharges: %.3f s (median of %d; min %.3f, max %.3f)\n",
              backend.c_str(), periods, discharges, seconds[seconds.size() / 2], rounds,
              seconds.front(), seconds.back());
}
