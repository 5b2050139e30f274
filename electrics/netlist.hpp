// Network -> SPICE netlist text: the one code path for netlists, used by both ngspice
// backends and by anything that writes a netlist for a person to run (`ngspice -b FILE.cir`).
#pragma once

#include <string>
#include <vector>

#include "electrics/network.hpp"

namespace bearingsim::electrics {

// SPICE-safe names for a network's nodes and elements: lower case (SPICE folds case),
// [a-z0-9_] only, starting with a letter, never a name ngspice treats specially ("gnd" is
// ground, "frequency"/"time" are scale vectors), unique. Element names start with their
// kind's letter (r, c, i, v). Readable names are kept as they are; others are adjusted and
// the original name goes into the netlist's comments.
struct SpiceNames {
  std::vector<std::string> nodes;     // by NodeId; "0" for ground
  std::vector<std::string> elements;  // by element index
};
SpiceNames spice_names(const Network& network);

// Full double precision, in a form every SPICE reads (no unit suffixes).
std::string spice_number(double value);

struct NetlistOptions {
  std::string title = "bearingsim electrical network";
  std::vector<std::string> cards;    // extra lines before .end, e.g. ".option noopac"
  std::vector<std::string> control;  // body of a .control ... .endc block; none when empty
};

// Title line, a comment line per commented element, one card per element with a
// full-precision value, the extra cards, the control block, `.end`. Open elements (infinite
// resistors, zero capacitors) are written as comments only. The network is written as it
// is: pass with_floating_ties(...) of it when it may have floating parts.
std::vector<std::string> netlist_lines(const Network& network, const NetlistOptions& options = {});
std::string write_netlist(const Network& network, const NetlistOptions& options = {});

// A standalone netlist whose .control block computes and prints the DC resistance between
// a and b (the probe of make_resistance_probe, floating parts tied), so that
// `ngspice -b FILE.cir` alone prints "resistance = ..."; when a and b are not connected it
// prints that the resistance is infinite instead.
std::string write_resistance_netlist(const Network& network, NodeId a, NodeId b,
                                     const std::string& title = "bearingsim resistance probe");
// The same for the impedance between a and b at a frequency (capacitors included): an `ac`
// analysis at that one frequency, printing |Z| in ohm and its phase in degrees.
std::string write_impedance_netlist(const Network& network, NodeId a, NodeId b, double frequency_hz,
                                    const std::string& title = "bearingsim impedance probe");

}  // namespace bearingsim::electrics
