// Mean, RMS, standard deviation and range of a series, accumulated one value at a time
// (the summary's statistics of Qmax over frames and of R over samples).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace bearingsim::app {

struct RunningStats {
  long long count = 0;
  double sum = 0.0, sum_of_squares = 0.0;
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();

  void add(double v) {
    ++count;
    sum += v;
    sum_of_squares += v * v;
    min = std::min(min, v);
    max = std::max(max, v);
  }
  double mean() const { return count ? sum / double(count) : 0.0; }
  double rms() const { return count ? std::sqrt(sum_of_squares / double(count)) : 0.0; }
  double std_dev() const {
    const double m = mean();
    return count ? std::sqrt(std::max(0.0, sum_of_squares / double(count) - m * m)) : 0.0;
  }
};

}  // namespace bearingsim::app
