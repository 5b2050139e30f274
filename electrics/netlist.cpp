#include "electrics/netlist.hpp"

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <set>
#include <stdexcept>

namespace bearingsim::electrics {

namespace {

// Lower case, [a-z0-9_] only; the rest becomes '_'.
std::string sanitized(const std::string& name) {
  std::string out;
  out.reserve(name.size());
  for (unsigned char c : name) out += std::isalnum(c) ? static_cast<char>(std::tolower(c)) : '_';
  return out;
}

bool reserved(const std::string& name) {
  static const std::set<std::string> names = {"gnd", "frequency", "time", "all"};
  return names.contains(name);
}

// `candidate` if free, else candidate_2, candidate_3, ...; records the choice in `used`.
std::string claim(std::string candidate, std::set<std::string>& used) {
  std::string name = candidate;
  for (int k = 2; used.contains(name); ++k) name = candidate + "_" + std::to_string(k);
  used.insert(name);
  return name;
}

char kind_letter(ElementKind kind) {
  switch (kind) {
    case ElementKind::resistor:
      return 'r';
    case ElementKind::capacitor:
      return 'c';
    case ElementKind::current_source:
      return 'i';
    case ElementKind::voltage_source:
      return 'v';
  }
  return 'x';
}

// A comment stays one line: a newline in it would end the comment and start a card.
std::string one_line(const std::string& text) {
  std::string out = text;
  for (char& c : out)
    if (c == '\n' || c == '\r') c = ' ';
  return out;
}

}  // namespace

// Claims every candidate, those equal to their original name first: a name that is already
// SPICE-safe keeps its exact spelling, and only the adjusted ones get suffixes.
std::vector<std::string> claim_all(const std::vector<std::string>& originals,
                                   const std::vector<std::string>& candidates,
                                   std::set<std::string> used) {
  std::vector<std::string> claimed(candidates.size());
  for (bool exact : {true, false})
    for (std::size_t k = 0; k < candidates.size(); ++k)
      if ((candidates[k] == originals[k]) == exact) claimed[k] = claim(candidates[k], used);
  return claimed;
}

SpiceNames spice_names(const Network& network) {
  std::vector<std::string> originals, candidates;
  for (NodeId node = 1; node < network.node_count(); ++node) {
    originals.push_back(network.node_name(node));
    std::string candidate = sanitized(originals.back());
    if (!std::isalpha(static_cast<unsigned char>(candidate.front())) || reserved(candidate))
      candidate = "n" + candidate;
    candidates.push_back(std::move(candidate));
  }
  SpiceNames names;
  names.nodes = claim_all(originals, candidates, {"0"});
  names.nodes.insert(names.nodes.begin(), "0");

  originals.clear();
  candidates.clear();
  for (const Element& e : network.elements()) {
    originals.push_back(e.name);
    std::string candidate = sanitized(e.name);
    if (candidate.front() != kind_letter(e.kind)) candidate.insert(0, 1, kind_letter(e.kind));
    candidates.push_back(std::move(candidate));
  }
  names.elements = claim_all(originals, candidates, {});  // their own name space
  return names;
}

std::string spice_number(double value) {
  // Shortest text that reads back to the same double.
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

std::vector<std::string> netlist_lines(const Network& network, const NetlistOptions& options) {
  const SpiceNames names = spice_names(network);
  std::vector<std::string> lines;
  lines.push_back(one_line(options.title.empty() ? std::string("untitled") : options.title));
  for (std::size_t k = 0; k < network.element_count(); ++k) {
    const Element& e = network.element(k);
    const std::string& card_name = names.elements[k];
    std::string comment = one_line(e.comment);
    if (card_name != e.name) {
      comment += (comment.empty() ? "" : "; ") + std::string(to_string(e.kind)) + " '" +
                 one_line(e.name) + "'";
    }
    const std::string terminals = names.nodes[e.plus] + " " + names.nodes[e.minus];
    if (e.is_open()) {
      lines.push_back("* " + card_name + " " + terminals + " omitted: open" +
                      (comment.empty() ? "" : " (" + comment + ")"));
      continue;
    }
    if (!comment.empty()) lines.push_back("* " + comment);
    std::string card = card_name + " " + terminals + " ";
    if (e.kind == ElementKind::resistor || e.kind == ElementKind::capacitor) {
      card += spice_number(e.value);
    } else {
      card += "dc " + spice_number(e.value) + " ac " + spice_number(e.ac_magnitude) + " " +
              spice_number(e.ac_phase_deg);
      const Waveform& w = e.waveform;
      // " name(v1 v2 ...)", appended piece by piece.
      auto append_function = [&card](const char* name, std::initializer_list<double> values) {
        card += ' ';
        card += name;
        card += '(';
        bool first = true;
        for (double v : values) {
          if (!first) card += ' ';
          card += spice_number(v);
          first = false;
        }
        card += ')';
      };
      if (w.kind == Waveform::Kind::sine)
        append_function("sin", {w.offset, w.amplitude, w.frequency, w.delay, w.damping});
      else if (w.kind == Waveform::Kind::pulse && w.period > 0.0)
        append_function("pulse", {w.initial, w.pulsed, w.delay, w.rise, w.fall, w.width, w.period});
      else if (w.kind == Waveform::Kind::pulse)  // once: SPICE's default period (tstop)
        append_function("pulse", {w.initial, w.pulsed, w.delay, w.rise, w.fall, w.width});
      else if (w.kind == Waveform::Kind::pwl) {
        // pwl(t1 v1 t2 v2 ...), four corners to a continuation line ("+ ...").
        card += " pwl(";
        for (std::size_t i = 0; i < w.times.size(); ++i) {
          if (i > 0 && i % 4 == 0) {
            lines.push_back(std::move(card));
            card = "+";
          }
          card += ' ';
          card += spice_number(w.times[i]);
          card += ' ';
          card += spice_number(w.values[i]);
        }
        card += " )";
      }
    }
    lines.push_back(std::move(card));
  }
  for (const std::string& card : options.cards) lines.push_back(card);
  if (!options.control.empty()) {
    lines.push_back(".control");
    for (const std::string& line : options.control) lines.push_back(line);
    lines.push_back(".endc");
  }
  lines.push_back(".end");
  return lines;
}

std::string write_netlist(const Network& network, const NetlistOptions& options) {
  std::string text;
  for (const std::string& line : netlist_lines(network, options)) text += line + "\n";
  return text;
}

namespace {

// The network with 1 A from b into a for an exported netlist: the network's own current
// source from b into a when it has one (a bearing circuit carries its probe), so that the
// netlist has one probe source, else a probe added (make_resistance_probe). Every other
// source zeroed.
ResistanceProbe netlist_probe(const Network& network, NodeId a, NodeId b, Analysis analysis) {
  for (std::size_t k = 0; k < network.element_count(); ++k) {
    const Element& e = network.element(k);
    if (e.kind != ElementKind::current_source || e.plus != b || e.minus != a || a == b) continue;
    ResistanceProbe probe{network, k, a, b, false};
    for (std::size_t j = 0; j < probe.network.element_count(); ++j) {
      const ElementKind kind = probe.network.element(j).kind;
      if (kind == ElementKind::current_source || kind == ElementKind::voltage_source) {
        probe.network.set_value(j, 0.0);
        probe.network.set_ac(j, 0.0, 0.0);
      }
    }
    probe.network.set_value(k, analysis == Analysis::dc ? 1.0 : 0.0);
    probe.network.set_ac(k, analysis == Analysis::ac ? 1.0 : 0.0, 0.0);
    probe.connected = find_floating(probe.network, analysis).connected(a, b);
    return probe;
  }
  return make_resistance_probe(network, a, b, analysis);
}

}  // namespace

std::string write_resistance_netlist(const Network& network, NodeId a, NodeId b,
                                     const std::string& title) {
  ResistanceProbe probe = netlist_probe(network, a, b, Analysis::dc);
  const std::string pair = network.node_name(a) + " and " + network.node_name(b);
  NetlistOptions options;
  options.title = title;
  if (!probe.connected) {
    // Without a path the probe's current would have nowhere to go: leave it at 0 A.
    probe.network.set_value(probe.source, 0.0);
    options.control = {
        "echo \"resistance between " + one_line(pair) + ": infinite (no conducting path)\"",
        "quit"};
  } else {
    const SpiceNames names = spice_names(probe.network);
    auto voltage = [&](NodeId node) { return "v(" + names.nodes[node] + ")"; };
    std::string expression = a == kGround ? "" : voltage(a);  // v(0) is no vector
    if (b != kGround) {
      expression += a == kGround ? "-" : " - ";
      expression += voltage(b);
    }
    options.control = {"op", "option numdgt=15",
                       "echo \"resistance between " + one_line(pair) + ", in ohm:\"",
                       "let resistance = " + expression, "print resistance",
                       // `ngspice -b` exits 1 at the end of a .control block without it
                       "quit"};
  }
  return write_netlist(
      with_floating_ties(probe.network, find_floating(probe.network, Analysis::dc)), options);
}

std::string write_impedance_netlist(const Network& network, NodeId a, NodeId b, double frequency_hz,
                                    const std::string& title) {
  if (!std::isfinite(frequency_hz) || frequency_hz <= 0.0)
    throw std::invalid_argument("electrics: an impedance netlist needs a frequency > 0 Hz");
  ResistanceProbe probe = netlist_probe(network, a, b, Analysis::ac);
  const std::string pair = network.node_name(a) + " and " + network.node_name(b);
  NetlistOptions options;
  options.title = title;
  // Parts held only by capacitors float at DC: no operating point before the AC analysis.
  options.cards.push_back(".option noopac");
  if (!probe.connected) {
    probe.network.set_ac(probe.source, 0.0, 0.0);
    options.control = {
        "echo \"impedance between " + one_line(pair) + ": infinite (no conducting path)\"", "quit"};
  } else {
    const SpiceNames names = spice_names(probe.network);
    auto voltage = [&](NodeId node) { return "v(" + names.nodes[node] + ")"; };
    std::string expression = a == kGround ? "" : voltage(a);
    if (b != kGround) {
      expression += a == kGround ? "-" : " - ";
      expression += voltage(b);
    }
    const std::string f = spice_number(frequency_hz);
    options.control = {"ac lin 1 " + f + " " + f,
                       "option numdgt=15",
                       "echo \"impedance between " + one_line(pair) + " at " + f +
                           " Hz: |Z| in ohm, phase in degrees:\"",
                       "let z = " + expression,
                       "let z_magnitude = mag(z)",
                       "let z_phase_deg = 180/pi*ph(z)",
                       "print z_magnitude z_phase_deg",
                       "quit"};
  }
  return write_netlist(
      with_floating_ties(probe.network, find_floating(probe.network, Analysis::ac)), options);
}

}  // namespace bearingsim::electrics
