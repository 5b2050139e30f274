// Lubricated contacts end to end (lubrication.model = "film"): the 6208 at 6 kN in full
// film at 500 rad/s and in boundary contact at 5 rad/s or with a thin oil, the HDF5 and
// summary layout, bad values refused; and the dry scenes unchanged by all of it.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "cli_helpers.hpp"
#include "output/h5file.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

using bearingsim::app::testing::fresh_dir;

namespace {

int run_cli(const std::string& args) {
  const std::string cmd = std::string(BEARINGSIM_CLI) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

json summary_of(const fs::path& out) {
  std::ifstream in(out / "summary.json");
  return json::parse(in);
}

// Coarse rings and a short run: the load and the speed are on by 0.3 ms.
const std::string kShort =
    "--quiet --set rings.particles=3000 --set time.duration=0.0006 --set time.dt=2e-8 "
    "--set shaft.ramp_start=0.0001 --set shaft.ramp=0.0002 --set effects.micro_contacts=false "
    "--set contact.ball_race_stiffness=paper";  // the reference's (written before hertz3d)
// The steel and the ball–race damper of the dry reference, written before AISI 52100 and
// ball_approach became the defaults.
const std::string kPaperSteel =
    " --set materials.ball=steel --set materials.rings=steel "
    "--set contact.normal_damping=micro_contact";
const std::string kLubricated =
    std::string(BEARINGSIM_TEST_DATA_DIR) + "/scenes/6208_lubricated.toml";

json run_lubricated(const std::string& name, const std::string& extra) {
  const fs::path out = fresh_dir(name);
  EXPECT_EQ(run_cli("run " + kLubricated + " " + kShort + " " + extra + " --out " + out.string()),
            0);
  json s = summary_of(out);
  s["_out"] = out.string();
  return s;
}

}  // namespace

// The case: ISO VG 68 at 500 rad/s, 6 kN. Every loaded contact runs on a full film
// (Λ > 3), and the bearing is a capacitor of about a hundred picofarads (phase −90°): the
// Hertz zones' tens of picofarads, the oil around them and the unloaded balls' gaps
// (lubrication.outer_zone = "gap"), more than the fixed factor's count of the zones.
TEST(Lubricated6208, FullFilmAt500RadPerSecond) {
  const json s = run_lubricated("full_film", "");
  const json& e = s["electrical"];
  EXPECT_EQ(e["lubrication"], "film");
  EXPECT_EQ(e["regime"], "full_film");
  EXPECT_EQ(e["regime_counts"]["boundary"].get<int>(), 0);
  EXPECT_GT(e["lambda"]["mean"].get<double>(), 3.0);
  const double C = e["capacitance_F"].get<double>();
  const double zones =
      run_lubricated("full_film_factor",
                     "--set lubrication.outer_zone=factor "
                     "--set lubrication.outer_zone_factor=0")["electrical"]["capacitance_F"]
          .get<double>();
  EXPECT_GT(zones, 10e-12);
  EXPECT_LT(zones, 100e-12);
  EXPECT_GT(C, 1.5 * zones);
  EXPECT_LT(C, 10.0 * zones);
  EXPECT_NEAR(e["phase_deg"].get<double>(), -90.0, 0.5);
  // |Z| ≈ 1/(ωC) at 1 kHz: megaohms.
  EXPECT_NEAR(e["impedance_ohm"].get<double>() * 2 * M_PI * 1000.0 * C, 1.0, 0.1);
  EXPECT_GT(e["R_mean_ohm"].get<double>(), 1e6);  // the DC resistance is the oil's
  // The scene's measurement bridge (IDA transient on the last network) settles on Z/(Z + R).
  const json& bridge = e["bridge"];
  EXPECT_NEAR(
      bridge["bearing_amplitude_V"].get<double>() / bridge["predicted_amplitude_V"].get<double>(),
      1.0, 1e-4);
  EXPECT_NEAR(bridge["bearing_phase_deg"].get<double>(),
              bridge["predicted_phase_deg"].get<double>(), 0.01);

  const auto file = bearingsim::output::H5File::open_read_only(
      fs::path(s["_out"].get<std::string>()) / "results.h5");
  const auto z = file.read_double_dataset("/observables/impedance/value");
  const auto lambda = file.read_double_dataset("/observables/lambda/value");
  const auto regime = file.read_int64_dataset("/observables/regime/value");
  const std::size_t samples = e["samples"].get<std::size_t>();
  EXPECT_EQ(z.shape, (bearingsim::output::Shape{samples, 2}));
  EXPECT_EQ(lambda.shape, (bearingsim::output::Shape{samples, 9, 2}));
  EXPECT_EQ(regime.shape, (bearingsim::output::Shape{samples, 9, 2}));
  EXPECT_EQ(file.read_double_dataset("/observables/capacitance/value").shape,
            (bearingsim::output::Shape{samples}));
  EXPECT_EQ(file.read_double_dataset("/observables/bridge/bearing").shape,
            (bearingsim::output::Shape{501}));  // 5 periods of 100 points, and t = 0
}

// At 5 rad/s the film is thinner than the roughness: metallic contact, about an ohm with the
// paper's conduction law and steel (eq. 9). Clean metal under the physical models is Holm's
// constriction of the Hertz ellipses, ~1e-4 Ω (HertzConstrictionRun checks it against Holm).
TEST(Lubricated6208, BoundaryAt5RadPerSecond) {
  const json e =
      run_lubricated("slow", "--set shaft.speed=5 --set scene.models=paper")["electrical"];
  EXPECT_EQ(e["regime"], "boundary");
  EXPECT_LT(e["lambda"]["max"].get<double>(), 1.0);
  const double Z = e["impedance_ohm"].get<double>();
  EXPECT_GT(Z, 0.1);
  EXPECT_LT(Z, 50.0);
  // A resistor, but for the unloaded balls' gaps: ω·R·C ~ 2π·1 kHz·1 Ω·100 pF.
  EXPECT_NEAR(e["phase_deg"].get<double>(), 0.0, 1e-3);
  EXPECT_NEAR(e["R_mean_ohm"].get<double>() / Z, 1.0, 1e-9);
}

// A thin oil (ISO VG 2) at full speed: boundary contact too.
TEST(Lubricated6208, BoundaryWithALowViscosityOil) {
  const json e = run_lubricated("thin", "--set lubrication.lubricant=iso_vg2")["electrical"];
  EXPECT_EQ(e["regime"], "boundary");
  EXPECT_LT(e["lambda"]["mean"].get<double>(), 1.0);
  EXPECT_LT(e["impedance_ohm"].get<double>(), 50.0);
}

TEST(Lubricated6208, BadLubricationValuesAreRefused) {
  const fs::path out = fresh_dir("bad");
  for (const std::string set :
       {"lubrication.viscosity=-1", "lubrication.lubricant=honey", "lubrication.model=grease",
        "lubrication.full_film_lambda=0.5", "electrical.measurement_frequency=0"}) {
    EXPECT_EQ(
        run_cli("run " + kLubricated + " " + kShort + " --set " + set + " --out " + out.string()),
        2)
        << set;
    EXPECT_FALSE(fs::exists(out / "results.h5")) << set;
  }
}

// The dry scenes of the other issues give the same R(t) as before lubrication existed
// (tests/apps/data/dry_resistance_reference.txt, written by the code of commit f1e600e), to
// round-off, with the paper's law and Holm's.
TEST(DryScenes, ResistanceUnchangedByLubrication) {
  std::ifstream in(std::string(BEARINGSIM_TEST_DATA_DIR) +
                   "/../tests/apps/data/dry_resistance_reference.txt");
  ASSERT_TRUE(in);
  std::vector<double> time, paper, holm;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string t, p, h;
    fields >> t >> p >> h;
    time.push_back(std::stod(t));
    paper.push_back(std::stod(p));
    holm.push_back(std::stod(h));
  }
  ASSERT_EQ(time.size(), 31u);
  for (const auto& [law, reference] : {std::pair{"paper", &paper}, std::pair{"holm", &holm}}) {
    const fs::path out = fresh_dir(std::string("dry_") + law);
    ASSERT_EQ(run_cli("run " + kShort + kPaperSteel + " --set electrical.model=" + law + " --out " +
                      out.string()),
              0);
    const auto file = bearingsim::output::H5File::open_read_only(out / "results.h5");
    const auto R = file.read_double_dataset("/observables/resistance/value");
    ASSERT_EQ(R.values.size(), reference->size()) << law;
    for (std::size_t i = 0; i < R.values.size(); ++i) {
      if (std::isinf((*reference)[i])) {
        EXPECT_TRUE(std::isinf(R.values[i])) << law << " sample " << i;
      } else {
        EXPECT_NEAR(R.values[i] / (*reference)[i], 1.0, 1e-12) << law << " sample " << i;
      }
    }
    EXPECT_FALSE(file.exists("/observables/impedance")) << law;
    EXPECT_EQ(summary_of(out)["electrical"]["lubrication"], "dry");
  }
}
