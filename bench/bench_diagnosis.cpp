// The diagnosis's own cost (docs/performance.md, "The diagnosis"): diagnose() and
// diagnose_against_baseline() on a resistance record of the run's length at 50 kHz (a
// two-level signal at BPFO in noise, with contact losses at BPFI), against which the
// run's loop time is compared. Usage: bench_diagnosis [seconds of signal] [repeats]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <vector>

#include "diagnosis/diagnosis.hpp"

namespace {

std::vector<double> record(std::size_t n, unsigned seed, bool spall) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(n);
  const double rate = 50e3, bpfo = 283.6, bpfi = 432.6;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = double(i) / rate;
    const bool more = std::sin(2 * std::numbers::pi * bpfo * t) > 0.0;
    x[i] = (more ? 62.0 : 68.0) + (more ? 1.5 : 0.8) * g(gen);
    if (spall && std::fmod(t * bpfi, 1.0) < 0.07) x[i] += 15.0;
  }
  return x;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 0.1;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 20;
  const auto n = std::size_t(seconds * 50e3);
  const std::vector<double> run = record(n, 1, true), base = record(n, 2, false);
  const bearingsim::diagnosis::BearingFrequencies f{79.577, 31.51, 283.6, 432.6, 183.1};
  using Clock = std::chrono::steady_clock;
  double plain = 0.0, against = 0.0;
  std::size_t found = 0;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = Clock::now();
    found += bearingsim::diagnosis::diagnose(run, 50e3, f).lines.size();
    auto t1 = Clock::now();
    found += bearingsim::diagnosis::diagnose_against_baseline(run, base, 50e3, f).detected.size();
    auto t2 = Clock::now();
    plain += std::chrono::duration<double>(t1 - t0).count();
    against += std::chrono::duration<double>(t2 - t1).count();
  }
  std::printf("%zu samples: diagnose %.2f ms, against a baseline %.2f ms (mean of %d; %zu)\n", n,
              1e3 * plain / repeats, 1e3 * against / repeats, repeats, found);
  return 0;
}
