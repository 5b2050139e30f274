// How the cases of a sweep or a study run: one after another in this process, `jobs` at a
// time in child processes (`bearingsim run` of the same binary), spread over the ranks of
// an MPI job (rank 0 gathers the outcomes), or one shard of a batch job array (the table
// is then made by `bearingsim collect`). The outcomes come back in the cases' order
// whatever ran them, so every way writes the same table (docs/studies.md).
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace bearingsim::app {

// Shard i of N: the cases k with k % N == i.
struct Shard {
  int index = 0;
  int count = 1;
  bool active() const { return count > 1; }
  bool owns(std::size_t k) const { return int(k % std::size_t(count)) == index; }
};
// "i/N" with 0 <= i < N; throws SceneError naming --shard otherwise.
Shard parse_shard(const std::string& text);

struct CaseSpec {
  std::string name;                   // its folder under the output folder
  std::vector<std::string> settings;  // KEY=VALUE overrides on top of the common ones
};

struct CaseResult {
  std::string status = "not run";  // complete, interrupted, failed, not run (another shard)
  int exit_code = 0;
  std::string error;
  nlohmann::json summary;  // null when the case wrote none
};

struct CaseRunOptions {
  std::string scene_path;              // empty: the embedded default scene
  std::vector<std::string> overrides;  // for every case
  std::filesystem::path out_dir;
  bool quiet = false;
  bool overwrite = false;  // the cases may replace earlier runs in their folders
  int jobs = 1;            // cases at a time on this machine (child processes when > 1)
  Shard shard;
  std::string label = "sweep";  // for progress lines
  // The `bearingsim` program the child processes run (jobs > 1); empty: this executable.
  std::filesystem::path program;
  // Called with the fraction of this process's cases done (0..1): at each case's end, and
  // in-process also within a case from its run loop (at most every 0.1 s).
  std::function<void(double fraction)> on_progress;
  // Asked before each case starts: true stops the sweep there (the remaining cases are
  // "not run"). The Python package stops when its progress callback raised.
  std::function<bool()> stop_requested;
};

// A sweep's or a study's options (SweepOptions, StudyOptions) as the cases run them: the
// scene and overrides of every case, the folder, output and parallel settings, and where
// the options have them, the program of the child processes, progress and stop.
template <class SetOptions>
CaseRunOptions case_run_options(const std::string& scene_path,
                                const std::vector<std::string>& overrides,
                                const SetOptions& options, std::string label) {
  CaseRunOptions run;
  run.scene_path = scene_path;
  run.overrides = overrides;
  run.out_dir = options.out_dir;
  run.quiet = options.quiet;
  run.overwrite = options.overwrite;
  run.jobs = options.jobs;
  run.shard = options.shard;
  run.label = std::move(label);
  if constexpr (requires { options.program; }) run.program = options.program;
  if constexpr (requires { options.on_progress; }) run.on_progress = options.on_progress;
  if constexpr (requires { options.stop_requested; }) run.stop_requested = options.stop_requested;
  return run;
}

// The MPI job this process belongs to (world size 1 without one). MPI is initialised by
// the first call when the process was started by mpirun/srun and the build has MPI.
struct ClusterRank {
  int rank = 0;
  int size = 1;
};
ClusterRank cluster_rank();
// Called once before exit (MPI_Finalize when MPI was initialised).
void finish_cluster();

// Runs the cases this process owns (its shard, its MPI rank's share) and returns every
// case's outcome in order; a case another shard owns is "not run". On MPI ranks other
// than 0 the returned outcomes are only the rank's own (the table is rank 0's to write).
// A failing case is reported in its outcome and does not stop the others.
std::vector<CaseResult> run_cases(const CaseRunOptions& options,
                                  const std::vector<CaseSpec>& cases);

// A case's outcome as its folder records it (summary.json), for `bearingsim collect`:
// "missing" when the folder has no summary.
CaseResult read_case(const std::filesystem::path& folder);

// Whether this process writes the table: rank 0 of an MPI job, and no shard.
bool writes_table(const CaseRunOptions& options);

}  // namespace bearingsim::app
