// `bearingsim static` on the rigid 6208 converges at every load, not only near the 6 kN it
// was built around: KINSOL's line search used to stop at contact kinks (300 N to 4 kN,
// docs/model.md §5.4). The independent check is the load balance Σ Q cos ψ = Fr (within
// the 1 % that the balls' fixed angles leave: their tangential forces are held there).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "commands/static.hpp"
#include "scene/scene.hpp"

namespace fs = std::filesystem;
using namespace bearingsim::app;
using nlohmann::json;

TEST(StaticLoads, RigidStaticConvergesAndBalancesFrom300NTo4kN) {
  for (const std::string stiffness : {"paper", "hertz3d"}) {
    for (double Fr : {300.0, 1000.0, 2000.0, 4000.0}) {
      const fs::path out =
          fs::temp_directory_path() / ("bearingsim_static_loads_" + std::to_string(getpid()));
      const json s = run_static(
          Scene::from_file(std::string(BEARINGSIM_TEST_DATA_DIR) + "/scenes/6208_rigid_static.toml",
                           {"contact.ball_race_stiffness=\"" + stiffness + "\"",
                            "load.Fr=" + std::to_string(-Fr)}),
          {out, true});
      fs::remove_all(out);
      EXPECT_EQ(s["status"], "complete") << stiffness << " at " << Fr << " N: " << s["solver"];
      const auto& l = s["load_distribution"];
      double vertical = 0.0;
      for (std::size_t b = 0; b < l["Q_N"].size(); ++b)
        vertical += l["Q_N"][b].get<double>() *
                    std::cos(l["psi_deg"][b].get<double>() * std::numbers::pi / 180.0);
      EXPECT_NEAR(vertical, Fr, 0.01 * Fr) << stiffness << " at " << Fr << " N";
    }
  }
}
