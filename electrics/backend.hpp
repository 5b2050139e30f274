// Solver backends for electrics::Network and the registry that builds them by name.
//
// Built-in backends:
// - "native":        modified nodal analysis on Eigen sparse matrices (an LDL^T of its own
//                    for DC networks without voltage sources, Eigen's SparseLU otherwise),
//                    with the symbolic analysis cached per topology and no allocation in a
//                    repeated solve (solve_dc_into): the per-sample workhorse;
// - "ngspice":       libngspice in-process (one simulator per process, shared);
// - "ngspice-batch": the `ngspice -b` executable on a netlist file.
// All of them treat floating parts with find_floating (network.hpp), so they agree on every
// network, floating or not.
#pragma once

#include <complex>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "electrics/network.hpp"

namespace bearingsim::electrics {

// A solve that failed inside a backend (singular system, ngspice error, non-finite result).
// Network-level problems are reported before any backend runs, as std::invalid_argument or
// std::domain_error.
class BackendError : public std::runtime_error {
 public:
  BackendError(std::string backend, const std::string& message);
  const std::string& backend() const { return backend_; }

 private:
  std::string backend_;
};

template <class Scalar>
struct Solution {
  std::vector<Scalar> node_voltages;  // by NodeId; node_voltages[kGround] == 0
  // Per node: no conducting path to ground; its voltage is relative to its island's lowest
  // node (see find_floating), which reads 0.
  std::vector<bool> floating;
  // Current through every source, SPICE sign (from plus, through the source, to minus), by
  // element name. For a current source it is its own value.
  std::map<std::string, Scalar, std::less<>> source_currents;

  Scalar voltage(NodeId node) const { return node_voltages.at(node); }
  Scalar source_current(std::string_view source_name) const;
};

using DcSolution = Solution<double>;  // operating point, capacitors open
struct AcSolution : Solution<std::complex<double>> {
  double frequency_hz = 0.0;  // small-signal phasors at this frequency
};

// A transient analysis (Backend::solve_transient): the network from rest (every capacitor
// uncharged, every node at 0 V, as SPICE's `uic` with no initial conditions), driven by its
// sources' waveforms (Element::waveform; a source without one keeps its DC value), which
// must therefore all be 0 at t = 0; or, with TransientOptions::initial_voltages, from those
// node voltages (the capacitors charged to them, as SPICE's `.ic` with `uic`), the sources
// then free at t = 0 (a node a source fixes takes the source's value).
// A lubricated contact that can break down (docs/model.md, "Bearing currents"): across the
// film's capacitor an arc strikes when |v| reaches the threshold, burns with the voltage
// V_arc through R_arc, i = (v − s·V_arc)/R_arc (s the sign of v at breakdown), and goes out
// when |i| falls below I_ext, i.e. s·v below V_arc + R_arc·I_ext; the film then holds
// whatever its voltage for the recovery time (0: at once), then breaks down again at the
// threshold (at once if |v| is above it by then).
struct BreakdownGap {
  std::string capacitor;             // the film's capacitor element: the gap is across it
  double threshold_voltage = 0.0;    // [V] > 0
  double arc_voltage = 0.0;          // [V] >= 0
  double arc_resistance = 0.1;       // [Ω] > 0
  double extinction_current = 0.01;  // [A] >= 0; V_arc + R_arc·I_ext < threshold
  double recovery_time = 0.0;        // [s] >= 0 (ngspice: XSPICE parts, through its executable)
  // Its state at t = 0 where a transient goes on from an earlier one (docs/model.md §14.5):
  // burning with this sign (±1; 0: not), or held by a recovery begun before until
  // held_until (> 0; 0: not held).
  int burning_at_start = 0;
  double held_until = 0.0;  // [s]
  double extinction_voltage() const { return arc_voltage + arc_resistance * extinction_current; }
};

// One discharge through a gap.
struct Discharge {
  std::size_t gap = 0;        // index in TransientOptions::gaps
  double start = 0.0;         // [s] breakdown
  double end = 0.0;           // [s] extinction (the stop time if it still burns)
  double voltage = 0.0;       // [V] |v| at breakdown
  double peak_current = 0.0;  // [A] largest |i|
  double charge = 0.0;        // [C] ∫|i| dt
  double energy = 0.0;        // [J] ∫ v·i dt, dissipated in the arc
  bool continued = false;     // burning from t = 0: an earlier transient's arc going on
};
// A gap's state at a transient's end, where the next one can go on (BreakdownGap's
// burning_at_start and held_until).
struct GapEnd {
  int burning = 0;          // ±1: its arc still burns, with that sign; 0: open
  double held_until = 0.0;  // [s] on this transient's clock: recovering until then; 0: not
};

struct TransientOptions {
  double stop_time = 0.0;  // [s]
  double step = 0.0;       // [s] the solution is reported at k·step, k = 0 .. stop/step
  double relative_tolerance = 1e-8;
  double absolute_tolerance = 1e-12;  // [V] and [A]
  // [A] ngspice's abstol, its Newton test on the branch currents, where > 0 (else
  // absolute_tolerance): a drive's sources pass amperes at the edges (docs/model.md §14.3).
  double current_tolerance = 0.0;
  std::vector<BreakdownGap> gaps{};  // none: a linear network throughout
  // By NodeId (node_count() values, ground's ignored): the state at t = 0; empty: from rest.
  std::vector<double> initial_voltages{};
};
struct TransientSolution {
  std::vector<double> time;                        // [s]
  std::vector<std::vector<double>> node_voltages;  // [sample][NodeId], ground 0
  std::vector<bool> floating;         // per node: no path to ground even through capacitors
  std::vector<Discharge> discharges;  // through TransientOptions::gaps, in time order
  std::vector<GapEnd> gap_end;        // per gap, at stop_time
  double voltage(std::size_t sample, NodeId node) const {
    return node_voltages.at(sample).at(node);
  }
};
// The report times of a transient: k·step up to stop_time (within 1e-9 of a step).
std::vector<double> transient_times(const TransientOptions& options);

// One instance serves one thread at a time (it caches per-topology work); instances are
// independent, except that all "ngspice" instances share the process's one simulator and
// take turns on it.
class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  virtual DcSolution solve_dc(const Network& network) = 0;
  // solve_dc into `solution`, whose storage is reused: for a caller that solves the same
  // network again and again (once per sample), so that nothing need be allocated once the
  // solution has its sizes and source names. The result is solve_dc's, to the last digit;
  // on an exception `solution` is unspecified. The default assigns solve_dc's result.
  virtual void solve_dc_into(const Network& network, DcSolution& solution) {
    solution = solve_dc(network);
  }
  // Sources contribute their AC phasors only; frequency_hz must be finite and > 0.
  virtual AcSolution solve_ac(const Network& network, double frequency_hz) = 0;
  // Node voltages over time (see TransientOptions). The default throws BackendError: a
  // backend without a transient analysis says so.
  virtual TransientSolution solve_transient(const Network& network,
                                            const TransientOptions& options);
};

// --- interruption ---------------------------------------------------------------------
// support::request_interrupt() (support/interrupt.hpp, the run's SIGINT/SIGTERM handler) asks
// a running solve to stop: an `ngspice -b` child is killed at once and its solve throws
// BackendError("... interrupted"), instead of waiting for it to finish or time out.

// --- registry (LAMMPS style: a factory per name, instances built from a string) -------

using BackendFactory = std::function<std::unique_ptr<Backend>()>;

// Throws std::invalid_argument if the name is taken.
void register_backend(const std::string& name, BackendFactory factory);
// Throws support::UnknownName (a std::invalid_argument) listing the known names and the
// nearest one if `name` is unknown (support/registry.hpp).
std::unique_ptr<Backend> make_backend(const std::string& name);
std::vector<std::string> backend_names();  // sorted

// For backends defined outside this library: a static object of this type in a .cpp that
// the executable links directly registers the backend before main(). (The built-in
// backends are registered explicitly instead, by make_backend itself, since a static
// library drops object files nothing refers to, registration objects and all.)
struct BackendRegistration {
  BackendRegistration(const std::string& name, BackendFactory factory) {
    register_backend(name, std::move(factory));
  }
};

// --- measurements ---------------------------------------------------------------------

// DC resistance between two nodes with every independent source zeroed (see
// make_resistance_probe): +infinity when no conducting path joins them, 0 for a == b,
// never NaN.
double resistance_between(Backend& backend, const Network& network, NodeId a, NodeId b);
double resistance_between(Backend& backend, const Network& network, std::string_view a,
                          std::string_view b);

// Impedance between two nodes at a frequency (capacitors conduct); complex infinity
// (+inf, 0) when nothing joins them.
std::complex<double> impedance_between(Backend& backend, const Network& network, NodeId a, NodeId b,
                                       double frequency_hz);

}  // namespace bearingsim::electrics
