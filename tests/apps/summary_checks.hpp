// Helpers the app tests share for reading summaries.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>

namespace bearingsim::app::testing {

// Σ Q·cos ψ over the balls of a summary's load distribution (from the outer race's loads
// `Q_N`, or the inner race's `Q_inner_N`): equals |Fr| at static equilibrium.
inline double vertical_sum(const nlohmann::json& distribution, const char* race = "Q_N") {
  double sum = 0.0;
  for (std::size_t i = 0; i < distribution[race].size(); ++i)
    sum += distribution[race][i].get<double>() *
           std::cos(distribution["psi_deg"][i].get<double>() * std::numbers::pi / 180.0);
  return sum;
}

}  // namespace bearingsim::app::testing
