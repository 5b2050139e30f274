// What made a results folder: the program (version, git commit, build type, compiler), when
// and where it ran. Written into summary.json (`provenance`), as root attributes of
// results.h5 and at the top of scene.toml (docs/output.md, "Provenance").
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "output/h5file.hpp"

namespace bearingsim::app {

struct Provenance {
  std::string version, git_commit, build_type, compiler;
  std::string started_utc;  // ISO 8601, "2026-12-17T09:58:01Z"
  std::string host;         // gethostname()
};

// build_info() with the current time and this machine's name.
Provenance provenance_now();

nlohmann::json provenance_json(const Provenance& p);
// One comment line: "# bearingsim 0.1.0 (git 1fce21f0a3b2, Release, GNU 12.2.0), started
// 2026-12-17T09:58:01Z on HOST".
std::string provenance_comment(const Provenance& p);
// The same fields as attributes of the file's root group.
void write_provenance_attributes(output::H5File& file, const Provenance& p);

}  // namespace bearingsim::app
