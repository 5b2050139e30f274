// `bearingsim study`: what accuracy costs in time. Runs every combination of the varied
// settings, measures each one's error against a reference and its wall time, and writes a
// table (CSV, Markdown, JSON) with the Pareto front of error against time marked.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "commands/sweep.hpp"

namespace bearingsim::app {

struct StudyOptions {
  std::filesystem::path out_dir = "study";
  bool quiet = false;
  bool overwrite = false;  // the runs may replace earlier runs in their folders
  // The reference's settings ("time.dt=1e-9", ...). Empty: for a static scene
  // (shaft.speed = 0) the KINSOL equilibrium; otherwise required.
  std::vector<std::string> reference;
  int jobs = 1;  // cases at a time (child processes)
  Shard shard;   // one part of a batch job array: no table (`bearingsim collect`)
};

// The reference runs first (on MPI rank 0, in shard 0), then the cases as a sweep's
// (cases.hpp); a case that does not complete is a row with its status and no errors.
int run_study(const std::string& scene_path, const std::vector<std::string>& overrides,
              const std::vector<Variation>& variations, const StudyOptions& options);

// study.csv, study.md and study.json from the reference's summary and the cases' outcomes.
int write_study_table(const std::filesystem::path& out_dir,
                      const std::vector<Variation>& variations, const std::string& reference_kind,
                      const nlohmann::json& reference, bool is_static,
                      const std::vector<CaseResult>& results);

}  // namespace bearingsim::app
