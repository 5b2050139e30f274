// A linear DAE  C·x' + G·x = b(t)  integrated by SUNDIALS IDA (variable-order BDF): what a
// linear electrical network is in a transient analysis (modified nodal analysis: C holds the
// capacitors, G the conductances and voltage-source incidences, b the sources). The RAII
// wrapper of IDA is ida_solver.cpp, the only file that touches IDA's handles; no SUNDIALS
// type appears here.
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace bearingsim::electrics {

struct LinearDae {
  std::size_t size = 0;
  std::vector<double> capacitance;                            // C, size × size, row-major
  std::vector<double> conductance;                            // G, size × size, row-major
  std::function<void(double t, std::span<double> b)> source;  // b(t)
  // Per unknown: true when it is algebraic, i.e. fixed at every instant by the others and
  // the sources (no capacitor on it, a voltage source's node or current): left out of IDA's
  // error test, since from rest it starts with the wrong slope. Empty: every unknown
  // without an entry in its column of C.
  std::vector<bool> algebraic;
  // x'(0) of the algebraic unknowns where known (a voltage source's node follows the source's
  // slope); the differential unknowns' x'(0) are then made consistent by IDACalcIC. Empty: 0.
  std::vector<double> initial_slope;
  // The same just after a time t where the system restarts (a source's corner, a switch):
  // sets slope[j] for the algebraic unknowns it knows (the sources' right-hand slopes), and
  // leaves the others NaN. Empty: IDA's own slopes are kept.
  std::function<void(double t, std::span<double> slope)> algebraic_slopes;
  // x(0) (the algebraic unknowns among it are made consistent); empty: 0, from rest.
  std::vector<double> initial_state;
};

// Elements that switch when the state crosses a threshold (a film that breaks down, an arc
// that goes out): root functions g(t, x) tell where, IDA stops there exactly, and on_root
// may change the DAE (its G and b, which the integrator reads live); the integrator then
// restarts from that state (consistent slopes anew). While `stepping()` says so, `observe`
// sees the state after every internal step (to integrate a discharge's charge and energy).
struct DaeSwitching {
  std::size_t roots = 0;
  std::function<void(double t, std::span<const double> x, std::span<double> g)> root_functions;
  // `found[i]` is nonzero for the roots found at t; returns true when the DAE changed.
  std::function<bool(double t, std::span<const double> x, std::span<const int> found)> on_root;
  std::function<bool()> stepping;
  std::function<void(double t, std::span<const double> x)> observe;
};

struct DaeOptions {
  double relative_tolerance = 1e-8;
  double absolute_tolerance = 1e-12;
  double max_step = 0.0;            // [s]; 0: IDA's own choice
  std::vector<double> breakpoints;  // times the integrator stops at (source corners), sorted
  const DaeSwitching* switching = nullptr;  // none: a fixed linear DAE
};

// Thrown when IDA fails (flag and IDA's message in the text).
class DaeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// x(t) at every time of `times` (ascending, times[0] = 0), from rest: x(0) = 0, which is
// consistent only when b(0) = 0 (checked); or from LinearDae::initial_state; x'(0) from
// LinearDae::initial_slope and IDACalcIC. Dense matrices and a dense linear solver: for networks of
// up to a few hundred unknowns, like the bearing's. Returns one row per time.
std::vector<std::vector<double>> integrate_linear_dae(const LinearDae& dae,
                                                      std::span<const double> times,
                                                      const DaeOptions& options);

// Consistent values at t of C·x' + G·x = b(t) by one dense solve (what IDACalcIC's Newton
// iteration finds, where that does not converge): with D the differential unknowns (x_D held)
// and A the algebraic ones (their slopes x'_A given),
//   G[:, A]·x_A + C[:, D]·x'_D = b(t) − G[:, D]·x_D − C[:, A]·x'_A.
// Writes x_A into x and x'_D into slope; false (nothing written) when the system is singular.
bool consistent_values(const LinearDae& dae, double t, const std::vector<bool>& differential,
                       std::span<double> x, std::span<double> slope);

}  // namespace bearingsim::electrics
