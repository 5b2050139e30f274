// Scenes: every key known, typed and documented; bad input named by its key.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "run/setup.hpp"
#include "scene/scene.hpp"

using namespace bearingsim::app;

namespace {

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    plan_run(Scene::from_text(text, "test.toml", overrides));
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Scene, EmbeddedDefaultIsValidAndShort) {
  const Scene s = Scene::embedded_default();
  const RunPlan plan = plan_run(s);
  EXPECT_EQ(plan.bearing.geometry.balls, 9);  // the catalogue's 6208
  EXPECT_DOUBLE_EQ(plan.bearing.geometry.ball_radius, 0.0063);
  EXPECT_DOUBLE_EQ(plan.bearing.drive.load_y, -6000.0);
  EXPECT_LE(plan.duration, 0.005);
}

TEST(Scene, ShippedScenesAreValid) {
  for (const char* name : {"6208_rigid_static.toml", "6208_rigid_dynamic.toml", "default.toml"}) {
    SCOPED_TRACE(name);
    EXPECT_NO_THROW(
        plan_run(Scene::from_file(std::string(BEARINGSIM_TEST_DATA_DIR) + "/scenes/" + name)));
  }
}

TEST(Scene, OverridesReplaceValuesWithTheirType) {
  const Scene s = Scene::embedded_default({"load.Fr=-4000", "bearing.name=6205", "time.dt=2e-8",
                                           "effects.friction=false", "output.snapshots=[0.001]"});
  const RunPlan plan = plan_run(s);
  EXPECT_DOUBLE_EQ(plan.bearing.drive.load_y, -4000.0);
  EXPECT_DOUBLE_EQ(plan.bearing.geometry.ball_radius, 0.003969);  // from data/bearings/6205
  EXPECT_DOUBLE_EQ(plan.dt, 2e-8);
  EXPECT_FALSE(plan.bearing.effects.friction);
  ASSERT_EQ(plan.output.snapshots.size(), 1u);
  // An explicit geometry key beats the catalogue.
  EXPECT_DOUBLE_EQ(
      plan_run(Scene::embedded_default({"bearing.ball_radius=0.006"})).bearing.geometry.ball_radius,
      0.006);
}

TEST(Scene, BadInputNamesTheKey) {
  EXPECT_NE(error_of("[load]\nFrr = 3\n").find("unknown key 'load.Frr'"), std::string::npos);
  EXPECT_NE(error_of("[load]\nFr = \"heavy\"\n").find("load.Fr must be a number"),
            std::string::npos);
  EXPECT_NE(error_of("[bearing]\nball_radius = -0.001\n").find("bearing.ball_radius"),
            std::string::npos);
  EXPECT_NE(error_of("[bearing]\nballs = 0\n").find("bearing.balls"), std::string::npos);
  EXPECT_NE(error_of("[bearing]\nballs = 30\n").find("overlap"), std::string::npos);
  EXPECT_NE(error_of("[bearing]\nname = \"9999\"\n").find("bearing.name"), std::string::npos);
  EXPECT_NE(error_of("[contact]\nlaw = \"cubic\"\n").find("contact.law"), std::string::npos);
  EXPECT_NE(error_of("[time]\ndt = -1e-8\n").find("time.dt"), std::string::npos);
  EXPECT_NE(error_of("[output]\nsnapshots = [-0.5]\n").find("output.snapshots"), std::string::npos);
  EXPECT_NE(error_of("[load\nFr = 1\n").find("malformed TOML"), std::string::npos);
  EXPECT_NE(error_of("", {"nosuch.key=1"}).find("unknown key 'nosuch.key'"), std::string::npos);
  EXPECT_NE(error_of("", {"load.Fr"}).find("key=value"), std::string::npos);
  EXPECT_NE(error_of("", {"rings.particles=-5"}).find("rings.particles"), std::string::npos);
  EXPECT_THROW(Scene::from_file("/nonexistent/scene.toml"), SceneError);
}

TEST(Scene, SnapshotsPastTheEndAreSkippedNotFatal) {
  const RunPlan plan = plan_run(
      Scene::embedded_default({"time.duration=0.0025", "output.snapshots=[0.002, 0.003]"}));
  EXPECT_EQ(plan.output.snapshots, std::vector<double>{0.002});
  EXPECT_EQ(plan.output.skipped_snapshots, std::vector<double>{0.003});
}

TEST(Scene, ErrorsAreOneLine) {
  const std::string e = error_of("[bearing]\nballs = 30\n");
  ASSERT_FALSE(e.empty());
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(Scene, EveryKeyIsDocumentedInDocsKeys) {
  std::ifstream in(std::string(BEARINGSIM_TEST_DATA_DIR) + "/../docs/keys.md");
  ASSERT_TRUE(in) << "docs/keys.md is missing";
  std::stringstream text;
  text << in.rdbuf();
  // docs/keys.md carries the generated table verbatim: regenerate it with
  // `build/bin/bearingsim keys --markdown > docs/keys.md` when a key changes.
  EXPECT_NE(text.str().find(scene_keys_markdown()), std::string::npos)
      << "docs/keys.md is out of date with the key table";
}

// The defaults are the physical models; scene.models = "paper" names the paper's, key by key
// as paper_model_defaults() lists them, and a key set in the scene wins over either.
TEST(Scene, PaperModelsAreReproducibleByName) {
  const Scene physical = Scene::embedded_default();
  EXPECT_EQ(physical.string("scene.models"), "physical");
  EXPECT_EQ(physical.string("contact.ball_race_stiffness"), "hertz3d");
  EXPECT_EQ(physical.string("electrical.model"), "hertz_constriction");
  EXPECT_EQ(physical.string("materials.ball"), "steel_52100");
  EXPECT_EQ(physical.string("materials.rings"), "steel_52100");
  EXPECT_EQ(physical.string("contact.normal_damping"), "ball_approach");
  const Scene paper = Scene::embedded_default({"scene.models=paper"});
  EXPECT_EQ(paper.string("contact.ball_race_stiffness"), "paper");
  EXPECT_EQ(paper.string("electrical.model"), "paper");
  EXPECT_EQ(paper.string("materials.ball"), "steel");
  EXPECT_EQ(paper.string("materials.rings"), "steel");
  EXPECT_EQ(paper.string("contact.normal_damping"), "micro_contact");
  EXPECT_EQ(paper.string("materials.cage"), physical.string("materials.cage"));
  const Scene mixed = Scene::embedded_default({"scene.models=paper", "electrical.model=holm"});
  EXPECT_EQ(mixed.string("electrical.model"), "holm");
  EXPECT_EQ(mixed.string("contact.ball_race_stiffness"), "paper");
  // The resolved scene says which value each key took, so it re-runs the same.
  const Scene again = Scene::from_text(paper.effective_toml(), "effective");
  EXPECT_EQ(again.string("electrical.model"), "paper");
  EXPECT_EQ(plan_run(again).bearing.ball_material.conductivity, 5.8e7);
  EXPECT_EQ(plan_run(physical).bearing.ball_material.conductivity, 4.57e6);
  EXPECT_NE(error_of("[scene]\nmodels = \"papers\"\n").find("scene.models"), std::string::npos);
}

TEST(Scene, EffectiveSceneRoundTrips) {
  const Scene s = Scene::embedded_default({"load.Fr=-2500"});
  const Scene again = Scene::from_text(s.effective_toml(), "effective");
  EXPECT_DOUBLE_EQ(plan_run(again).bearing.drive.load_y, -2500.0);
  EXPECT_EQ(s.effective_toml(), again.effective_toml());
}
