// `bearingsim diagnose RUN [--baseline DIR]` (docs/commands.md): a finished run's diagnosis
// (docs/model.md §11) made again from its recorded signal, against a healthy run of the same
// machine, as a condition-monitoring engineer compares a record with the machine's own
// healthy signature.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace bearingsim::app {

struct DiagnoseRequest {
  std::filesystem::path run_dir;
  // The healthy run's folder. None: the run's own baseline as it ran (its healthy_twin
  // folder when its diagnosis.baseline = "healthy_twin"), else the plain rule.
  std::optional<std::filesystem::path> baseline_dir;
  std::vector<std::string> overrides;  // diagnosis.* keys only: KEY=VALUE
  std::filesystem::path out_file;      // empty: RUN/diagnosis.json
};

// {"run", "baseline" (its folder, or absent), "diagnosis": the summary's section}. Reads
// only; throws SceneError naming RUN, --baseline or --set (exit 2) for a folder that is not
// a finished run's with a signal, or a baseline that check_baseline refuses or whose signal
// is another quantity.
nlohmann::json diagnose_run(const DiagnoseRequest& request);

// The CLI's diagnose: diagnose_run written to the out file (nothing written on bad input),
// a table of the lines and what was detected on `out`; 0.
int diagnose_command(const DiagnoseRequest& request, std::ostream& out);

}  // namespace bearingsim::app
