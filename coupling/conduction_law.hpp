// Conduction laws: a ball's spots → its electrical elements in the bearing's network. Each
// law registers under a name (`electrical.model` in a scene), so that a new law needs no
// change anywhere else.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "coupling/contact_spots.hpp"
#include "electrics/network.hpp"

namespace bearingsim::coupling {

struct ConductionParameters {
  double conductivity = 5.8e7;  // γ [S/m] of the balls and rings
  double ball_radius = 0.0063;  // [m]
  double spot_angle = 0.0;      // θ [rad] between a ball's inner and outer spots (π: radial)
};

class ConductionLaw {
 public:
  virtual ~ConductionLaw() = default;
  virtual std::string name() const = 0;
  // Adds the elements of `balls` balls between node `inner` (the inner ring) and ground
  // (the outer ring). The topology never changes afterwards: only values do.
  virtual void build(electrics::Network& network, electrics::NodeId inner, int balls) = 0;
  // Sets the values from the balls' spots. A ball that does not touch both races is open.
  // Returns, per ball, its resistance between the races (+inf when open).
  virtual void update(electrics::Network& network, const std::vector<BallSpots>& spots,
                      std::vector<double>& ball_resistance) = 0;
  // The metallic resistance of each of a ball's two contacts, as the law sees them, for a
  // network that puts an element per contact (lubricated contacts, coupling/lubrication.hpp):
  // +inf for a race without spots. In series they give the law's ball resistance.
  virtual void contact_resistances(const BallSpots& spots, double& inner, double& outer) const = 0;
};

using ConductionLawFactory =
    std::function<std::unique_ptr<ConductionLaw>(const ConductionParameters&)>;
void register_conduction_law(const std::string& name, ConductionLawFactory factory);
// Throws std::invalid_argument listing the known laws for an unknown name.
std::unique_ptr<ConductionLaw> make_conduction_law(const std::string& name,
                                                   const ConductionParameters& parameters);
std::vector<std::string> conduction_law_names();

// The paper's eq. (9): 1/R_k = γ·Si·Sj/(2·Vb·(1 − cos θ)), one resistor per ball.
double paper_ball_resistance(double inner_area, double outer_area, double conductivity,
                             double ball_radius, double spot_angle);
// Holm: each spot of radius a = sqrt(s/π) is a constriction 1/(2γa); a race's spots are in
// parallel; a ball's inner and outer contacts are in series.
double holm_contact_resistance(const std::vector<double>& spot_areas, double conductivity);

}  // namespace bearingsim::coupling
