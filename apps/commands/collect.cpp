#include "commands/collect.hpp"

#include <cstdio>
#include <fstream>

#include "commands/cases.hpp"
#include "commands/study.hpp"
#include "commands/sweep.hpp"

namespace bearingsim::app {

int collect_cases(const std::filesystem::path& dir, bool quiet) {
  using nlohmann::json;
  std::ifstream in(dir / "plan.json");
  if (!in)
    throw SceneError("collect: " + (dir / "plan.json").string() +
                     " not found (is it the --out folder of a sweep or study?)");
  const json plan = json::parse(in, nullptr, false);
  if (plan.is_discarded() || !plan.contains("kind") || !plan.contains("varied"))
    throw SceneError("collect: " + (dir / "plan.json").string() + " cannot be read");
  const std::vector<Variation> variations = variations_from_json(plan["varied"]);
  const std::vector<CaseSpec> cases = case_specs(combinations(variations));
  std::vector<CaseResult> results;
  std::size_t missing = 0;
  for (const CaseSpec& c : cases) {
    results.push_back(read_case(dir / c.name));
    if (results.back().status == "missing") ++missing;
  }
  if (!quiet) std::fprintf(stderr, "collect: %zu cases, %zu missing\n", cases.size(), missing);
  if (plan["kind"] == "sweep") return write_sweep_table(dir, variations, results);
  if (plan["kind"] != "study") throw SceneError("collect: unknown kind in plan.json");
  const CaseResult reference = read_case(dir / "reference");
  if (reference.status != "complete")
    throw SceneError("collect: the study's reference (" + (dir / "reference").string() + ") is " +
                     reference.status + ": run shard 0 again");
  return write_study_table(dir, variations, plan.at("reference").get<std::string>(),
                           reference.summary, plan.at("static").get<bool>(), results);
}

}  // namespace bearingsim::app
