// Time per solve of the typical bearing network, for each electrics backend: 9 balls in
// parallel between the inner ring and the grounded outer ring, 0.1 .. 10 ohm each, the
// pattern fixed and only the values changing from one sample to the next (as at 50 kHz in a
// run). Prints, per backend, the time of one solve_dc (network with its 1 A source already
// in it), of one resistance_between (what the coupling calls per sample: copy, probe,
// solve), and the worst relative error against 1/sum(1/R_k).
//
//   cmake --build build --target bench_electrics && build/bin/bench_electrics [seconds]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "electrics/backend.hpp"

namespace {

using namespace bearingsim::electrics;
using Clock = std::chrono::steady_clock;

constexpr int kBalls = 9;
constexpr int kSampleTable = 1024;  // precomputed value sets, cycled

struct Figures {
  double solve_dc_us = 0.0;
  double resistance_us = 0.0;
  double worst_relative_error = 0.0;
  long solves = 0;
};

// Runs `step(sample)` until `budget` has passed (at least 3 times); mean time in us.
template <class Step>
double time_per_call(double budget_seconds, long& calls, Step step) {
  calls = 0;
  const auto start = Clock::now();
  double elapsed = 0.0;
  while (calls < 3 || elapsed < budget_seconds) {
    step(calls++);
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  return 1e6 * elapsed / static_cast<double>(calls);
}

Figures measure(const std::string& backend_name, const std::vector<std::vector<double>>& table,
                double budget_seconds) {
  std::unique_ptr<Backend> backend = make_backend(backend_name);
  Network net;
  std::vector<std::size_t> balls;
  for (int k = 0; k < kBalls; ++k) {
    std::string name = "ball";
    name += std::to_string(k);
    balls.push_back(net.add_resistor(name, "inner", "0", 1.0, "inner to outer race"));
  }
  auto load = [&](long sample) {
    const std::vector<double>& values = table[static_cast<std::size_t>(sample) % table.size()];
    for (int k = 0; k < kBalls; ++k) net.set_value(balls[k], values[k]);
  };
  auto exact = [&](long sample) {
    double conductance = 0.0;
    for (double ohms : table[static_cast<std::size_t>(sample) % table.size()])
      conductance += 1.0 / ohms;
    return 1.0 / conductance;
  };

  Figures figures;
  long calls = 0;
  figures.resistance_us = time_per_call(budget_seconds, calls, [&](long sample) {
    load(sample);
    const double r = resistance_between(*backend, net, net.node("inner"), kGround);
    figures.worst_relative_error =
        std::max(figures.worst_relative_error, std::abs(r - exact(sample)) / exact(sample));
  });
  figures.solves = calls;

  Network driven = net;
  driven.add_current_source("probe", kGround, driven.node("inner"), 1.0);
  const NodeId inner = driven.node("inner");
  figures.solve_dc_us = time_per_call(budget_seconds, calls, [&](long sample) {
    const std::vector<double>& values = table[static_cast<std::size_t>(sample) % table.size()];
    for (int k = 0; k < kBalls; ++k) driven.set_value(balls[k], values[k]);
    const double r = backend->solve_dc(driven).voltage(inner);
    figures.worst_relative_error =
        std::max(figures.worst_relative_error, std::abs(r - exact(sample)) / exact(sample));
  });
  return figures;
}

}  // namespace

int main(int argc, char** argv) {
  const double budget_seconds = argc > 1 ? std::atof(argv[1]) : 1.0;
  std::mt19937_64 random(2024);
  std::uniform_real_distribution<double> decades(-1.0, 1.0);  // 0.1 .. 10 ohm, log-uniform
  std::vector<std::vector<double>> table(kSampleTable, std::vector<double>(kBalls));
  for (auto& values : table)
    for (double& v : values) v = std::pow(10.0, decades(random));

  std::printf("9-ball parallel network, values changing every sample (%.1f s per figure)\n",
              budget_seconds);
  std::printf("%-14s %16s %24s %14s %10s\n", "backend", "solve_dc [us]", "resistance_between [us]",
              "worst rel err", "samples");
  for (const std::string& name :
       {std::string("native"), std::string("ngspice"), std::string("ngspice-batch")}) {
    try {
      const Figures f = measure(name, table, budget_seconds);
      std::printf("%-14s %16.3f %24.3f %14.2e %10ld\n", name.c_str(), f.solve_dc_us,
                  f.resistance_us, f.worst_relative_error, f.solves);
    } catch (const std::exception& e) {
      std::printf("%-14s failed: %s\n", name.c_str(), e.what());
    }
  }
  return 0;
}
