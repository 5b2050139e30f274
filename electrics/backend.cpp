#include "electrics/backend.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "support/registry.hpp"

namespace bearingsim::electrics {

namespace detail {
// Defined in each built-in backend's .cpp. Calling them from here is what keeps those
// object files in a static-library link.
std::unique_ptr<Backend> make_native_backend();
std::unique_ptr<Backend> make_ngspice_shared_backend();
std::unique_ptr<Backend> make_ngspice_batch_backend();
}  // namespace detail

namespace {

using BackendRegistry = support::Registry<Backend>;

// Function-local static: usable from other translation units' static initialisers.
BackendRegistry& registry() {
  static BackendRegistry instance("backend",
                                  {{"native", detail::make_native_backend},
                                   {"ngspice", detail::make_ngspice_shared_backend},
                                   {"ngspice-batch", detail::make_ngspice_batch_backend}});
  return instance;
}

}  // namespace

BackendError::BackendError(std::string backend, const std::string& message)
    : std::runtime_error("electrics backend '" + backend + "': " + message),
      backend_(std::move(backend)) {}

template <class Scalar>
Scalar Solution<Scalar>::source_current(std::string_view source_name) const {
  auto found = source_currents.find(source_name);
  if (found == source_currents.end())
    throw std::out_of_range("electrics: no source named '" + std::string(source_name) +
                            "' in the solution");
  return found->second;
}
template struct Solution<double>;
template struct Solution<std::complex<double>>;

TransientSolution Backend::solve_transient(const Network&, const TransientOptions&) {
  throw BackendError(name(), "this backend has no transient analysis");
}

std::vector<double> transient_times(const TransientOptions& o) {
  if (!(o.step > 0.0) || !(o.stop_time >= o.step) || !std::isfinite(o.stop_time))
    throw std::invalid_argument("electrics: a transient needs 0 < step <= stop_time, finite");
  if (!(o.relative_tolerance > 0.0) || !(o.absolute_tolerance > 0.0) ||
      !(o.current_tolerance >= 0.0))
    throw std::invalid_argument("electrics: a transient's tolerances must be positive");
  const auto steps = static_cast<std::size_t>(std::floor(o.stop_time / o.step + 1e-9));
  std::vector<double> times(steps + 1);
  for (std::size_t k = 0; k <= steps; ++k) times[k] = double(k) * o.step;
  return times;
}

void register_backend(const std::string& name, BackendFactory factory) {
  registry().add(name, std::move(factory));
}

std::unique_ptr<Backend> make_backend(const std::string& name) {
  return registry().make(name);
}

std::vector<std::string> backend_names() {
  return registry().names();
}

double resistance_between(Backend& backend, const Network& network, NodeId a, NodeId b) {
  network.node_name(a);  // an unknown node is an error, not an open circuit
  network.node_name(b);
  if (a == b) return 0.0;
  const ResistanceProbe probe = make_resistance_probe(network, a, b, Analysis::dc);
  if (!probe.connected) return std::numeric_limits<double>::infinity();
  const DcSolution solution = backend.solve_dc(probe.network);
  return solution.voltage(a) - solution.voltage(b);
}

double resistance_between(Backend& backend, const Network& network, std::string_view a,
                          std::string_view b) {
  return resistance_between(backend, network, network.node(a), network.node(b));
}

std::complex<double> impedance_between(Backend& backend, const Network& network, NodeId a, NodeId b,
                                       double frequency_hz) {
  network.node_name(a);
  network.node_name(b);
  if (a == b) return 0.0;
  const ResistanceProbe probe = make_resistance_probe(network, a, b, Analysis::ac);
  if (!probe.connected) return {std::numeric_limits<double>::infinity(), 0.0};
  const AcSolution solution = backend.solve_ac(probe.network, frequency_hz);
  return solution.voltage(a) - solution.voltage(b);
}

}  // namespace bearingsim::electrics
