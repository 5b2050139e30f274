// Defects and abnormal loads in scenes: bad input refused with one line naming the key and
// nothing written (docs/keys.md, [[defects]]).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_helpers.hpp"

namespace fs = std::filesystem;
using bearingsim::app::testing::cli;
using bearingsim::app::testing::CliResult;
using bearingsim::app::testing::fresh_dir;

namespace {

fs::path scene_with(const std::string& name, const std::string& defects) {
  const fs::path dir = fresh_dir("defect_scene_" + name);
  fs::create_directories(dir);
  const fs::path file = dir / "scene.toml";
  std::ofstream(file) << "[rings]\nparticles = 3000\n[time]\nduration = 0.0002\ndt = 2e-8\n\n"
                      << defects;
  return file;
}

}  // namespace

TEST(Defects, BadInputExitsWithTwoNamingTheKey) {
  struct Case {
    std::string name, defects, key;
  };
  const std::vector<Case> cases = {
      {"outside", "[[defects]]\nkind = \"outer_race_spall\"\nangle_deg = 400.0\n",
       "defects[0].angle_deg"},
      {"wide", "[[defects]]\nkind = \"outer_race_spall\"\nwidth_m = 0.3\n", "defects[0].width_m"},
      {"deep", "[[defects]]\nkind = \"inner_race_spall\"\ndepth_m = 0.004\n", "defects[0].depth_m"},
      {"kind", "[[defects]]\nkind = \"dent\"\n", "defects[0].kind"},
      {"ball",
       "[[defects]]\nkind = \"outer_race_spall\"\n[[defects]]\nkind = \"ball_spall\"\nball = 9\n",
       "defects[1].ball"},
      {"key", "[[defects]]\nkind = \"outer_race_spall\"\nwidht_m = 1e-3\n", "defects[0].widht_m"},
      {"twice",
       "[[defects]]\nkind = \"ball_spall\"\nball = 2\n[[defects]]\nkind = \"ball_spall\"\nball = "
       "2\n",
       "defects[1].ball"},
      {"nokind", "[[defects]]\nwidth_m = 1e-3\n", "defects[0].kind"},
      // A crack breaks bonds: rigid rings have none.
      {"crack_rigid", "[[defects]]\nkind = \"crack\"\n", "defects[0].kind"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path out = fresh_dir("defect_bad_" + c.name);
    const CliResult r =
        cli("run " + scene_with(c.name, c.defects).string() + " --quiet --out " + out.string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.key), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  const fs::path out = fresh_dir("defect_bad_unbalance");
  for (const std::string set : {"load.unbalance=-1e-4", "load.table=[0.0,-6000.0]"}) {
    const CliResult r =
        cli("run --set " + set + " --set rings.particles=3000 --quiet --out " + out.string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(set.substr(0, set.find('='))), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}
