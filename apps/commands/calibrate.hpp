// `bearingsim calibrate`: the virtual tensile test that finds the cohesive beams' (Eµ, rµ)
// giving the ring material's E and ν (docs/model.md §3.6), and where the paper's pair lands.
#pragma once

#include <nlohmann/json.hpp>

#include "scene/scene.hpp"

namespace bearingsim::app {

// Targets from the scene's ring material (materials.rings), specimen seed from rings.seed.
nlohmann::json run_calibration(const Scene& scene, int particles, bool quiet);

}  // namespace bearingsim::app
