// An optional capability of a bearing model: rings (and housing) made of particles that
// move, with per-particle fields the output records (positions, displacements, stress).
// The elastic bearing has it; the rigid one does not (BearingModel::particle_fields() is
// null). The run asks for it through the interface and never names the concrete model.
#pragma once

#include <cstddef>
#include <vector>

#include "mechanics/packing/packing.hpp"

namespace bearingsim::mechanics {

// Which body a particle belongs to, for output.
enum ElasticPart : int { part_outer_ring = 0, part_inner_ring = 1, part_housing = 2 };

// What the bonded body is, for the summary.
struct BondedBodyFacts {
  std::size_t bonds = 0;
  double coordination = 0.0;  // mean bonds per particle
  std::size_t clamped_particles = 0, shaft_carried_particles = 0;
  double shaft_mass = 0.0;                                // [kg]
  double clamp_reaction_x = 0.0, clamp_reaction_y = 0.0;  // [N] what the supports carry
  long long neighbour_list_rebuilds = 0;
  std::size_t cut_bonds = 0;  // touching pairs a crack kept from being bonded (§10.3)
};

class ParticleFields {
 public:
  virtual ~ParticleFields() = default;
  // Reference (as built) particles of a part: outer ring and housing in the world frame,
  // the inner ring in the shaft's frame. An absent part has none.
  virtual const Packing& part_packing(int part) const = 0;
  virtual std::size_t part_size(int part) const = 0;
  // Current world positions [m] and displacements from the reference [m] (the inner
  // ring's in the shaft's frame: its elastic displacement), interleaved x, y.
  virtual void part_positions(int part, std::vector<double>& xy) const = 0;
  virtual void part_displacements(int part, std::vector<double>& uv) const = 0;
  // Whether part_stress() is available (stress computed at recording evaluations).
  virtual bool has_stress() const = 0;
  // Love–Weber stress of each particle of a part from the last recording force evaluation:
  // xx, yy, xy interleaved [Pa], and von Mises [Pa].
  virtual void part_stress(int part, std::vector<double>& sxx_syy_sxy,
                           std::vector<double>& von_mises) = 0;
  virtual BondedBodyFacts bonded_facts() const = 0;
  // The part's particles (indices into part_packing) at an end of a bond a crack cut: the
  // crack's faces (docs/model.md §10.3). Sorted, each once.
  virtual std::vector<int> crack_face_particles(int part) const = 0;
};

}  // namespace bearingsim::mechanics
