#include "mechanics/statics/elastic_static_solver.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace bearingsim::mechanics {
namespace {

using Clock = std::chrono::steady_clock;
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Vector = Eigen::VectorXd;

double since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Which unknown each particle's x, y, θ is (−1: fixed). The shaft's x, y are unknowns 0
// and 1; a shaft-carried particle's x, y are the shaft's (its rotation is the drive's);
// a clamped particle has none. Every other particle has three unknowns of its own.
struct Unknowns {
  std::vector<int> of;        // 3 per particle
  std::vector<char> carried;  // by the shaft
  int size = 2;
  long loose = 0;  // particles of bonded clusters that nothing holds (left where they are)
};

// The bonded clusters (union–find over the bonds) that hold no clamped and no
// shaft-carried particle: nothing holds them, so at rest they carry no load and stay where
// they are (a stiffness matrix with their rigid motions would be singular).
std::vector<char> loose_particles(const ElasticBearing& bearing) {
  const BondedBody& bb = bearing.solid();
  const std::size_t n = bb.size();
  std::vector<int> parent(n);
  for (std::size_t i = 0; i < n; ++i) parent[i] = int(i);
  auto root = [&](int i) {
    while (parent[std::size_t(i)] != i)
      i = parent[std::size_t(i)] = parent[std::size_t(parent[std::size_t(i)])];
    return i;
  };
  for (std::size_t b = 0; b < bb.bond_count(); ++b) {
    const int a = root(bb.bond_i(b)), c = root(bb.bond_j(b));
    if (a != c) parent[std::size_t(a)] = c;
  }
  std::vector<char> held(n, 0), loose(n, 0);
  for (int i : bearing.clamped()) held[std::size_t(root(i))] = 1;
  for (int i : bearing.shaft_carried()) held[std::size_t(root(i))] = 1;
  for (std::size_t i = 0; i < n; ++i) loose[i] = !held[std::size_t(root(int(i)))];
  return loose;
}

Unknowns number_unknowns(const ElasticBearing& bearing) {
  const std::size_t n = bearing.solid().size();
  Unknowns u;
  u.of.assign(3 * n, -1);
  u.carried.assign(n, 0);
  std::vector<char> clamped = loose_particles(bearing);
  for (std::size_t i = 0; i < n; ++i) u.loose += clamped[i];
  for (int i : bearing.clamped()) clamped[std::size_t(i)] = 1;
  for (int i : bearing.shaft_carried()) u.carried[std::size_t(i)] = 1;
  for (std::size_t i = 0; i < n; ++i) {
    if (clamped[i]) continue;
    if (u.carried[i]) {
      u.of[3 * i] = 0;
      u.of[3 * i + 1] = 1;
      continue;
    }
    for (int c = 0; c < 3; ++c) u.of[3 * i + c] = u.size++;
  }
  return u;
}

// The beams' stiffness about the packing (docs/model.md §3.1, linearised): with n the bond's
// direction, t = (−n_y, n_x), the stretch s = n·(u_j − u_i) and the end rotations against
// the chord β = θ − t·(u_j − u_i)/L, U = ½(EA/L)s² + (EI/L)(2β_i² + 2β_iβ_j + 2β_j²), whose
// Hessian in (x_i, y_i, θ_i, x_j, y_j, θ_j) is assembled for every bond. Also an explicit
// (zero) x–y block for every free particle and the shaft, where the contacts add theirs.
SparseMatrix bond_stiffness(const ElasticBearing& bearing, const Unknowns& unknowns,
                            std::vector<double>& ref_x, std::vector<double>& ref_y) {
  const BondedBody& bb = bearing.solid();
  const std::size_t n = bb.size();
  ref_x.resize(n);
  ref_y.resize(n);
  for (std::size_t i = 0; i < n; ++i) bearing.reference_position(i, ref_x[i], ref_y[i]);
  std::vector<Eigen::Triplet<double, int>> triplets;
  triplets.reserve(36 * bb.bond_count() + 4 * n);
  for (std::size_t b = 0; b < bb.bond_count(); ++b) {
    const int i = bb.bond_i(b), j = bb.bond_j(b);
    const BeamStiffness k = bb.bond_stiffness(b);
    const double dx = ref_x[j] - ref_x[i], dy = ref_y[j] - ref_y[i];
    const double L = std::hypot(dx, dy), nx = dx / L, ny = dy / L;
    const double tx = -ny / L, ty = nx / L;
    const double gs[6] = {-nx, -ny, 0.0, nx, ny, 0.0};
    const double gi[6] = {tx, ty, 1.0, -tx, -ty, 0.0};
    const double gj[6] = {tx, ty, 0.0, -tx, -ty, 1.0};
    int dof[6];
    for (int c = 0; c < 3; ++c) {
      dof[c] = unknowns.of[3 * std::size_t(i) + c];
      dof[3 + c] = unknowns.of[3 * std::size_t(j) + c];
    }
    for (int r = 0; r < 6; ++r) {
      if (dof[r] < 0) continue;
      for (int c = 0; c < 6; ++c) {
        if (dof[c] < 0) continue;
        const double v = k.axial * gs[r] * gs[c] +
                         k.bending * (4.0 * gi[r] * gi[c] + 2.0 * (gi[r] * gj[c] + gj[r] * gi[c]) +
                                      4.0 * gj[r] * gj[c]);
        triplets.emplace_back(dof[r], dof[c], v);
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const int x = unknowns.of[3 * i], y = unknowns.of[3 * i + 1];
    if (x < 0 || unknowns.carried[i]) continue;
    triplets.emplace_back(x, x, 0.0);
    triplets.emplace_back(x, y, 0.0);
    triplets.emplace_back(y, x, 0.0);
    triplets.emplace_back(y, y, 0.0);
  }
  for (int a : {0, 1})
    for (int b : {0, 1}) triplets.emplace_back(a, b, 0.0);
  SparseMatrix K(unknowns.size, unknowns.size);
  K.setFromTriplets(triplets.begin(), triplets.end());
  K.makeCompressed();
  return K;
}

// One closed ball–particle contact of the last residual: its unit normal n (from the
// particle to the ball), its tangent stiffness dF/dδ and the particle's unknowns.
struct ActiveContact {
  int ball = 0, x = -1, y = -1;
  double nx = 0.0, ny = 0.0, stiffness = 0.0;
};

class ElasticStatics {
 public:
  ElasticStatics(ElasticBearing& bearing, const ElasticStaticOptions& options)
      : bearing_(bearing), options_(options), unknowns_(number_unknowns(bearing)) {
    const BondedBody& bb = bearing.solid();
    const int Z = bearing.balls();
    const auto& drive = bearing.config().drive;
    t_ = std::max(bearing.time(), drive.load_ramp);  // the full load
    load_ = std::max(1.0, std::hypot(drive.load_x, drive.load_y));
    for (double a : bb.radius()) mean_radius_ += a / double(bb.size());
    for (int b = 0; b < Z; ++b) {
      const double r = std::hypot(bearing.ball_x()[b], bearing.ball_y()[b]);
      ex_.push_back(bearing.ball_x()[b] / r);
      ey_.push_back(bearing.ball_y()[b] / r);
      radius_.push_back(r);
    }
    px_.resize(bb.size());
    py_.resize(bb.size());
    pt_.resize(bb.size());
    bx_.resize(std::size_t(Z));
    by_.resize(std::size_t(Z));
    exponent_ = bearing.config().contact.exponent_used();
    // A ball–particle contact's stiffness at a mean particle (docs/model.md §2.3).
    contact_stiffness_ =
        law_stiffness(bearing.config().contact,
                      linear_normal_stiffness(bearing.config().ball_material.youngs_modulus,
                                              bearing.geometry().ball_radius, mean_radius_));
  }

  StaticEquilibrium solve(ElasticStaticFacts& facts);

 private:
  // Residual at (u, r): F the net force on every unknown (torques on θ), G each ball's
  // along its ray; and the active contacts. Returns the scaled max-norm.
  double residual(const Vector& u, const Vector& r, Vector& F, Vector& G);
  double merit(const Vector& F, const Vector& G) const;
  void assemble(const SparseMatrix& K0, SparseMatrix& A, std::vector<Vector>& B, Vector& C) const;

  ElasticBearing& bearing_;
  ElasticStaticOptions options_;
  Unknowns unknowns_;
  std::vector<double> ref_x_, ref_y_;
  std::vector<double> ex_, ey_, radius_;
  std::vector<double> px_, py_, pt_, bx_, by_;
  std::vector<ActiveContact> contacts_;
  std::vector<char> is_rotation_;
  double t_ = 0.0, load_ = 1.0, mean_radius_ = 0.0, exponent_ = 1.0, contact_stiffness_ = 1.0;
  double residual_s_ = 0.0;
  long evaluations_ = 0;
};

double ElasticStatics::residual(const Vector& u, const Vector& r, Vector& F, Vector& G) {
  const auto start = Clock::now();
  const BondedBody& bb = bearing_.solid();
  const std::size_t n = bb.size();
  const int Z = bearing_.balls();
  for (std::size_t i = 0; i < n; ++i) {
    const int x = unknowns_.of[3 * i];
    const bool own = x >= 0 && !unknowns_.carried[i];
    px_[i] = ref_x_[i] + (own ? u[x] : 0.0);
    py_[i] = ref_y_[i] + (own ? u[x + 1] : 0.0);
    pt_[i] = own ? u[x + 2] : 0.0;
  }
  for (int b = 0; b < Z; ++b) {
    bx_[std::size_t(b)] = r[b] * ex_[std::size_t(b)];
    by_[std::size_t(b)] = r[b] * ey_[std::size_t(b)];
  }
  ElasticBearing::StaticPose pose;
  pose.t = t_;
  pose.shaft_x = u[0];
  pose.shaft_y = u[1];
  pose.ball_x = bx_;
  pose.ball_y = by_;
  pose.particle_x = px_;
  pose.particle_y = py_;
  pose.particle_theta = pt_;
  bearing_.set_static_configuration(pose);
  bearing_.request_recording();
  bearing_.compute_forces();
  ++evaluations_;
  F.setZero(unknowns_.size);
  const auto fx = bb.force_x(), fy = bb.force_y(), tq = bb.torque();
  for (std::size_t i = 0; i < n; ++i) {
    const int x = unknowns_.of[3 * i];
    if (x < 0 || unknowns_.carried[i]) continue;  // the shaft takes the carried ones' loads
    F[x] = fx[i];
    F[x + 1] = fy[i];
    F[x + 2] = tq[i];
  }
  F[0] = bearing_.shaft_force_x();
  F[1] = bearing_.shaft_force_y();
  G.resize(Z);
  for (int b = 0; b < Z; ++b)
    G[b] = bearing_.ball_force_x()[std::size_t(b)] * ex_[std::size_t(b)] +
           bearing_.ball_force_y()[std::size_t(b)] * ey_[std::size_t(b)];
  // The active set: every closed contact of this configuration, with its tangent
  // stiffness dF/dδ = N·F/δ (exact for the linear and power laws of docs/model.md §2.3).
  contacts_.clear();
  const std::size_t inner_first = bearing_.part_offset(part_inner_ring);
  for (const MicroContact& m : bearing_.micro_contacts()) {
    const std::size_t p =
        m.race == inner_race ? inner_first + std::size_t(m.particle) : std::size_t(m.particle);
    const double dx = bx_[std::size_t(m.ball)] - bb.x()[p],
                 dy = by_[std::size_t(m.ball)] - bb.y()[p];
    const double d = std::hypot(dx, dy);
    const double delta = bearing_.geometry().ball_radius + bb.radius()[p] - d;
    if (!(delta > 0.0) || !(m.normal_force > 0.0)) continue;
    ActiveContact c;
    c.ball = m.ball;
    c.x = unknowns_.carried[p] ? -1 : unknowns_.of[3 * p];
    c.y = c.x < 0 ? -1 : c.x + 1;
    c.nx = dx / d;
    c.ny = dy / d;
    c.stiffness = exponent_ * m.normal_force / delta;
    contacts_.push_back(c);
  }
  residual_s_ += since(start);
  return merit(F, G);
}

// The scaled max-norm: forces over Fr/Z, torques over (Fr/Z)·(mean particle radius).
double ElasticStatics::merit(const Vector& F, const Vector& G) const {
  const double scale = load_ / double(bearing_.balls());
  double worst = 0.0;
  for (Eigen::Index k = 0; k < F.size(); ++k) {
    const bool rotation = is_rotation_[std::size_t(k)];
    worst = std::max(worst, std::abs(F[k]) / (rotation ? scale * mean_radius_ : scale));
  }
  for (Eigen::Index b = 0; b < G.size(); ++b) worst = std::max(worst, std::abs(G[b]) / scale);
  return worst;
}

// The Jacobian −∂(F, G)/∂(u, r) = [[A, B], [Bᵀ, C]]: A the beams' stiffness plus each
// contact's k·n·nᵀ on its particle, B (one column per ball) −k·(e·n)·n, C each ball's
// Σ k·(e·n)² along its ray e (k = dF/dδ; the change of n with the positions, F/d, is
// 1e-4 of k and left out: it costs an iteration, not the answer). A tiny stiffness on the
// shaft and on every ball (1e-9 of a contact's) keeps the matrix regular when a body has
// no contact; it is in the Jacobian only, so the solution does not see it.
void ElasticStatics::assemble(const SparseMatrix& K0, SparseMatrix& A, std::vector<Vector>& B,
                              Vector& C) const {
  const int Z = bearing_.balls();
  A = K0;
  B.assign(std::size_t(Z), Vector::Zero(unknowns_.size));
  C.setZero(Z);
  for (const ActiveContact& c : contacts_) {
    const std::size_t k = std::size_t(c.ball);
    const double en = ex_[k] * c.nx + ey_[k] * c.ny;
    C[c.ball] += c.stiffness * en * en;
    if (c.x < 0) continue;
    A.coeffRef(c.x, c.x) += c.stiffness * c.nx * c.nx;
    A.coeffRef(c.x, c.y) += c.stiffness * c.nx * c.ny;
    A.coeffRef(c.y, c.x) += c.stiffness * c.ny * c.nx;
    A.coeffRef(c.y, c.y) += c.stiffness * c.ny * c.ny;
    B[k][c.x] -= c.stiffness * en * c.nx;
    B[k][c.y] -= c.stiffness * en * c.ny;
  }
  const double regular = 1e-9 * contact_stiffness_;
  A.coeffRef(0, 0) += regular;
  A.coeffRef(1, 1) += regular;
  for (int b = 0; b < Z; ++b) C[b] += regular;
}

StaticEquilibrium ElasticStatics::solve(ElasticStaticFacts& facts) {
  const auto start = Clock::now();
  const int Z = bearing_.balls();
  const SparseMatrix K0 = bond_stiffness(bearing_, unknowns_, ref_x_, ref_y_);
  is_rotation_.assign(std::size_t(unknowns_.size), 0);
  for (std::size_t i = 0; i < bearing_.solid().size(); ++i)
    if (unknowns_.of[3 * i + 2] >= 0) is_rotation_[std::size_t(unknowns_.of[3 * i + 2])] = 1;
  facts.unknowns = unknowns_.size;
  facts.matrix_nonzeros = K0.nonZeros();

  // Initial guess: the packing as built; the shaft pressed in by what one micro-contact
  // would take of half the load and the balls half-way (as the rigid solver does): enough
  // closed contacts for a first Jacobian that holds the inner ring.
  const auto& drive = bearing_.config().drive;
  const double guess = std::pow(0.5 * load_ / contact_stiffness_, 1.0 / exponent_);
  Vector u = Vector::Zero(unknowns_.size), r(Z);
  u[0] = bearing_.shaft_x() + guess * drive.load_x / load_;
  u[1] = bearing_.shaft_y() + guess * drive.load_y / load_;
  for (int b = 0; b < Z; ++b) {
    const double along =
        (drive.load_x * ex_[std::size_t(b)] + drive.load_y * ey_[std::size_t(b)]) / load_;
    r[b] = radius_[std::size_t(b)] + 0.5 * guess * std::max(0.0, along);
  }
  // The inner ring moves with the shaft (rigidly, for the guess).
  for (std::size_t i = bearing_.part_offset(part_inner_ring); i < bearing_.solid().size(); ++i) {
    const int x = unknowns_.of[3 * i];
    if (x < 0 || unknowns_.carried[i]) continue;
    u[x] = u[0] - bearing_.shaft_x();
    u[x + 1] = u[1] - bearing_.shaft_y();
  }
  Vector F, G, F_try, G_try;
  double norm = residual(u, r, F, G);

  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> cholesky;
  {
    const auto analyse = Clock::now();
    cholesky.analyzePattern(K0);
    facts.analyse_s = since(analyse);
  }
  SparseMatrix A;
  std::vector<Vector> B;
  Vector C;
  StaticEquilibrium out;
  long iteration = 0;
  double last_step = 0.0;
  bool converged = false;
  const int m = Z;
  for (; iteration < options_.max_iterations; ++iteration) {
    if (norm < options_.tolerance && iteration > 0 && last_step < 1e-6 * mean_radius_) {
      converged = true;
      break;
    }
    assemble(K0, A, B, C);
    const auto factorise = Clock::now();
    cholesky.factorize(A);
    facts.factorise_s += since(factorise);
    ++facts.factorisations;
    if (cholesky.info() != Eigen::Success) break;
    // Schur complement on the balls: (C − BᵀA⁻¹B)·dr = G − BᵀA⁻¹F, du = A⁻¹(F − B·dr); a
    // ball unknown that no contact touches has a zero column.
    const Vector y0 = cholesky.solve(F);
    Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(unknowns_.size, m);
    Eigen::MatrixXd S = C.asDiagonal();
    for (int j = 0; j < m; ++j)
      if (B[std::size_t(j)].squaredNorm() > 0.0) Y.col(j) = cholesky.solve(B[std::size_t(j)]);
    Vector rhs = G;
    for (int i = 0; i < m; ++i) {
      rhs[i] -= B[std::size_t(i)].dot(y0);
      for (int j = 0; j < m; ++j) S(i, j) -= B[std::size_t(i)].dot(Y.col(j));
    }
    Vector dr = S.ldlt().solve(rhs);
    Vector du = y0 - Y * dr;
    // A body held by no contact yet (the guess too far off) would be sent far by the tiny
    // regularising stiffness: no rigid body moves more than a fifth of a mean particle
    // radius in one step, so contacts close on the way.
    double rigid_move = std::max(du.head(2).cwiseAbs().maxCoeff(), dr.cwiseAbs().maxCoeff());
    if (rigid_move > 0.2 * mean_radius_) {
      du *= 0.2 * mean_radius_ / rigid_move;
      dr *= 0.2 * mean_radius_ / rigid_move;
      rigid_move = 0.2 * mean_radius_;
    }
    // Backtracking on the scaled residual: contacts open and close along the step.
    double alpha = 1.0, best = norm;
    for (int halving = 0; halving < 12; ++halving, alpha *= 0.5) {
      const double trial = residual(u + alpha * du, r + alpha * dr, F_try, G_try);
      if (trial < norm || halving == 11) {
        best = trial;
        break;
      }
    }
    u += alpha * du;
    r += alpha * dr;
    F.swap(F_try);
    G.swap(G_try);
    norm = best;
    last_step = alpha * std::max(du.cwiseAbs().maxCoeff(), rigid_move);
  }
  if (!converged && norm < options_.tolerance && last_step < 1e-6 * mean_radius_) converged = true;
  // Leave the bearing at the solution, with its loads recorded (the last trial evaluated
  // there).
  norm = residual(u, r, F, G);
  facts.factor_nonzeros = long(cholesky.matrixL().nestedExpression().nonZeros());
  facts.active_contacts = long(contacts_.size());
  facts.residual_s = residual_s_;
  out.solver.converged = converged;
  out.solver.flag = converged ? 0 : 1;
  out.solver.iterations = iteration;
  out.solver.residual_evaluations = evaluations_;
  out.solver.residual_norm = norm;
  out.solver.message = converged ? "converged" : "not converged";
  out.shaft_x = u[0];
  out.shaft_y = u[1];
  for (int b = 0; b < Z; ++b)
    out.ball_radius.push_back(std::hypot(bx_[std::size_t(b)], by_[std::size_t(b)]));
  out.method =
      "Newton on the bonded rings' equilibrium (beams linearised about the packing, active set "
      "of ball–particle contacts, sparse LDLT with AMD ordering analysed once, balls by Schur "
      "complement, backtracking)";
  out.figures = {{"unknowns", double(facts.unknowns + Z)},
                 {"matrix_nonzeros", double(facts.matrix_nonzeros)},
                 {"factor_nonzeros", double(facts.factor_nonzeros)},
                 {"factorisations", double(facts.factorisations)},
                 {"active_contacts", double(facts.active_contacts)},
                 {"loose_particles", double(unknowns_.loose)},
                 {"analyse_s", facts.analyse_s},
                 {"factorise_s", facts.factorise_s},
                 {"residual_s", facts.residual_s}};
  out.seconds = since(start);
  return out;
}

}  // namespace

StaticEquilibrium solve_static_equilibrium(ElasticBearing& bearing,
                                           const ElasticStaticOptions& options,
                                           ElasticStaticFacts* facts) {
  ElasticStaticFacts local;
  ElasticStatics statics(bearing, options);
  return statics.solve(facts ? *facts : local);
}

}  // namespace bearingsim::mechanics
