#include "electrics/ngspice_deck.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace bearingsim::electrics::ngspice_detail {

namespace {

template <class Scalar>
Scalar as_scalar(std::complex<double> value) {
  if constexpr (std::is_same_v<Scalar, double>) {
    return value.real();
  } else {
    return value;
  }
}

template <class Scalar>
void fill_solution(Solution<Scalar>& solution, const Network& network, const Deck& deck,
                   const ngspice::Vectors& vectors, Analysis analysis, const std::string& backend) {
  auto lookup = [&](const std::string& vector_name) {
    auto found = vectors.find(vector_name);
    if (found == vectors.end())
      throw BackendError(backend, "ngspice returned no vector " + vector_name);
    if (!std::isfinite(found->second.real()) || !std::isfinite(found->second.imag()))
      throw BackendError(
          backend, "ngspice returned a non-finite " + vector_name + ": values beyond double range");
    return as_scalar<Scalar>(found->second);
  };
  solution.node_voltages.assign(network.node_count(), Scalar(0.0));
  for (NodeId node = 1; node < network.node_count(); ++node)
    solution.node_voltages[node] = lookup("v(" + deck.names.nodes[node] + ")");
  solution.floating = deck.floating.floating;
  // Only the network's own sources: the ties appended after them are no part of the answer.
  for (std::size_t k = 0; k < network.element_count(); ++k) {
    const Element& e = network.element(k);
    if (e.kind == ElementKind::voltage_source) {
      solution.source_currents.emplace(e.name, lookup("i(" + deck.names.elements[k] + ")"));
    } else if (e.kind == ElementKind::current_source) {
      const std::complex<double> amps =
          analysis == Analysis::dc
              ? std::complex<double>(e.value)
              : std::polar(e.ac_magnitude, e.ac_phase_deg * std::numbers::pi / 180.0);
      solution.source_currents.emplace(e.name, as_scalar<Scalar>(amps));
    }
  }
}

}  // namespace

Deck make_deck(const Network& network, Analysis analysis) {
  Deck deck{analysis, find_floating(network, analysis), {}, {}};
  deck.tied = with_floating_ties(network, deck.floating);
  deck.names = spice_names(deck.tied);
  return deck;
}

std::vector<std::string> Deck::netlist_lines() const {
  NetlistOptions options;
  options.title = "bearingsim network";
  // An AC analysis needs no operating point for a linear circuit, and parts that float at
  // DC (held only by capacitors) would make that operating point singular.
  if (analysis == Analysis::ac) options.cards.push_back(".option noopac");
  return electrics::netlist_lines(tied, options);
}

void check_frequency(double frequency_hz) {
  if (!std::isfinite(frequency_hz) || frequency_hz <= 0.0)
    throw std::invalid_argument("electrics: an AC solve needs a finite frequency > 0 Hz");
}

DcSolution dc_solution(const Network& network, const Deck& deck, const ngspice::Vectors& vectors,
                       const std::string& backend) {
  DcSolution solution;
  fill_solution(solution, network, deck, vectors, Analysis::dc, backend);
  return solution;
}

AcSolution ac_solution(const Network& network, const Deck& deck, const ngspice::Vectors& vectors,
                       double frequency_hz, const std::string& backend) {
  AcSolution solution;
  fill_solution(solution, network, deck, vectors, Analysis::ac, backend);
  solution.frequency_hz = frequency_hz;
  return solution;
}

}  // namespace bearingsim::electrics::ngspice_detail

namespace bearingsim::electrics::ngspice {

std::string analysis_command(Analysis analysis, double frequency_hz) {
  if (analysis == Analysis::dc) return "op";
  ngspice_detail::check_frequency(frequency_hz);
  const std::string f = spice_number(frequency_hz);
  return "ac lin 1 " + f + " " + f;  // one point: from f to f
}

}  // namespace bearingsim::electrics::ngspice
