// Where the scene's defects are, particle by particle, for the output (docs/output.md,
// "Defects"): `/particles/<part>/defect` flags that ParaView colours by, and the summary's
// `defects` counts of what was applied.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <vector>

#include "mechanics/bearing/bearing_model.hpp"
#include "run/setup.hpp"

namespace bearingsim::app {

// Bit flags of a particle's `defect` (0: sound).
constexpr std::int64_t kDefectRecessed = 1;  // rigid ring particle moved by a race spall
constexpr std::int64_t kDefectPitEdge =
    2;  // elastic ring particle that touched one a spall removed
constexpr std::int64_t kDefectCrackFace = 4;  // at an end of a bond a crack cut
constexpr std::int64_t kDefectBallFlat = 8;   // a ball with a spall (its flat, §10.2)

struct DefectMarks {
  std::array<std::vector<std::int64_t>, 2> rings;  // by race, per ring particle (ring_packing)
  std::vector<std::int64_t> housing, balls;
  nlohmann::json summary;  // the summary's "defects"; null for a scene without defects
};

DefectMarks mark_defects(const RunPlan& plan, const AppliedDefects& applied,
                         const mechanics::BearingModel& model);

}  // namespace bearingsim::app
