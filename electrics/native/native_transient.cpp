// The "native" backend's transient analysis: the network's modified nodal equations as a
// linear DAE, C·x' + G·x = b(t), integrated by IDA (ida_solver.hpp). Unknowns as in the DC
// and AC solves: the voltages of nodes 1..n-1, then one branch current per voltage source.
// Parts with no path to ground even through capacitors are tied to it (find_floating with
// Analysis::ac, the same ties the ngspice decks get), which leaves the rest unchanged.
#include <algorithm>
#include <cmath>
#include <optional>

#include "electrics/backend.hpp"
#include "electrics/native/ida_solver.hpp"

namespace bearingsim::electrics::detail {

namespace {

// The breakdown gaps of a transient (BreakdownGap) as switching elements of the DAE: each gap
// is open (two roots: v = ±threshold), burning with the sign s of its breakdown (one root:
// s·v = the extinction voltage) or recovering after an arc (one root: t = the end of its
// recovery time, where it opens, or breaks down at once if |v| is above the threshold). A burning
// arc stamps 1/R_arc between its nodes into G and its burning voltage into b; its charge and energy
// are integrated over IDA's internal steps by the trapezoid rule. A transient that goes on
// from an earlier one starts each gap as that one left it (BreakdownGap::burning_at_start,
// held_until): an arc still burning, or a film still recovering.
class GapSwitching {
 public:
  GapSwitching(const Network& network, const std::vector<BreakdownGap>& gaps,
               std::span<const double> initial_voltages, LinearDae& dae)
      : gaps_(gaps), dae_(dae), base_conductance_(dae.conductance) {
    for (const BreakdownGap& gap : gaps) {
      const Element& c = network.element(network.element_index(gap.capacitor));
      const bool ok = c.kind == ElementKind::capacitor && gap.threshold_voltage > 0.0 &&
                      gap.arc_resistance > 0.0 && gap.arc_voltage >= 0.0 &&
                      gap.extinction_current >= 0.0 && gap.recovery_time >= 0.0 &&
                      std::isfinite(gap.recovery_time) &&
                      gap.extinction_voltage() < gap.threshold_voltage;
      if (!ok)
        throw std::invalid_argument(
            "electrics: breakdown gap '" + gap.capacitor +
            "' must sit on a capacitor, with threshold > 0, R_arc > 0, V_arc >= 0, I_ext >= 0, "
            "a finite recovery time >= 0 and V_arc + R_arc·I_ext below the threshold");
      if (std::abs(gap.burning_at_start) > 1 || !(gap.held_until >= 0.0) ||
          !std::isfinite(gap.held_until))
        throw std::invalid_argument("electrics: breakdown gap '" + gap.capacitor +
                                    "' starts burning with a sign of ±1 or 0 and held until a "
                                    "finite time >= 0");
      state_.push_back({c.plus, c.minus});
      start(state_.size() - 1, initial_voltages);
    }
    if (burning_ > 0) restamp();
    switching_.roots = 2 * gaps.size();
    switching_.root_functions = [this](double t, std::span<const double> x, std::span<double> g) {
      roots(t, x, g);
    };
    switching_.on_root = [this](double t, std::span<const double> x, std::span<const int> found) {
      return switch_gaps(t, x, found);
    };
    switching_.stepping = [this] { return burning_ > 0; };
    switching_.observe = [this](double t, std::span<const double> x) { accumulate(t, x); };
  }

  const DaeSwitching& switching() const { return switching_; }

  // The burning arcs' voltages, added to the sources' b(t).
  void add_sources(std::span<double> b) const {
    for (std::size_t k = 0; k < gaps_.size(); ++k) {
      const Gap& g = state_[k];
      if (g.sign == 0) continue;
      const double amps = g.sign * gaps_[k].arc_voltage / gaps_[k].arc_resistance;
      if (g.a != kGround) b[g.a - 1] += amps;
      if (g.b != kGround) b[g.b - 1] -= amps;
    }
  }

  // Arcs still burning at the end close at `stop`.
  std::vector<Discharge> finish(double stop) {
    for (std::size_t k = 0; k < gaps_.size(); ++k)
      if (state_[k].sign != 0) {
        state_[k].event.end = stop;
        discharges_.push_back(state_[k].event);
      }
    std::sort(discharges_.begin(), discharges_.end(),
              [](const Discharge& p, const Discharge& q) { return p.start < q.start; });
    return std::move(discharges_);
  }

  // Per gap at the end: burning (its sign) or held until (this transient's clock).
  std::vector<GapEnd> end_states() const {
    std::vector<GapEnd> end;
    for (const Gap& g : state_) end.push_back({g.sign, g.recovering ? g.held_until : 0.0});
    return end;
  }

 private:
  struct Gap {
    NodeId a, b;
    int sign = 0;             // 0: open; ±1: burning, with the sign of v at breakdown
    bool recovering = false;  // open, but held whatever its voltage until held_until
    double held_until = 0.0;
    Discharge event{};
    double last_t = 0.0, last_power = 0.0, last_current = 0.0;
  };

  double voltage(const Gap& g, std::span<const double> x) const {
    return (g.a != kGround ? x[g.a - 1] : 0.0) - (g.b != kGround ? x[g.b - 1] : 0.0);
  }
  double current(std::size_t k, double v) const {
    return (v - state_[k].sign * gaps_[k].arc_voltage) / gaps_[k].arc_resistance;
  }

  // The state a gap starts in. An arc handed on burns on while s·v is above its extinction
  // voltage (else it went out at the hand-over: recovering from t = 0 if it has a recovery
  // time); a film handed on while recovering is held until then.
  void start(std::size_t k, std::span<const double> initial_voltages) {
    Gap& g = state_[k];
    const BreakdownGap& gap = gaps_[k];
    const auto at = [&](NodeId n) {
      return n == kGround || initial_voltages.empty() ? 0.0 : initial_voltages[n];
    };
    const double v = at(g.a) - at(g.b);
    if (gap.burning_at_start != 0 && gap.burning_at_start * v > gap.extinction_voltage()) {
      strike(k, 0.0, v, gap.burning_at_start, true);
    } else if (gap.burning_at_start != 0 && gap.recovery_time > 0.0) {
      g.recovering = true;
      g.held_until = gap.recovery_time;
    } else if (gap.held_until > 0.0) {
      g.recovering = true;
      g.held_until = gap.held_until;
    } else if (std::abs(v) >= gap.threshold_voltage) {
      // Open and already at or above its threshold (a thinner film than the one that left
      // this charge): its root functions start past zero and would never cross, so it
      // breaks down at t = 0 itself, a new discharge.
      strike(k, 0.0, v, v >= 0.0 ? 1 : -1, false);
    }
  }

  // An arc strikes (or, `continued`, burns on from an earlier transient) at t with v across
  // the gap.
  void strike(std::size_t k, double t, double v, int sign, bool continued) {
    Gap& g = state_[k];
    g.sign = sign;
    g.event = Discharge{k, t, t, std::abs(v), 0.0, 0.0, 0.0, continued};
    g.last_t = t;
    g.last_current = current(k, v);
    g.last_power = v * g.last_current;
    g.event.peak_current = std::abs(g.last_current);
    ++burning_;
  }

  void roots(double t, std::span<const double> x, std::span<double> g) const {
    for (std::size_t k = 0; k < gaps_.size(); ++k) {
      const double v = voltage(state_[k], x);
      if (state_[k].recovering) {
        g[2 * k] = t - state_[k].held_until;
        g[2 * k + 1] = 1.0;
      } else if (state_[k].sign == 0) {
        g[2 * k] = v - gaps_[k].threshold_voltage;
        g[2 * k + 1] = -v - gaps_[k].threshold_voltage;
      } else {
        g[2 * k] = state_[k].sign * v - gaps_[k].extinction_voltage();
        g[2 * k + 1] = 1.0;
      }
    }
  }

  void accumulate(double t, std::span<const double> x) {
    for (std::size_t k = 0; k < gaps_.size(); ++k) {
      Gap& g = state_[k];
      if (g.sign == 0 || t <= g.last_t) continue;
      const double v = voltage(g, x), i = current(k, v);
      const double dt = t - g.last_t;
      g.event.charge += 0.5 * (std::abs(i) + std::abs(g.last_current)) * dt;
      g.event.energy += 0.5 * (v * i + g.last_power) * dt;
      g.event.peak_current = std::max(g.event.peak_current, std::abs(i));
      g.last_t = t;
      g.last_current = i;
      g.last_power = v * i;
    }
  }

  bool switch_gaps(double t, std::span<const double> x, std::span<const int> found) {
    bool changed = false;
    for (std::size_t k = 0; k < gaps_.size(); ++k) {
      if (!found[2 * k] && !found[2 * k + 1]) continue;
      Gap& g = state_[k];
      const double v = voltage(g, x);
      if (g.recovering) {
        // Recovered: open again, and struck at once where the film is already above its
        // threshold (the root functions change either way: IDA restarts).
        g.recovering = false;
        changed = true;
        if (std::abs(v) < gaps_[k].threshold_voltage) continue;
      }
      if (g.sign == 0) {
        strike(k, t, v, v >= 0.0 ? 1 : -1, false);
      } else {
        accumulate(t, x);
        g.event.end = t;
        discharges_.push_back(g.event);
        g.sign = 0;
        --burning_;
        if (gaps_[k].recovery_time > 0.0) {
          g.recovering = true;
          g.held_until = t + gaps_[k].recovery_time;
        }
      }
      changed = true;
    }
    if (changed) restamp();
    return changed;
  }

  // G = the network's own conductances + 1/R_arc across every burning gap.
  void restamp() {
    dae_.conductance = base_conductance_;
    const std::size_t n = dae_.size;
    for (std::size_t k = 0; k < gaps_.size(); ++k) {
      const Gap& g = state_[k];
      if (g.sign == 0) continue;
      const double y = 1.0 / gaps_[k].arc_resistance;
      if (g.a != kGround) dae_.conductance[(g.a - 1) * n + g.a - 1] += y;
      if (g.b != kGround) dae_.conductance[(g.b - 1) * n + g.b - 1] += y;
      if (g.a != kGround && g.b != kGround) {
        dae_.conductance[(g.a - 1) * n + g.b - 1] -= y;
        dae_.conductance[(g.b - 1) * n + g.a - 1] -= y;
      }
    }
  }

  const std::vector<BreakdownGap>& gaps_;
  LinearDae& dae_;
  std::vector<double> base_conductance_;
  std::vector<Gap> state_;
  std::vector<Discharge> discharges_;
  int burning_ = 0;
  DaeSwitching switching_;
};

}  // namespace

TransientSolution native_transient(const Network& network, const TransientOptions& options) {
  const std::vector<double> times = transient_times(options);
  const FloatingReport report = find_floating(network, Analysis::ac);
  const std::size_t n = network.node_count();
  const std::span<const Element> elements = network.elements();
  std::vector<std::size_t> branch(elements.size(), 0);
  std::size_t unknowns = n - 1;
  std::vector<double> breakpoints;
  const bool from_rest = options.initial_voltages.empty();
  if (!from_rest && options.initial_voltages.size() != n)
    throw std::invalid_argument("electrics: initial_voltages must have one value per node");
  for (std::size_t k = 0; k < elements.size(); ++k) {
    const Element& e = elements[k];
    if (e.kind == ElementKind::voltage_source) branch[k] = unknowns++;
    if (e.kind == ElementKind::voltage_source || e.kind == ElementKind::current_source) {
      if (from_rest && source_value_at(e, 0.0) != 0.0)
        throw std::invalid_argument(
            "electrics: a transient starts from rest, so every source "
            "must be 0 at t = 0; '" +
            e.name + "' is not");
      const std::vector<double> corners = waveform_breakpoints(e, options.stop_time);
      breakpoints.insert(breakpoints.end(), corners.begin(), corners.end());
    }
  }
  std::sort(breakpoints.begin(), breakpoints.end());
  breakpoints.erase(std::unique(breakpoints.begin(), breakpoints.end()), breakpoints.end());

  LinearDae dae;
  dae.size = unknowns;
  dae.capacitance.assign(unknowns * unknowns, 0.0);
  dae.conductance.assign(unknowns * unknowns, 0.0);
  auto at = [&](std::vector<double>& m, std::size_t r, std::size_t c) -> double& {
    return m[r * unknowns + c];
  };
  auto stamp_admittance = [&](std::vector<double>& m, NodeId a, NodeId b, double y) {
    if (a != kGround) at(m, a - 1, a - 1) += y;
    if (b != kGround) at(m, b - 1, b - 1) += y;
    if (a != kGround && b != kGround) {
      at(m, a - 1, b - 1) -= y;
      at(m, b - 1, a - 1) -= y;
    }
  };
  for (std::size_t k = 0; k < elements.size(); ++k) {
    const Element& e = elements[k];
    if (e.is_open()) continue;
    switch (e.kind) {
      case ElementKind::resistor:
        stamp_admittance(dae.conductance, e.plus, e.minus, 1.0 / e.value);
        break;
      case ElementKind::capacitor:
        stamp_admittance(dae.capacitance, e.plus, e.minus, e.value);
        break;
      case ElementKind::voltage_source:
        // The branch current leaves `plus` and enters `minus`; the branch row reads
        // v(plus) − v(minus) = v(t).
        if (e.plus != kGround) {
          at(dae.conductance, e.plus - 1, branch[k]) += 1.0;
          at(dae.conductance, branch[k], e.plus - 1) += 1.0;
        }
        if (e.minus != kGround) {
          at(dae.conductance, e.minus - 1, branch[k]) -= 1.0;
          at(dae.conductance, branch[k], e.minus - 1) -= 1.0;
        }
        break;
      case ElementKind::current_source:
        break;  // the right-hand side only
    }
  }
  for (NodeId root : report.ties) at(dae.conductance, root - 1, root - 1) += 1.0 / kFloatingTieOhms;
  // Algebraic: the voltage sources' currents and nodes (a source fixes its node's voltage,
  // capacitor or not); the other nodes without a capacitor are found by IDA itself (C's
  // columns).
  dae.algebraic.assign(unknowns, false);
  for (std::size_t k = 0; k < elements.size(); ++k) {
    const Element& e = elements[k];
    if (e.kind != ElementKind::voltage_source) continue;
    dae.algebraic[branch[k]] = true;
    if (e.plus != kGround) dae.algebraic[e.plus - 1] = true;
    if (e.minus != kGround) dae.algebraic[e.minus - 1] = true;
  }
  // A grounded voltage source gives its node the source's slope at t = 0 (a floating one
  // leaves its nodes at 0: only their difference is known).
  dae.algebraic_slopes = [&elements](double t, std::span<double> slope) {
    for (const Element& e : elements) {
      if (e.kind != ElementKind::voltage_source) continue;
      const double rate = source_slope_at(e, t);
      if (e.minus == kGround && e.plus != kGround) slope[e.plus - 1] = rate;
      if (e.plus == kGround && e.minus != kGround) slope[e.minus - 1] = -rate;
    }
  };
  dae.initial_slope.assign(unknowns, 0.0);
  dae.algebraic_slopes(0.0, dae.initial_slope);
  dae.source = [&](double t, std::span<double> b) {
    std::fill(b.begin(), b.end(), 0.0);
    for (std::size_t k = 0; k < elements.size(); ++k) {
      const Element& e = elements[k];
      if (e.kind == ElementKind::voltage_source) {
        b[branch[k]] = source_value_at(e, t);
      } else if (e.kind == ElementKind::current_source) {
        // It draws its current out of `plus` and delivers it into `minus`.
        const double amps = source_value_at(e, t);
        if (e.plus != kGround) b[e.plus - 1] -= amps;
        if (e.minus != kGround) b[e.minus - 1] += amps;
      }
    }
  };
  if (!from_rest) {
    dae.initial_state.assign(unknowns, 0.0);
    for (NodeId node = 1; node < n; ++node) {
      if (!std::isfinite(options.initial_voltages[node]))
        throw std::invalid_argument("electrics: initial_voltages must be finite");
      dae.initial_state[node - 1] = options.initial_voltages[node];
    }
  }
  DaeOptions dae_options;
  dae_options.relative_tolerance = options.relative_tolerance;
  dae_options.absolute_tolerance = options.absolute_tolerance;
  dae_options.breakpoints = breakpoints;
  std::optional<GapSwitching> gaps;
  if (!options.gaps.empty()) {
    gaps.emplace(network, options.gaps, options.initial_voltages, dae);
    dae_options.switching = &gaps->switching();
    dae.source = [&, sources = dae.source](double t, std::span<double> b) {
      sources(t, b);
      gaps->add_sources(b);
    };
  }
  std::vector<std::vector<double>> x;
  try {
    x = integrate_linear_dae(dae, times, dae_options);
  } catch (const DaeError& e) {
    throw BackendError("native", e.what());
  }
  TransientSolution solution;
  solution.time = times;
  solution.floating = report.floating;
  if (gaps) {
    solution.gap_end = gaps->end_states();
    solution.discharges = gaps->finish(options.stop_time);
  }
  solution.node_voltages.resize(times.size());
  for (std::size_t s = 0; s < times.size(); ++s) {
    solution.node_voltages[s].assign(n, 0.0);
    for (NodeId node = 1; node < n; ++node) solution.node_voltages[s][node] = x[s][node - 1];
  }
  return solution;
}

}  // namespace bearingsim::electrics::detail
