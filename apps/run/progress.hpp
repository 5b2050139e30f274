// Progress of a long run on stderr: a bar with rate and ETA on a terminal, a plain line
// every few seconds otherwise (CI logs), nothing with --quiet.
#pragma once

#include <chrono>
#include <string>

namespace bearingsim::app {

class Progress {
 public:
  Progress(bool quiet, double line_interval_s);
  // fraction in [0, 1]; rate_text e.g. "5.2 Msteps/s".
  void update(double fraction, const std::string& rate_text);
  void finish();

 private:
  bool quiet_, terminal_;
  double line_interval_;
  std::chrono::steady_clock::time_point start_, last_;
  bool drawn_ = false;
};

}  // namespace bearingsim::app
