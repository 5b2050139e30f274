// The "ngspice" backend: libngspice in-process, through NgspiceSession.
//
// Loading a circuit costs ngspice a parse and a setup (~150 us); a solve of the circuit
// already loaded, after `alter`ing the values that changed, costs a third of that. So a
// circuit stays loaded after a solve, keyed on its cards' names and terminals, and the next
// solve of the same pattern only alters values. (An element that opens or closes changes
// the cards, hence the key, and the circuit is loaded afresh.)
#include <sstream>

#include "electrics/ngspice/ngspice_deck.hpp"
#include "electrics/ngspice/ngspice_session.hpp"

namespace bearingsim::electrics {

namespace detail {
std::unique_ptr<Backend> make_ngspice_batch_backend();
}

namespace {

using ngspice_detail::Deck;
using ngspice_detail::kSharedBackendName;
using ngspice_detail::NgspiceSession;

// ngspice's own vector names -> the "v(node)" / "i(source)" names of ngspice::Vectors.
ngspice::Vectors normalised(const std::map<std::string, std::complex<double>>& raw) {
  ngspice::Vectors vectors;
  for (const auto& [name, value] : raw) {
    if (name == "frequency") continue;  // the AC plot's scale
    const auto branch = name.rfind("#branch");
    if (branch != std::string::npos && branch + 7 == name.size())
      vectors["i(" + name.substr(0, branch) + ")"] = value;
    else
      vectors["v(" + name + ")"] = value;
  }
  return vectors;
}

ngspice::Vectors run_loaded(NgspiceSession& session, Analysis analysis, double frequency_hz) {
  session.command(ngspice::analysis_command(analysis, frequency_hz));
  ngspice::Vectors vectors =
      normalised(session.current_plot_vectors(analysis == Analysis::dc ? "op" : "ac"));
  session.command("destroy all");  // plots pile up otherwise, one per solve
  return vectors;
}

// The written (non-open) cards' names and terminals, and per card its three values
// (value, AC magnitude, AC phase), in card order.
struct CardPattern {
  std::string key;
  std::vector<std::size_t> elements;
  std::vector<double> values;
};

CardPattern card_pattern(const Deck& deck, Analysis analysis) {
  CardPattern pattern;
  pattern.key = analysis == Analysis::dc ? "dc" : "ac";
  for (std::size_t k = 0; k < deck.tied.element_count(); ++k) {
    const Element& e = deck.tied.element(k);
    if (e.is_open()) continue;
    pattern.key += '\n' + deck.names.elements[k] + ' ' + deck.names.nodes[e.plus] + ' ' +
                   deck.names.nodes[e.minus];
    pattern.elements.push_back(k);
    pattern.values.insert(pattern.values.end(), {e.value, e.ac_magnitude, e.ac_phase_deg});
  }
  return pattern;
}

// `alter` commands taking the loaded circuit from the values it had to `pattern`'s.
void alter_changed_values(NgspiceSession& session, const Deck& deck, const CardPattern& pattern) {
  for (std::size_t card = 0; card < pattern.elements.size(); ++card) {
    const std::size_t k = pattern.elements[card];
    const std::string& name = deck.names.elements[k];
    const bool source = deck.tied.element(k).kind == ElementKind::voltage_source ||
                        deck.tied.element(k).kind == ElementKind::current_source;
    static constexpr const char* kSourceParameters[] = {"dc", "acmag", "acphase"};
    for (std::size_t p = 0; p < (source ? 3 : 1); ++p) {
      const double value = pattern.values[3 * card + p];
      if (value == session.loaded_values[3 * card + p]) continue;
      session.command("alter " + name + (source ? std::string(" ") + kSourceParameters[p] : "") +
                      " = " + spice_number(value));
    }
  }
  session.loaded_values = pattern.values;
}

ngspice::Vectors solve_deck(const Deck& deck, Analysis analysis, double frequency_hz) {
  NgspiceSession& session = NgspiceSession::instance();
  const auto lock = session.lock();
  CardPattern pattern = card_pattern(deck, analysis);
  try {
    if (session.loaded_key() == pattern.key) {
      alter_changed_values(session, deck, pattern);
    } else {
      session.load_circuit(deck.netlist_lines(), std::move(pattern.key));
      session.loaded_values = std::move(pattern.values);
    }
    return run_loaded(session, analysis, frequency_hz);
  } catch (...) {
    session.discard();  // a failed circuit is never reused
    throw;
  }
}

// A transient's series under the names of ngspice::Vectors ("time", "v(node)", "i(source)").
std::map<std::string, std::vector<double>> normalised_series(
    std::map<std::string, std::vector<double>> raw) {
  std::map<std::string, std::vector<double>> series;
  for (auto& [name, values] : raw) {
    const auto branch = name.rfind("#branch");
    if (name == "time")
      series["time"] = std::move(values);
    else if (branch != std::string::npos && branch + 7 == name.size())
      series["i(" + name.substr(0, branch) + ")"] = std::move(values);
    else
      series["v(" + name + ")"] = std::move(values);
  }
  return series;
}

class NgspiceSharedBackend final : public Backend {
 public:
  std::string name() const override { return kSharedBackendName; }

  DcSolution solve_dc(const Network& network) override {
    const Deck deck = ngspice_detail::make_deck(network, Analysis::dc);
    return ngspice_detail::dc_solution(network, deck, solve_deck(deck, Analysis::dc, 0.0),
                                       kSharedBackendName);
  }

  AcSolution solve_ac(const Network& network, double frequency_hz) override {
    ngspice_detail::check_frequency(frequency_hz);
    const Deck deck = ngspice_detail::make_deck(network, Analysis::ac);
    return ngspice_detail::ac_solution(network, deck, solve_deck(deck, Analysis::ac, frequency_hz),
                                       frequency_hz, kSharedBackendName);
  }

  // `tran ... uic` on a circuit loaded for this solve only (a transient is not per sample).
  TransientSolution solve_transient(const Network& network,
                                    const TransientOptions& options) override {
    // A recovery time takes XSPICE's event-driven parts (add_hold in ngspice_deck.cpp),
    // whose events the library in-process misses at times (the first arc of the ramp in
    // Breakdown.AFilmThatRecoversSlowly...: the arc in the vectors, no event from it),
    // while `ngspice -b` takes every one: such a deck runs there (docs/model.md §14.3).
    if (ngspice_detail::has_recovery(options)) {
      if (!batch_) batch_ = detail::make_ngspice_batch_backend();
      return batch_->solve_transient(network, options);
    }
    const Deck deck = ngspice_detail::make_transient_deck(network, options);
    NgspiceSession& session = NgspiceSession::instance();
    const auto lock = session.lock();
    try {
      session.load_circuit(deck.netlist_lines(), {});
      session.command(ngspice_detail::transient_command(options));
      auto series = normalised_series(session.current_plot_series("tran"));
      session.discard();
      return ngspice_detail::transient_solution(network, deck, series, options, kSharedBackendName);
    } catch (...) {
      session.discard();
      throw;
    }
  }

 private:
  std::unique_ptr<Backend> batch_;
};

}  // namespace

namespace detail {
std::unique_ptr<Backend> make_ngspice_shared_backend() {
  NgspiceSession::instance();  // start the simulator now: a failure shows at construction
  return std::make_unique<NgspiceSharedBackend>();
}
}  // namespace detail

ngspice::Vectors ngspice::run_in_process(const std::string& netlist, Analysis analysis,
                                         double frequency_hz) {
  std::vector<std::string> lines;
  std::istringstream in(netlist);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  NgspiceSession& session = NgspiceSession::instance();
  const auto lock = session.lock();
  try {
    session.load_circuit(lines, {});  // an empty key: never reused
    ngspice::Vectors vectors = run_loaded(session, analysis, frequency_hz);
    session.discard();
    return vectors;
  } catch (...) {
    session.discard();
    throw;
  }
}

}  // namespace bearingsim::electrics
