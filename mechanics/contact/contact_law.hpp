// The contact law of docs/model.md §2: a spring–dashpot normal force (linear, or the power law
// Fn = K·δ^N of bearing theory), a tangential spring with history capped by Coulomb.
//
// The law and the enabled effects are template parameters, so that the kernel used in the
// DEM loop is chosen once at set-up and an effect that is off costs nothing per contact.
#pragma once

#include <cmath>

namespace bearingsim::mechanics {

enum class ContactLawKind { linear, power };

// Which velocity a ball–race micro-contact's normal damper acts on (docs/model.md §2.4).
// micro_contact: the contact's own overlap rate, which in rolling is mostly the rate at which
// the ball runs over the race's particles (the paper); ball_approach: the ball's approach to
// the race body along its ray, projected on the contact normal (a smooth race's damper).
enum class NormalDamping { micro_contact, ball_approach };

struct ContactSettings {
  ContactLawKind law = ContactLawKind::linear;
  double exponent = 1.5;            // N of the power law (ignored by the linear law)
  double reference_overlap = 1e-5;  // [m] the power law matches the linear law here
  double friction = 0.1;            // Coulomb coefficient µ
  double damping_ratio = 1.0;       // ζ, 1 = critical (the paper)
  NormalDamping normal_damping = NormalDamping::micro_contact;  // ball–race contacts only
  double exponent_used() const { return law == ContactLawKind::linear ? 1.0 : exponent; }
};

// Kn of the paper for two disks of radii ai, aj and pair modulus E (docs/model.md §2.3).
inline double linear_normal_stiffness(double pair_modulus, double ai, double aj) {
  return 4.0 * pair_modulus * ai * aj / (ai + aj);
}
// Kt/Kn of the paper: (1 − ν)/(1 − ν/2).
inline double tangential_stiffness_ratio(double nu) {
  return (1.0 - nu) / (1.0 - 0.5 * nu);
}
// The modulus of a pair of materials in Kn: 2/(1/Ei + 1/Ej) (docs/model.md §2.3, an assumption).
inline double pair_modulus(double Ei, double Ej) {
  return 2.0 / (1.0 / Ei + 1.0 / Ej);
}

// Law objects: force(K, δ) and the square root of the tangent stiffness dF/dδ (what the
// critical damping coefficient 2ζ·sqrt(k·m*) needs). sqrt_k is sqrt(K), precomputed.
struct LinearLaw {
  double force(double k, double delta) const { return k * delta; }
  double tangent(double k, double /*delta*/) const { return k; }
  double sqrt_tangent(double /*k*/, double sqrt_k, double /*delta*/) const { return sqrt_k; }
  double energy(double k, double delta) const { return 0.5 * k * delta * delta; }
};
struct HertzLaw {  // N = 3/2, without a pow() call
  double force(double k, double delta) const { return k * delta * std::sqrt(delta); }
  double tangent(double k, double delta) const { return 1.5 * k * std::sqrt(delta); }
  double sqrt_tangent(double /*k*/, double sqrt_k, double delta) const {
    return sqrt_k * std::sqrt(1.5 * std::sqrt(delta));
  }
  double energy(double k, double delta) const { return 0.4 * k * delta * delta * std::sqrt(delta); }
};
struct PowerLaw {
  double exponent = 1.5;
  double force(double k, double delta) const { return k * std::pow(delta, exponent); }
  double tangent(double k, double delta) const {
    return exponent * k * std::pow(delta, exponent - 1.0);
  }
  double sqrt_tangent(double k, double /*sqrt_k*/, double delta) const {
    return std::sqrt(tangent(k, delta));
  }
  double energy(double k, double delta) const {
    return k * std::pow(delta, exponent + 1.0) / (exponent + 1.0);
  }
};

// The stiffness K of a pair under a law: the linear Kn, or for the power law the K that
// gives the same force as the linear law at the reference overlap (so that overlaps stay
// comparable): K = Kn·δref^(1−N).
inline double law_stiffness(const ContactSettings& s, double linear_kn) {
  if (s.law == ContactLawKind::linear) return linear_kn;
  return linear_kn * std::pow(s.reference_overlap, 1.0 - s.exponent);
}

// Per-pair constants of the kernel.
struct PairConstants {
  double k = 0.0;          // K (linear Kn, or power-law K)
  double sqrt_k = 0.0;     // sqrt(K)
  double kt_ratio = 0.0;   // Kt/Kn
  double damp_coef = 0.0;  // 2ζ·sqrt(m*): c = damp_coef·sqrt(k_tangent)
};

struct ContactForce {
  double normal = 0.0;      // Fn ≥ 0 along n (pushes i away from j)
  double tangential = 0.0;  // Ft along t
};

// One contact: overlap δ > 0, relative velocity of i's contact point with respect to j's,
// vn = v·n (> 0 when separating), vt = v·t; ut is the contact's tangential spring, updated.
template <class Law, bool kFriction, bool kDamping>
inline ContactForce contact_force(const Law& law, const PairConstants& c, double mu, double delta,
                                  double vn, double vt, double dt, double& ut) {
  ContactForce f;
  f.normal = law.force(c.k, delta);
  double sqrt_kt = 0.0;
  if constexpr (kDamping) {
    sqrt_kt = law.sqrt_tangent(c.k, c.sqrt_k, delta);
    f.normal -= c.damp_coef * sqrt_kt * vn;
  }
  if (f.normal < 0.0) f.normal = 0.0;  // contacts push, never pull
  if constexpr (kFriction) {
    const double kt = c.kt_ratio * law.tangent(c.k, delta);
    ut += vt * dt;
    double damping_force = 0.0;
    if constexpr (kDamping) damping_force = c.damp_coef * std::sqrt(c.kt_ratio) * sqrt_kt * vt;
    const double trial = -kt * ut - damping_force;
    const double cap = mu * f.normal;
    if (std::abs(trial) > cap) {
      f.tangential = std::copysign(cap, trial);
      // Sliding: the spring is reset to what the capped force implies, so that it does
      // not keep winding up while the contact slips.
      ut = kt > 0.0 ? -(f.tangential + damping_force) / kt : 0.0;
    } else {
      f.tangential = trial;
    }
  }
  return f;
}

}  // namespace bearingsim::mechanics
