// `bearingsim collect DIR`: the table of a sweep or study whose cases ran as shards of a
// batch job array (`--shard i/N`, one per array task), from DIR/plan.json and the cases'
// folders: the same sweep.csv/study.csv as one run of all the cases. A case whose folder
// has no summary is a row with status "missing".
#pragma once

#include <filesystem>

namespace bearingsim::app {

// Returns the CLI's exit code (that of the first case that did not complete, else 0);
// throws SceneError when DIR holds no plan.json.
int collect_cases(const std::filesystem::path& dir, bool quiet);

}  // namespace bearingsim::app
