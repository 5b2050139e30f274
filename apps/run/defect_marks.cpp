#include "run/defect_marks.hpp"

#include <algorithm>
#include <cmath>

namespace bearingsim::app {

using nlohmann::json;

namespace {

std::size_t flagged(const std::vector<std::int64_t>& marks, std::int64_t flag) {
  return std::size_t(std::count_if(marks.begin(), marks.end(),
                                   [flag](std::int64_t m) { return (m & flag) != 0; }));
}

// Ring particles that touched one a spall removed: the gap between them was below the
// bonding tolerance (they were bonded), so they are the pit's walls and floor.
void mark_pit_edges(const mechanics::Packing& ring, const mechanics::Packing& removed,
                    double tolerance, std::vector<std::int64_t>& marks) {
  if (removed.size() == 0 || ring.size() == 0) return;
  double mean = 0.0;
  for (double r : ring.radius) mean += r;
  mean /= double(ring.size());
  for (std::size_t i = 0; i < ring.size(); ++i)
    for (std::size_t k = 0; k < removed.size(); ++k) {
      const double gap = std::hypot(ring.x[i] - removed.x[k], ring.y[i] - removed.y[k]) -
                         ring.radius[i] - removed.radius[k];
      if (gap < tolerance * mean) {
        marks[i] |= kDefectPitEdge;
        break;
      }
    }
}

}  // namespace

DefectMarks mark_defects(const RunPlan& plan, const AppliedDefects& applied,
                         const mechanics::BearingModel& model) {
  DefectMarks marks;
  for (int race : {mechanics::outer_race, mechanics::inner_race}) {
    const mechanics::Packing& ring = model.ring_packing(race);
    auto& m = marks.rings[race];
    m.assign(ring.size(), 0);
    for (int i : applied.recessed[race])
      if (i >= 0 && std::size_t(i) < m.size()) m[std::size_t(i)] |= kDefectRecessed;
    mark_pit_edges(ring, applied.removed[race], plan.elastic_settings.bond_tolerance, m);
  }
  const mechanics::ParticleFields* fields = model.particle_fields();
  std::size_t cut_bonds = 0;
  if (fields != nullptr) {
    marks.housing.assign(fields->part_size(mechanics::part_housing), 0);
    const std::array<std::vector<std::int64_t>*, 3> by_part = {
        &marks.rings[mechanics::outer_race], &marks.rings[mechanics::inner_race], &marks.housing};
    for (int part :
         {mechanics::part_outer_ring, mechanics::part_inner_ring, mechanics::part_housing})
      for (int i : fields->crack_face_particles(part))
        (*by_part[part])[std::size_t(i)] |= kDefectCrackFace;
    cut_bonds = fields->bonded_facts().cut_bonds;
  }
  marks.balls.assign(std::size_t(model.balls()), 0);
  json flats = json::array();
  for (const auto& spall : plan.bearing.ball_spalls) {
    marks.balls[std::size_t(spall.ball)] |= kDefectBallFlat;
    flats.push_back(spall.ball);
  }
  if (plan.defects.empty()) return marks;
  json kinds = json::array();
  for (const DefectPlan& d : plan.defects) kinds.push_back(d.kind);
  std::size_t removed = applied.removed[0].size() + applied.removed[1].size();
  std::size_t recessed = 0, pit_edge = 0, crack_faces = 0;
  for (const auto* m : {&marks.rings[0], &marks.rings[1], &marks.housing}) {
    recessed += flagged(*m, kDefectRecessed);
    pit_edge += flagged(*m, kDefectPitEdge);
    crack_faces += flagged(*m, kDefectCrackFace);
  }
  marks.summary = {{"count", plan.defects.size()},        {"kinds", kinds},
                   {"recessed_particles", recessed},      {"removed_particles", removed},
                   {"pit_edge_particles", pit_edge},      {"cut_bonds", cut_bonds},
                   {"crack_face_particles", crack_faces}, {"balls_with_flat", flats}};
  return marks;
}

}  // namespace bearingsim::app
