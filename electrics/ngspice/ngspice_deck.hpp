// Internal to the two ngspice backends: what both do around the simulator itself, so that
// they differ only in how the netlist reaches ngspice and how the vectors come back.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "electrics/backend.hpp"
#include "electrics/netlist.hpp"
#include "electrics/ngspice/ngspice.hpp"

namespace bearingsim::electrics::ngspice_detail {

// A network made ready for ngspice: floating islands tied (the same find_floating the
// native backend uses) and SPICE names; its netlist on demand (a circuit that ngspice
// already holds needs none).
struct Deck {
  Analysis analysis;
  FloatingReport floating;
  Network tied;
  SpiceNames names;
  std::vector<std::string> extra_cards;  // e.g. a transient's .options

  std::vector<std::string> netlist_lines() const;
};
Deck make_deck(const Network& network, Analysis analysis);
// A transient's deck: parts floating even through capacitors tied (as the native transient
// does), tolerances as asked. Throws
// std::invalid_argument unless every source is 0 at t = 0 (from rest, `uic`).
// The tightest relative tolerance ngspice's Newton iteration meets across the breakdown
// gaps' switchings (make_transient_deck).
inline constexpr double kGapRelativeTolerance = 1e-6;
Deck make_transient_deck(const Network& network, const TransientOptions& options);
// Some gap has a recovery time: its deck holds XSPICE parts (add_breakdown_gaps).
bool has_recovery(const TransientOptions& options);
// The breakdown gaps as switch cards (in make_transient_deck), and the discharges read back
// from the arcs' currents on ngspice's own time points (in transient_solution).
void add_breakdown_gaps(Deck& deck, const Network& network, const TransientOptions& options);
std::vector<Discharge> gap_discharges(const Network& network, const Deck& deck,
                                      const std::map<std::string, std::vector<double>>& raw,
                                      const TransientOptions& options, const std::string& backend,
                                      std::vector<GapEnd>* end = nullptr);
// "tran step stop 0 step/50 uic": from rest, ngspice stepping at most step/50.
std::string transient_command(const TransientOptions& options);
// The solution from a transient's vectors ("time", "v(node)", "i(source)" on ngspice's own
// time points, interpolated linearly onto the report times); throws BackendError (naming `backend`)
// when one is missing, of another length or not finite, or when the times are not the report times.
TransientSolution transient_solution(const Network& network, const Deck& deck,
                                     const std::map<std::string, std::vector<double>>& vectors,
                                     const TransientOptions& options, const std::string& backend);

void check_frequency(double frequency_hz);  // throws std::invalid_argument unless finite > 0

// Reads the solution of `network` back from an analysis of its deck; throws BackendError
// (naming `backend`) when a vector is missing or not finite.
DcSolution dc_solution(const Network& network, const Deck& deck, const ngspice::Vectors& vectors,
                       const std::string& backend);
AcSolution ac_solution(const Network& network, const Deck& deck, const ngspice::Vectors& vectors,
                       double frequency_hz, const std::string& backend);

}  // namespace bearingsim::electrics::ngspice_detail
