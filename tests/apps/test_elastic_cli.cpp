// The elastic-ring scenes through the CLI: bad elastic keys are refused with exit 2 and
// one line; a short coarse elastic run writes the particle fields (positions,
// displacements, stress, von Mises) into results.h5, an XDMF file that points at them, and
// the summary's elastic section.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "cli_helpers.hpp"
#include "output/h5file.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

using bearingsim::app::testing::cli;
using bearingsim::app::testing::CliResult;
using bearingsim::app::testing::fresh_dir;

namespace {

const std::string kScene =
    std::string(BEARINGSIM_TEST_DATA_DIR) + "/scenes/6208_elastic_static.toml";
// Coarse (1,500 ring particles), short, one thread.
const std::string kSmall =
    "--set rings.particles=1500 --set rings.threads=1 --set time.duration=0.00004 "
    "--set time.dt=2e-8 --set output.interval=0.00002 --set load.ramp=0.00002 --quiet";

}  // namespace

TEST(ElasticCli, BadElasticKeysExitWithTwoAndOneLine) {
  const fs::path out = fresh_dir("bad");
  for (const std::string set :
       {"rings.bond_radius_ratio=1.5", "rings.bond_youngs_modulus=-1", "housing.thickness=-0.001",
        "housing.clamp_half_width=0", "rings.mode=\"soft\"", "housing.clamp_centres=[\"a\"]",
        "time.dt=1e-7"}) {
    SCOPED_TRACE(set);
    const CliResult r =
        cli("run " + kScene + " " + kSmall + " --set " + set + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out / "summary.json"));
  }
  // The stress field needs elastic rings.
  const CliResult rigid =
      cli("run --set effects.stress=true --set rings.particles=3000 --quiet --out " + out.string());
  EXPECT_EQ(rigid.code, 2) << rigid.err;
  EXPECT_NE(rigid.err.find("effects.stress"), std::string::npos) << rigid.err;
}

// Elastic rings have a direct static solver too (docs/model.md §5.6): `bearingsim static`
// converges and its balls carry the load (Σ Q cos ψ = Fr within the 2 % the settled DEM is
// held to), and a run can start from that equilibrium.
TEST(ElasticCli, StaticSolvesAndARunStartsFromTheEquilibrium) {
  const fs::path out = fresh_dir("static");
  const CliResult r = cli("static " + kScene + " " + kSmall + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out / "summary.json");
  const json s = json::parse(in);
  EXPECT_EQ(s["status"], "complete");
  const json& l = s["load_distribution"];
  double vertical = 0.0;
  for (std::size_t b = 0; b < l["Q_N"].size(); ++b)
    vertical += l["Q_N"][b].get<double>() * std::cos(l["psi_deg"][b].get<double>() * M_PI / 180.0);
  EXPECT_NEAR(vertical, 6000.0, 0.02 * 6000.0);
  const fs::path run = fresh_dir("from_equilibrium");
  const CliResult e = cli("run " + kScene + " " + kSmall +
                          " --set time.initial_state=\"equilibrium\" --out " + run.string());
  ASSERT_EQ(e.code, 0) << e.err;
  std::ifstream in2(run / "summary.json");
  const json t = json::parse(in2);
  EXPECT_EQ(t["time"]["initial_state"]["kind"], "equilibrium");
}

TEST(ElasticCli, RunWritesParticleFieldsAndXdmf) {
  const fs::path out = fresh_dir("run");
  const CliResult r = cli("run " + kScene + " " + kSmall + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out / "summary.json");
  const json s = json::parse(in);
  EXPECT_EQ(s["scene"]["rings"], "elastic");
  EXPECT_GT(s["elements"]["housing_particles"].get<int>(), 0);
  EXPECT_GT(s["elements"]["clamped_particles"].get<int>(), 0);
  EXPECT_EQ(s["elements"]["total"].get<int>(), 19 + s["elements"]["ring_particles"].get<int>() +
                                                   s["elements"]["housing_particles"].get<int>());
  ASSERT_TRUE(s.contains("elastic"));
  EXPECT_GT(s["elastic"]["bonds"].get<int>(), 0);
  EXPECT_TRUE(s["elastic"]["stress"].contains("outer_ring"));
  EXPECT_GT(s["elastic"]["stress"]["outer_ring"]["max_von_mises_Pa"].get<double>(), 0.0);
  EXPECT_EQ(s["output"]["xdmf"], "results.xdmf");

  auto f = bearingsim::output::H5File::open_read_only(out / "results.h5");
  const std::size_t frames = s["output"]["frames"].get<std::size_t>();
  std::set<std::string> referenced;
  for (const std::string part : {"outer_ring", "inner_ring", "housing"}) {
    const std::string g = "/particles/" + part;
    const std::size_t n = f.dataset_shape(g + "/radius")[0];
    EXPECT_EQ(f.dataset_shape(g + "/current_position/value"),
              (bearingsim::output::Shape{frames, n, 2}));
    EXPECT_EQ(f.dataset_shape(g + "/displacement/value"),
              (bearingsim::output::Shape{frames, n, 2}));
    EXPECT_EQ(f.dataset_shape(g + "/stress/value"), (bearingsim::output::Shape{frames, n, 3}));
    const auto vm = f.read_double_series(g + "/von_mises");
    ASSERT_EQ(vm.value.shape, (bearingsim::output::Shape{frames, n}));
    double vmax = 0.0;
    for (double v : vm.value.values) {
      EXPECT_TRUE(std::isfinite(v));
      vmax = std::max(vmax, v);
    }
    EXPECT_GT(vmax, 0.0) << part;
  }
  // Every HDF5 path the XDMF file names exists, and it has one time per frame.
  std::ifstream xin(out / "results.xdmf");
  ASSERT_TRUE(xin);
  const std::string xdmf((std::istreambuf_iterator<char>(xin)), {});
  const std::regex path_re("results\\.h5:(/[A-Za-z_/]+)");
  for (auto it = std::sregex_iterator(xdmf.begin(), xdmf.end(), path_re);
       it != std::sregex_iterator(); ++it)
    referenced.insert((*it)[1]);
  EXPECT_GE(referenced.size(), 12u);
  for (const std::string& p : referenced) EXPECT_TRUE(f.is_dataset(p)) << p;
  std::size_t times = 0;
  for (std::size_t pos = 0; (pos = xdmf.find("<Time Value=", pos)) != std::string::npos; ++pos)
    ++times;
  EXPECT_EQ(times, frames);
}
