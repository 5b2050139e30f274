#include "electrics/ngspice/ngspice_deck.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <tuple>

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
  Deck deck{analysis, find_floating(network, analysis), {}, {}, {}};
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
  options.cards.insert(options.cards.end(), extra_cards.begin(), extra_cards.end());
  return electrics::netlist_lines(tied, options);
}

Deck make_transient_deck(const Network& network, const TransientOptions& options) {
  transient_times(options);  // validates
  const bool from_rest = options.initial_voltages.empty();
  if (!from_rest && options.initial_voltages.size() != network.node_count())
    throw std::invalid_argument("electrics: initial_voltages must have one value per node");
  for (const Element& e : network.elements())
    if (from_rest &&
        (e.kind == ElementKind::voltage_source || e.kind == ElementKind::current_source) &&
        source_value_at(e, 0.0) != 0.0)
      throw std::invalid_argument(
          "electrics: a transient starts from rest, so every source "
          "must be 0 at t = 0; '" +
          e.name + "' is not");
  // Capacitor-held parts are fine in a transient from rest; only parts that nothing at all
  // joins to ground are tied, as for an AC solve.
  Deck deck = make_deck(network, Analysis::ac);
  deck.analysis = Analysis::dc;  // no ".option noopac": there is no operating point anyway
  // ngspice's own time points come back (linearly interpolated onto the report times here,
  // as its `interp` option would: see transient_command; that option, once set, would outlive
  // the deck in the in-process simulator), and on them the arcs' currents are resolved
  // (gap_discharges). Tolerances: reltol as asked (ngspice's default is 1e-3), abstol for
  // currents, vntol for voltages; chgtol (1e-14 C by default, the charge of 40 pF at
  // 0.25 mV) out of the way; trtol = 1 trusts the truncation error estimate as it is (its
  // default 7 lets steps grow sevenfold past it).
  const double reltol = options.gaps.empty()
                            ? options.relative_tolerance
                            : std::max(options.relative_tolerance, kGapRelativeTolerance);
  const double abstol =
      options.current_tolerance > 0.0 ? options.current_tolerance : options.absolute_tolerance;
  deck.extra_cards = {
      ".options reltol=" + spice_number(reltol) + " abstol=" + spice_number(abstol) +
      " vntol=" + spice_number(options.absolute_tolerance) + " chgtol=1e-22 trtol=1"};
  add_breakdown_gaps(deck, network, options);
  // The state at t = 0, which `uic` takes as it is; the sources' DC values their values then
  // (ngspice reads a DC value that is not the waveform's at 0 as an error of the deck).
  for (std::size_t k = 0; !from_rest && k < network.element_count(); ++k) {
    const Element& e = network.element(k);
    if (e.kind == ElementKind::voltage_source || e.kind == ElementKind::current_source)
      deck.tied.set_value(k, source_value_at(e, 0.0));
  }
  for (NodeId node = 1; !from_rest && node < network.node_count(); ++node)
    deck.extra_cards.push_back(".ic v(" + deck.names.nodes[node] +
                               ")=" + spice_number(options.initial_voltages[node]));
  return deck;
}

namespace {
constexpr double kSwitchOffOhms = 1e15;
// [V] What a held film's switches see taken off their control voltage: far above any
// voltage a film carries, so that neither polarity's switch can turn on.
constexpr double kHoldVolts = 1e6;

// The voltage across a gap at t = 0 (0 from rest).
double initial_gap_voltage(const Element& c, const TransientOptions& options) {
  const auto at = [&](NodeId n) {
    return n == kGround || options.initial_voltages.empty() ? 0.0 : options.initial_voltages[n];
  };
  return at(c.plus) - at(c.minus);
}

// A gap handed on that burns on from t = 0: its arc is still above its extinction voltage
// (else it went out at the hand-over), as the native transient reads it.
bool burns_on(const BreakdownGap& gap, double v0) {
  return gap.burning_at_start != 0 && gap.burning_at_start * v0 > gap.extinction_voltage();
}

// Until when a gap is held from t = 0: a recovery handed on (held_until), or begun at the
// hand-over by an arc handed on that went out there.
double held_from_start(const BreakdownGap& gap, double v0) {
  if (gap.burning_at_start != 0 && !burns_on(gap, v0) && gap.recovery_time > 0.0)
    return gap.recovery_time;
  return gap.held_until;
}

// The hold of a gap with a recovery (docs/model.md §14.3), in XSPICE's event-driven digital
// parts: `burn` is high while an arc's current is above half the extinction current, a
// buffer holds it high for t_rec after it falls (its fall delay), and the film is held
// while that delayed copy is high and no arc burns; the hold is kHoldVolts, taken off both
// switches' control voltages (the native transient's recovering state). A hold handed on
// from t = 0 is a PWL step that ends at held_until (a breakpoint of ngspice's). Every edge
// and delay of these parts is `edge`, a thousandth of ngspice's largest step: far below
// the report step, and above the 5e-5 of it that ngspice merges breakpoints within (a
// hold that fell in 1e-18 s cut its step to 1e-21 s at the fall).
void add_hold(Deck& deck, const std::string& id, const std::string& a, const std::string& b,
              const BreakdownGap& gap, double held_until, double edge) {
  const std::string tiny = spice_number(edge);
  std::string hold;
  if (gap.recovery_time > 0.0) {
    const double floor = 0.5 * gap.extinction_current;
    deck.extra_cards.insert(
        deck.extra_cards.end(),
        {"b_" + id + "sense " + id + "sense 0 v = abs(i(v_" + id + "p)) + abs(i(v_" + id + "n))",
         "a_" + id + "adc [" + id + "sense] [" + id + "burn] " + id + "_adc",
         ".model " + id + "_adc adc_bridge(in_low=" + spice_number(floor) + " in_high=" +
             spice_number(floor) + " rise_delay=" + tiny + " fall_delay=" + tiny + ")",
         // Its rise comes after the inverter's fall: no glitch of a hold as an arc strikes.
         "a_" + id + "delay " + id + "burn " + id + "delayed " + id + "_delay",
         ".model " + id + "_delay d_buffer(rise_delay=" + spice_number(3.0 * edge) +
             " fall_delay=" + spice_number(gap.recovery_time) + ")",
         "a_" + id + "not " + id + "burn " + id + "idle " + id + "_not",
         ".model " + id + "_not d_inverter(rise_delay=" + tiny + " fall_delay=" + tiny + ")",
         "a_" + id + "and [" + id + "delayed " + id + "idle] " + id + "held " + id + "_and",
         ".model " + id + "_and d_and(rise_delay=" + tiny + " fall_delay=" + tiny + ")",
         "a_" + id + "dac [" + id + "held] [" + id + "hold] " + id + "_dac",
         ".model " + id + "_dac dac_bridge(out_low=0 out_high=" + spice_number(kHoldVolts) +
             " t_rise=" + tiny + " t_fall=" + tiny + ")"});
    hold += " + v(" + id + "hold)";
  }
  if (held_until > 0.0) {
    deck.extra_cards.push_back("v_" + id + "carry " + id + "carry 0 pwl(0 " +
                               spice_number(kHoldVolts) + " " + spice_number(held_until) + " " +
                               spice_number(kHoldVolts) + " " + spice_number(held_until + edge) +
                               " 0)");
    hold += " + v(" + id + "carry)";
  }
  // The switches' control nodes: the other side of the gap raised by the hold.
  deck.extra_cards.push_back("b_" + id + "pc " + id + "pc 0 v = v(" + b + ")" + hold);
  deck.extra_cards.push_back("b_" + id + "nc " + id + "nc 0 v = v(" + a + ")" + hold);
}

}  // namespace

bool has_recovery(const TransientOptions& options) {
  return std::any_of(options.gaps.begin(), options.gaps.end(),
                     [](const BreakdownGap& gap) { return gap.recovery_time > 0.0; });
}

namespace {
// ngspice's largest step (transient_command).
double max_step(const TransientOptions& options) {
  return options.step / 50.0;
}
}  // namespace

// Each breakdown gap (BreakdownGap) as ngspice's voltage-controlled switches, one per
// polarity: a switch with hysteresis turns on when the gap's voltage exceeds the threshold
// (VT + VH) and off below the extinction voltage V_arc + R_arc·I_ext (VT − VH), its on
// resistance the arc's, in series with the arc's burning voltage. The native transient's
// arc, written as SPICE does it; a gap with a recovery time, or held from t = 0, has its
// switches' control voltage lowered while it is held (add_hold).
void add_breakdown_gaps(Deck& deck, const Network& network, const TransientOptions& options) {
  for (std::size_t k = 0; k < options.gaps.size(); ++k) {
    const BreakdownGap& gap = options.gaps[k];
    if (!(gap.recovery_time >= 0.0) || !std::isfinite(gap.recovery_time) ||
        !(gap.held_until >= 0.0) || !std::isfinite(gap.held_until))
      throw std::invalid_argument("electrics: breakdown gap '" + gap.capacitor +
                                  "' needs a finite recovery time >= 0 and held_until >= 0");
    const Element& c = network.element(network.element_index(gap.capacitor));
    if (c.kind != ElementKind::capacitor)
      throw std::invalid_argument("electrics: breakdown gap '" + gap.capacitor +
                                  "' must sit on a capacitor");
    const std::string a = deck.names.nodes[c.plus], b = deck.names.nodes[c.minus];
    const std::string id = "bdgap" + std::to_string(k);
    const double on = gap.threshold_voltage, off = gap.extinction_voltage();
    const double v0 = initial_gap_voltage(c, options);
    const double held_until = held_from_start(gap, v0);
    const bool gated = gap.recovery_time > 0.0 || held_until > 0.0;
    deck.extra_cards.push_back("* breakdown gap across " + gap.capacitor);
    deck.extra_cards.push_back(".model sw_" + id + " sw(vt=" + spice_number(0.5 * (on + off)) +
                               " vh=" + spice_number(0.5 * (on - off)) +
                               " ron=" + spice_number(gap.arc_resistance) +
                               " roff=" + spice_number(kSwitchOffOhms) + ")");
    // An arc handed on burning (burning_at_start): its polarity's switch starts on, which
    // its hysteresis keeps while the voltage is above the extinction voltage.
    const int burning = burns_on(gap, v0) ? gap.burning_at_start : 0;
    for (const auto& [polarity, from, to, sign] :
         {std::tuple{"p", a, b, 1}, std::tuple{"n", b, a, -1}}) {
      const std::string inner = id + polarity;
      const std::string control = gated ? from + " " + inner + "c" : from + " " + to;
      deck.extra_cards.push_back("s_" + inner + " " + from + " " + inner + " " + control + " sw_" +
                                 id + (burning == sign ? " on" : ""));
      deck.extra_cards.push_back("v_" + inner + " " + inner + " " + to + " dc " +
                                 spice_number(gap.arc_voltage));
    }
    if (gated) add_hold(deck, id, a, b, gap, held_until, 1e-3 * max_step(options));
  }
}

// The discharges through the gaps, read on ngspice's own time points: a gap burns where one
// of its switches conducts (|i| of its series source above half the extinction current; an
// open switch passes |v|/1e15 Ω, picoamperes). Start: the first point it conducts (t = 0
// where it conducts from ngspice's first point on: an arc handed on, or a film above its
// threshold from the start); end: the first point it no longer does; |v| at breakdown: the
// gap's voltage at the point before the start; the charge ∫|i| dt and the energy ∫ v·i dt
// by the trapezoid rule over the steps taken with the switch on.
std::vector<Discharge> gap_discharges(const Network& network, const Deck& deck,
                                      const std::map<std::string, std::vector<double>>& raw,
                                      const TransientOptions& options, const std::string& backend,
                                      std::vector<GapEnd>* end) {
  auto series = [&](const std::string& name) -> const std::vector<double>& {
    auto found = raw.find(name);
    if (found == raw.end()) throw BackendError(backend, "ngspice returned no vector " + name);
    return found->second;
  };
  const std::vector<double>& time = series("time");
  const std::vector<double> zero(time.size(), 0.0);
  auto node = [&](NodeId n) -> const std::vector<double>& {
    return n == kGround ? zero : series("v(" + deck.names.nodes[n] + ")");
  };
  const std::vector<BreakdownGap>& gaps = options.gaps;
  std::vector<Discharge> found;
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    const Element& c = network.element(network.element_index(gaps[k].capacitor));
    const std::vector<double>&a = node(c.plus), &b = node(c.minus);
    const std::string id = "bdgap" + std::to_string(k);
    const std::vector<double>&forward = series("i(v_" + id + "p)"),
          &backward = series("i(v_" + id + "n)");
    const double floor = gaps[k].extinction_current > 0.0
                             ? 0.5 * gaps[k].extinction_current
                             : 1e3 * gaps[k].threshold_voltage / kSwitchOffOhms;
    const double v0 = initial_gap_voltage(c, options);
    const auto arc_current = [&](double v) {
      return (v - std::copysign(gaps[k].arc_voltage, v)) / gaps[k].arc_resistance;
    };
    std::optional<Discharge> burning;
    double last_i = 0.0, last_p = 0.0, last_end = 0.0;
    for (std::size_t j = 0; j < time.size(); ++j) {
      const double i = forward[j] - backward[j], v = a[j] - b[j];
      const bool on = std::abs(forward[j]) > floor || std::abs(backward[j]) > floor;
      if (on && !burning) {
        const double before = j > 0 ? a[j - 1] - b[j - 1] : v0;
        burning = Discharge{k, time[j], time[j], std::abs(before), std::abs(i), 0.0, 0.0};
        if (j == 0) {
          // Burning from ngspice's first point on, so from t = 0: the arc handed on (its
          // switch started on), or a film above its threshold from the start. The step
          // from t = 0 into that first point was taken with the switch on.
          burning->start = 0.0;
          burning->continued = burns_on(gaps[k], v0);
          last_i = arc_current(v0);
          last_p = v0 * last_i;
          burning->charge = 0.5 * (std::abs(i) + std::abs(last_i)) * time[0];
          burning->energy = 0.5 * (v * i + last_p) * time[0];
          burning->peak_current = std::max(std::abs(i), std::abs(last_i));
        } else {
          // The step into time[j] was taken with the switch on: its first trapezoid starts
          // from the arc's current at the voltage before it.
          last_i = arc_current(before);
          last_p = before * last_i;
        }
      }
      if (on && j > 0) {
        const double dt = time[j] - time[j - 1];
        burning->charge += 0.5 * (std::abs(i) + std::abs(last_i)) * dt;
        burning->energy += 0.5 * (v * i + last_p) * dt;
        burning->peak_current = std::max(burning->peak_current, std::abs(i));
      } else if (!on && burning) {
        burning->end = time[j];
        last_end = time[j];
        found.push_back(*burning);
        burning.reset();
      }
      last_i = i;
      last_p = v * i;
    }
    if (end) {
      // Held at the end: by the last arc's recovery, or by the hold handed on to it.
      const double held = burning ? 0.0
                                  : std::max(held_from_start(gaps[k], v0),
                                             last_end > 0.0 && gaps[k].recovery_time > 0.0
                                                 ? last_end + gaps[k].recovery_time
                                                 : 0.0);
      end->push_back(
          {burning ? (a.back() - b.back() >= 0.0 ? 1 : -1) : 0, held > time.back() ? held : 0.0});
    }
    if (burning) {
      burning->end = time.back();
      found.push_back(*burning);
    }
  }
  std::sort(found.begin(), found.end(),
            [](const Discharge& p, const Discharge& q) { return p.start < q.start; });
  return found;
}

std::string transient_command(const TransientOptions& options) {
  // At most step/50 per ngspice step: the report times interpolate linearly between its
  // points, an error of h²/8·v''
  // (measured on an RC under a sine, 100 report times per period: 2e-4 of the amplitude
  // with h = step, 3e-7 with step/50, as h² says).
  return "tran " + spice_number(options.step) + " " + spice_number(options.stop_time) + " 0 " +
         spice_number(max_step(options)) + " uic";
}

namespace {

// ngspice's own time points onto the report times, linearly, as its `interp` option does.
// `at_zero`: the values at t = 0, before ngspice's first point (0 where not named).
std::map<std::string, std::vector<double>> at_report_times(
    const std::map<std::string, std::vector<double>>& raw, const std::vector<double>& report,
    const std::map<std::string, double>& at_zero, const std::string& backend) {
  const auto time_vector = raw.find("time");
  if (time_vector == raw.end()) throw BackendError(backend, "ngspice returned no vector time");
  const std::vector<double>& t = time_vector->second;
  if (t.size() < 2 || !std::is_sorted(t.begin(), t.end()) ||
      t.back() < report.back() * (1.0 - 1e-12))
    throw BackendError(backend, "ngspice's time points do not cover the transient");
  std::vector<std::size_t> segment(report.size());
  std::vector<double> weight(report.size());
  // ngspice's points start at its first step: before it, at t = 0, the state is at_zero.
  const bool from_rest = t.front() > 0.0;
  for (std::size_t k = 0; k < report.size(); ++k) {
    if (from_rest && report[k] < t.front()) {
      segment[k] = 0;  // between the rest at t = 0 and the first point
      weight[k] = report[k] / t.front();
      continue;
    }
    const auto above = std::upper_bound(t.begin(), t.end(), report[k]);
    const std::size_t j = std::clamp<std::size_t>(std::size_t(above - t.begin()), 1, t.size() - 1);
    segment[k] = j;
    const double span = t[j] - t[j - 1];
    weight[k] = span > 0.0 ? std::clamp((report[k] - t[j - 1]) / span, 0.0, 1.0) : 1.0;
  }
  std::map<std::string, std::vector<double>> out;
  for (const auto& [name, values] : raw) {
    if (values.size() != t.size())
      throw BackendError(backend, "ngspice returned " + std::to_string(values.size()) +
                                      " points of " + name + " for " + std::to_string(t.size()) +
                                      " time points");
    std::vector<double>& v = out[name];
    v.resize(report.size());
    const auto zero = at_zero.find(name);
    const double v0 = zero != at_zero.end() ? zero->second : 0.0;
    for (std::size_t k = 0; k < report.size(); ++k) {
      const std::size_t j = segment[k];
      v[k] = j == 0 ? v0 + weight[k] * (values[0] - v0)
                    : values[j - 1] + weight[k] * (values[j] - values[j - 1]);
    }
  }
  out["time"] = report;
  return out;
}

}  // namespace

TransientSolution transient_solution(const Network& network, const Deck& deck,
                                     const std::map<std::string, std::vector<double>>& raw,
                                     const TransientOptions& options, const std::string& backend) {
  TransientSolution solution;
  solution.time = transient_times(options);
  for (const auto& [name, values] : raw)
    for (double v : values)
      if (!std::isfinite(v)) throw BackendError(backend, "ngspice returned a non-finite " + name);
  if (!options.gaps.empty())
    solution.discharges = gap_discharges(network, deck, raw, options, backend, &solution.gap_end);
  std::map<std::string, double> at_zero;
  for (NodeId node = 1; node < options.initial_voltages.size(); ++node)
    at_zero["v(" + deck.names.nodes[node] + ")"] = options.initial_voltages[node];
  const auto vectors = at_report_times(raw, solution.time, at_zero, backend);
  solution.node_voltages.assign(solution.time.size(),
                                std::vector<double>(network.node_count(), 0.0));
  for (NodeId node = 1; node < network.node_count(); ++node) {
    const std::string name = "v(" + deck.names.nodes[node] + ")";
    const auto found = vectors.find(name);
    if (found == vectors.end()) throw BackendError(backend, "ngspice returned no vector " + name);
    for (std::size_t k = 0; k < found->second.size(); ++k)
      solution.node_voltages[k][node] = found->second[k];
  }
  solution.floating = deck.floating.floating;
  return solution;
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
