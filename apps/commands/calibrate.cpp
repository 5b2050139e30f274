#include "commands/calibrate.hpp"

#include <chrono>
#include <cstdio>

#include "mechanics/bonded/bonded_calibration.hpp"
#include "run/setup.hpp"

namespace bearingsim::app {

nlohmann::json run_calibration(const Scene& scene, int particles, bool quiet) {
  if (particles < 200) throw SceneError("calibrate: --particles must be at least 200");
  const RunPlan plan = plan_run(scene);
  mechanics::CalibrationOptions options;
  options.target_EM_Pa = plan.bearing.ring_material.youngs_modulus;
  options.target_nuM = plan.bearing.ring_material.poisson_ratio;
  options.particles = particles;
  options.seed = plan.outer_packing.seed;
  options.base.density = plan.bearing.ring_material.density;
  options.base.depth = plan.bearing.geometry.depth;
  const auto start = std::chrono::steady_clock::now();
  if (!quiet)
    std::fprintf(stderr, "bearingsim: calibrating on a %d-particle specimen (E = %g Pa, nu = %g)\n",
                 particles, options.target_EM_Pa, options.target_nuM);
  const mechanics::Packing specimen = mechanics::calibration_specimen(options, plan.packing_cache);
  const auto result = mechanics::calibrate_bonds(specimen, options);
  // The paper's pair on the same specimen.
  mechanics::BondedBodySettings paper = options.base;
  paper.youngs_modulus = 505e9;
  paper.radius_ratio = 0.5;
  const auto paper_test = mechanics::tensile_test(specimen, paper, options.test);
  nlohmann::json history = nlohmann::json::array();
  for (const auto& h : result.history)
    history.push_back({{"r_mu", h.r_mu}, {"EM_Pa", h.EM_Pa}, {"nuM", h.nuM}});
  return {
      {"EM_Pa", result.EM_Pa},
      {"nuM", result.nuM},
      {"E_mu_Pa", result.E_mu_Pa},
      {"r_mu", result.r_mu},
      {"converged", result.converged},
      {"tensile_tests", result.tests},
      {"target", {{"EM_Pa", options.target_EM_Pa}, {"nuM", options.target_nuM}}},
      {"specimen", {{"particles", specimen.size()}, {"seed", options.seed}, {"aspect_ratio", 2}}},
      {"paper_pair",
       {{"E_mu_Pa", 505e9}, {"r_mu", 0.5}, {"EM_Pa", paper_test.EM_Pa}, {"nuM", paper_test.nuM}}},
      {"history", history},
      {"wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
}

}  // namespace bearingsim::app
