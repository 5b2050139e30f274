// Internal to the two ngspice backends: what both do around the simulator itself, so that
// they differ only in how the netlist reaches ngspice and how the vectors come back.
#pragma once

#include <string>
#include <vector>

#include "electrics/backend.hpp"
#include "electrics/netlist.hpp"
#include "electrics/ngspice.hpp"

namespace bearingsim::electrics::ngspice_detail {

// A network made ready for ngspice: floating islands tied (the same find_floating the
// native backend uses) and SPICE names; its netlist on demand (a circuit that ngspice
// already holds needs none).
struct Deck {
  Analysis analysis;
  FloatingReport floating;
  Network tied;
  SpiceNames names;

  std::vector<std::string> netlist_lines() const;
};
Deck make_deck(const Network& network, Analysis analysis);

void check_frequency(double frequency_hz);  // throws std::invalid_argument unless finite > 0

// Reads the solution of `network` back from an analysis of its deck; throws BackendError
// (naming `backend`) when a vector is missing or not finite.
DcSolution dc_solution(const Network& network, const Deck& deck, const ngspice::Vectors& vectors,
                       const std::string& backend);
AcSolution ac_solution(const Network& network, const Deck& deck, const ngspice::Vectors& vectors,
                       double frequency_hz, const std::string& backend);

}  // namespace bearingsim::electrics::ngspice_detail
