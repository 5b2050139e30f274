// The "native" backend: modified nodal analysis (MNA) on Eigen sparse matrices.
//
// Unknowns are the voltages of nodes 1..n-1 (ground is eliminated) followed by one branch
// current per voltage source. The sparsity pattern depends on the topology only, so it is
// built and analysed (SparseLU::analyzePattern: column ordering, elimination tree) once per
// topology; a solve with new values refills the matrix in place and only refactorizes.
// (SimplicialLDLT instead of SparseLU for DC systems without voltage sources: see
// build_pattern.)
// Open elements (infinite resistors, zero capacitors) and the floating-island ties keep
// their slots in the pattern with a zero value, so a ball leaving contact changes values,
// never the pattern.
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "electrics/backend.hpp"

namespace bearingsim::electrics {

namespace {

constexpr const char* kBackendName = "native";

template <class Scalar>
Scalar source_phasor(const Element& e, Analysis analysis) {
  if constexpr (std::is_same_v<Scalar, double>) {
    return e.value;
  } else {
    if (analysis == Analysis::dc) return e.value;
    return std::polar(e.ac_magnitude, e.ac_phase_deg * std::numbers::pi / 180.0);
  }
}

template <class Scalar>
Scalar admittance(const Element& e, double omega) {
  if (e.is_open()) return Scalar(0.0);
  if (e.kind == ElementKind::resistor) return Scalar(1.0 / e.value);
  if constexpr (std::is_same_v<Scalar, double>) {
    return 0.0;  // a capacitor at DC: never stamped (see stamps_element)
  } else {
    return Scalar(0.0, omega * e.value);
  }
}

// Whether an element occupies matrix entries in this analysis. Current sources only ever
// touch the right-hand side; capacitors are absent at DC.
bool stamps_element(const Element& e, Analysis analysis) {
  return e.kind == ElementKind::resistor || e.kind == ElementKind::voltage_source ||
         (e.kind == ElementKind::capacitor && analysis == Analysis::ac);
}

template <class Scalar>
class NodalSystem {
 public:
  explicit NodalSystem(Analysis analysis) : analysis_(analysis) {}

  Solution<Scalar> solve(const Network& network, double omega) {
    if (!same_topology(network)) build_pattern(network);
    const FloatingReport report = find_floating(network, analysis_);
    assemble(network, report, omega);

    Solution<Scalar> solution;
    const std::size_t n = network.node_count();
    solution.node_voltages.assign(n, Scalar(0.0));
    solution.floating = report.floating;
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> x;
    if (unknowns_ > 0) {
      x = factorize_and_solve();
      if (!x.allFinite())
        throw BackendError(kBackendName, "the solution is not finite: values beyond double range");
    }
    for (NodeId node = 1; node < n; ++node) solution.node_voltages[node] = x[row(node)];
    for (std::size_t k = 0; k < network.element_count(); ++k) {
      const Element& e = network.element(k);
      if (e.kind == ElementKind::voltage_source)
        solution.source_currents.emplace(e.name, x[branch_row_[k]]);
      else if (e.kind == ElementKind::current_source)
        solution.source_currents.emplace(e.name, source_phasor<Scalar>(e, analysis_));
    }
    return solution;
  }

 private:
  // Matrix entries an element owns: value-array slots, -1 where a terminal is ground.
  struct Stamp {
    int plus_plus = -1, minus_minus = -1, plus_minus = -1, minus_plus = -1;
  };

  static Eigen::Index row(NodeId node) { return static_cast<Eigen::Index>(node) - 1; }

  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> factorize_and_solve() {
    if (use_ldlt_) {
      ldlt_.factorize(matrix_);
      if (ldlt_.info() != Eigen::Success)
        throw BackendError(kBackendName, "the nodal matrix is not positive definite");
      return ldlt_.solve(rhs_);
    }
    lu_.factorize(matrix_);
    if (lu_.info() != Eigen::Success)
      throw BackendError(kBackendName,
                         "the nodal matrix is singular (" + lu_.lastErrorMessage() + ")");
    return lu_.solve(rhs_);
  }

  // Topology signature: node count, then kind and terminals of every element. Compared in
  // full rather than hashed, so that a collision can never reuse a wrong pattern.
  bool same_topology(const Network& network) {
    signature_scratch_.clear();
    signature_scratch_.push_back(network.node_count());
    for (const Element& e : network.elements()) {
      signature_scratch_.push_back(static_cast<std::size_t>(e.kind));
      signature_scratch_.push_back(e.plus);
      signature_scratch_.push_back(e.minus);
    }
    return analysed_ && signature_scratch_ == signature_;
  }

  void build_pattern(const Network& network) {
    const std::size_t n = network.node_count();
    std::size_t branches = 0;
    branch_row_.assign(network.element_count(), -1);
    for (std::size_t k = 0; k < network.element_count(); ++k)
      if (network.element(k).kind == ElementKind::voltage_source)
        branch_row_[k] = static_cast<Eigen::Index>(n - 1 + branches++);
    unknowns_ = static_cast<Eigen::Index>(n - 1 + branches);

    std::vector<Eigen::Triplet<Scalar>> entries;
    auto add = [&](Eigen::Index r, Eigen::Index c) { entries.emplace_back(r, c, Scalar(1.0)); };
    // Every node's diagonal, even one touching nothing: that is where its floating tie goes.
    for (NodeId node = 1; node < n; ++node) add(row(node), row(node));
    for (std::size_t k = 0; k < network.element_count(); ++k) {
      const Element& e = network.element(k);
      if (!stamps_element(e, analysis_)) continue;
      const bool plus = e.plus != kGround, minus = e.minus != kGround;
      if (e.kind == ElementKind::voltage_source) {
        const Eigen::Index b = branch_row_[k];
        if (plus) {
          add(row(e.plus), b);
          add(b, row(e.plus));
        }
        if (minus) {
          add(row(e.minus), b);
          add(b, row(e.minus));
        }
      } else if (plus && minus) {
        add(row(e.plus), row(e.minus));
        add(row(e.minus), row(e.plus));
      }
    }
    matrix_.resize(unknowns_, unknowns_);
    matrix_.setFromTriplets(entries.begin(), entries.end());
    matrix_.makeCompressed();

    auto slot = [&](Eigen::Index r, Eigen::Index c) {
      const int* begin = matrix_.innerIndexPtr() + matrix_.outerIndexPtr()[c];
      const int* end = matrix_.innerIndexPtr() + matrix_.outerIndexPtr()[c + 1];
      return static_cast<int>(std::lower_bound(begin, end, static_cast<int>(r)) -
                              matrix_.innerIndexPtr());
    };
    diagonal_.assign(n, -1);
    for (NodeId node = 1; node < n; ++node) diagonal_[node] = slot(row(node), row(node));
    stamps_.assign(network.element_count(), Stamp{});
    for (std::size_t k = 0; k < network.element_count(); ++k) {
      const Element& e = network.element(k);
      if (!stamps_element(e, analysis_)) continue;
      Stamp& s = stamps_[k];
      const bool plus = e.plus != kGround, minus = e.minus != kGround;
      if (e.kind == ElementKind::voltage_source) {
        const Eigen::Index b = branch_row_[k];
        // Reuse the four slots: (plus, branch), (branch, plus), (minus, branch), (branch, minus).
        if (plus) {
          s.plus_plus = slot(row(e.plus), b);
          s.plus_minus = slot(b, row(e.plus));
        }
        if (minus) {
          s.minus_minus = slot(row(e.minus), b);
          s.minus_plus = slot(b, row(e.minus));
        }
      } else {
        if (plus) s.plus_plus = diagonal_[e.plus];
        if (minus) s.minus_minus = diagonal_[e.minus];
        if (plus && minus) {
          s.plus_minus = slot(row(e.plus), row(e.minus));
          s.minus_plus = slot(row(e.minus), row(e.plus));
        }
      }
    }
    rhs_.resize(unknowns_);
    // Without voltage sources a DC nodal matrix is a grounded conductance Laplacian (the
    // floating ties ground every island): symmetric positive definite, for which an LDL^T
    // factorization is stable without pivoting and several times cheaper than SparseLU,
    // whose per-factorization workspace dominates small systems. Voltage sources (zero
    // diagonal) and AC (complex symmetric, not Hermitian) need the pivoting LU.
    use_ldlt_ = std::is_same_v<Scalar, double> && unknowns_ == static_cast<Eigen::Index>(n - 1);
    if (unknowns_ > 0) {
      if (use_ldlt_)
        ldlt_.analyzePattern(matrix_);
      else
        lu_.analyzePattern(matrix_);
    }
    signature_ = signature_scratch_;
    analysed_ = true;
  }

  void assemble(const Network& network, const FloatingReport& report, double omega) {
    Scalar* values = matrix_.valuePtr();
    std::fill(values, values + matrix_.nonZeros(), Scalar(0.0));
    rhs_.setZero();
    auto add_at = [&](int slot, Scalar v) {
      if (slot >= 0) values[slot] += v;
    };
    for (std::size_t k = 0; k < network.element_count(); ++k) {
      const Element& e = network.element(k);
      const Stamp& s = stamps_[k];
      switch (e.kind) {
        case ElementKind::resistor:
        case ElementKind::capacitor: {
          if (!stamps_element(e, analysis_)) break;
          const Scalar y = admittance<Scalar>(e, omega);
          add_at(s.plus_plus, y);
          add_at(s.minus_minus, y);
          add_at(s.plus_minus, -y);
          add_at(s.minus_plus, -y);
          break;
        }
        case ElementKind::voltage_source:
          // KCL rows: the branch current leaves `plus`, enters `minus`;
          // branch row: v(plus) - v(minus) = value.
          add_at(s.plus_plus, Scalar(1.0));
          add_at(s.plus_minus, Scalar(1.0));
          add_at(s.minus_minus, Scalar(-1.0));
          add_at(s.minus_plus, Scalar(-1.0));
          rhs_[branch_row_[k]] = source_phasor<Scalar>(e, analysis_);
          break;
        case ElementKind::current_source: {
          const Scalar amps = source_phasor<Scalar>(e, analysis_);
          if (e.plus != kGround) rhs_[row(e.plus)] -= amps;
          if (e.minus != kGround) rhs_[row(e.minus)] += amps;
          break;
        }
      }
    }
    for (NodeId root : report.ties) values[diagonal_[root]] += Scalar(1.0 / kFloatingTieOhms);
  }

  Analysis analysis_;
  bool analysed_ = false;
  std::vector<std::size_t> signature_;
  std::vector<std::size_t> signature_scratch_;
  Eigen::Index unknowns_ = 0;
  Eigen::SparseMatrix<Scalar> matrix_;  // column-major, compressed: what SparseLU wants
  bool use_ldlt_ = false;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<Scalar>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt_;
  Eigen::SparseLU<Eigen::SparseMatrix<Scalar>, Eigen::COLAMDOrdering<int>> lu_;
  std::vector<Stamp> stamps_;             // per element
  std::vector<int> diagonal_;             // per node (unused for ground)
  std::vector<Eigen::Index> branch_row_;  // per element: row of a voltage source's current
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> rhs_;
};

class NativeBackend final : public Backend {
 public:
  std::string name() const override { return kBackendName; }

  DcSolution solve_dc(const Network& network) override { return dc_.solve(network, 0.0); }

  AcSolution solve_ac(const Network& network, double frequency_hz) override {
    if (!std::isfinite(frequency_hz) || frequency_hz <= 0.0)
      throw std::invalid_argument("electrics: an AC solve needs a finite frequency > 0 Hz");
    AcSolution solution{ac_.solve(network, 2.0 * std::numbers::pi * frequency_hz)};
    solution.frequency_hz = frequency_hz;
    return solution;
  }

 private:
  NodalSystem<double> dc_{Analysis::dc};
  NodalSystem<std::complex<double>> ac_{Analysis::ac};
};

}  // namespace

namespace detail {
std::unique_ptr<Backend> make_native_backend() {
  return std::make_unique<NativeBackend>();
}
}  // namespace detail

}  // namespace bearingsim::electrics
