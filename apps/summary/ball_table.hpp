// Per-ball values as the summary holds them: balls sorted by their angle ψ.
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <numeric>
#include <vector>

namespace bearingsim::app {

// The ball indices in increasing ψ.
inline std::vector<int> balls_by_psi(const std::vector<double>& psi) {
  std::vector<int> order(psi.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return psi[a] < psi[b]; });
  return order;
}

// values[order[0]], values[order[1]], ... as a JSON array, each scaled by `scale`.
inline nlohmann::json in_order(const std::vector<int>& order, const std::vector<double>& values,
                               double scale = 1.0) {
  nlohmann::json out = nlohmann::json::array();
  for (int b : order) out.push_back(values[std::size_t(b)] * scale);
  return out;
}

}  // namespace bearingsim::app
