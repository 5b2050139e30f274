#include "mechanics/bonded/bonded_body.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <utility>

#ifdef _OPENMP
#include <omp.h>
#define BONDED_OMP(text) _Pragma(text)
#else
#define BONDED_OMP(text)
#endif

namespace bearingsim::mechanics {

namespace {

// Below this size a second thread costs more in synchronisation than it saves.
constexpr std::size_t kMinParallelSize = 1024;

// The pairs of disks whose gap is below `max_gap`, i < j, sorted, through a uniform grid.
std::vector<std::pair<int, int>> touching_pairs(const Packing& p, double max_gap) {
  const std::size_t n = p.size();
  std::vector<std::pair<int, int>> pairs;
  if (n == 0) return pairs;
  const double rmax = *std::max_element(p.radius.begin(), p.radius.end());
  const double cell = 2.0 * rmax + max_gap;
  const auto [xmin, xmax] = std::minmax_element(p.x.begin(), p.x.end());
  const auto [ymin, ymax] = std::minmax_element(p.y.begin(), p.y.end());
  const double x0 = *xmin, y0 = *ymin;
  const int nx = std::max(1, static_cast<int>((*xmax - x0) / cell) + 1);
  const int ny = std::max(1, static_cast<int>((*ymax - y0) / cell) + 1);
  auto cell_of = [&](std::size_t i, int& cx, int& cy) {
    cx = std::clamp(static_cast<int>((p.x[i] - x0) / cell), 0, nx - 1);
    cy = std::clamp(static_cast<int>((p.y[i] - y0) / cell), 0, ny - 1);
  };
  std::vector<int> start(static_cast<std::size_t>(nx) * ny + 1, 0), items(n);
  for (std::size_t i = 0; i < n; ++i) {
    int cx, cy;
    cell_of(i, cx, cy);
    ++start[static_cast<std::size_t>(cy) * nx + cx + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    int cx, cy;
    cell_of(i, cx, cy);
    items[fill[static_cast<std::size_t>(cy) * nx + cx]++] = static_cast<int>(i);
  }
  for (std::size_t i = 0; i < n; ++i) {
    int cx, cy;
    cell_of(i, cx, cy);
    for (int yy = std::max(0, cy - 1); yy <= std::min(ny - 1, cy + 1); ++yy) {
      for (int xx = std::max(0, cx - 1); xx <= std::min(nx - 1, cx + 1); ++xx) {
        const std::size_t c = static_cast<std::size_t>(yy) * nx + xx;
        for (int k = start[c]; k < start[c + 1]; ++k) {
          const int j = items[k];
          if (j <= static_cast<int>(i)) continue;
          const double d = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]);
          if (d - p.radius[i] - p.radius[j] < max_gap) pairs.emplace_back(static_cast<int>(i), j);
        }
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

}  // namespace

bool crosses(const BondCut& cut, double ax, double ay, double bx, double by) {
  auto side = [](double px, double py, double qx, double qy, double rx, double ry) {
    return (qx - px) * (ry - py) - (qy - py) * (rx - px);
  };
  const double d1 = side(cut.x0, cut.y0, cut.x1, cut.y1, ax, ay);
  const double d2 = side(cut.x0, cut.y0, cut.x1, cut.y1, bx, by);
  const double d3 = side(ax, ay, bx, by, cut.x0, cut.y0);
  const double d4 = side(ax, ay, bx, by, cut.x1, cut.y1);
  return d1 * d2 < 0.0 && d3 * d4 < 0.0;
}

BondedBody::BondedBody(const Packing& packing, const BondedBodySettings& settings)
    : settings_(settings) {
  const std::size_t n = packing.size();
  if (n == 0) throw std::invalid_argument("bonded body: empty packing");
  if (!(settings.youngs_modulus > 0) || !(settings.radius_ratio > 0) ||
      !(settings.radius_ratio <= 1) || !(settings.depth > 0) || !(settings.density > 0) ||
      !(settings.bond_tolerance >= 0) || !(settings.bond_damping_ratio >= 0) ||
      !(settings.global_damping >= 0)) {
    throw std::invalid_argument("bonded body: non-physical settings");
  }
  x_ = packing.x;
  y_ = packing.y;
  radius_ = packing.radius;
  th_.assign(n, 0.0);
  co_.assign(n, 1.0);
  si_.assign(n, 0.0);
  vx_.assign(n, 0.0);
  vy_.assign(n, 0.0);
  w_.assign(n, 0.0);
  fx_.assign(n, 0.0);
  fy_.assign(n, 0.0);
  tq_.assign(n, 0.0);
  ext_fx_.assign(n, 0.0);
  ext_fy_.assign(n, 0.0);
  ext_tq_.assign(n, 0.0);
  mass_.resize(n);
  inertia_.resize(n);
  inv_mx_.resize(n);
  inv_my_.resize(n);
  inv_j_.resize(n);
  mean_radius_ = std::accumulate(radius_.begin(), radius_.end(), 0.0) / n;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = radius_[i];
    mass_[i] = settings.density * std::numbers::pi * a * a * settings.depth;
    inertia_[i] = 0.5 * mass_[i] * a * a;  // a cylinder about its axis
    inv_mx_[i] = inv_my_[i] = 1.0 / mass_[i];
    inv_j_[i] = 1.0 / inertia_[i];
  }

  auto pairs = touching_pairs(packing, settings.bond_tolerance * mean_radius_);
  if (!settings.cuts.empty())
    std::erase_if(pairs, [&](const std::pair<int, int>& pair) {
      for (const BondCut& cut : settings.cuts)
        if (crosses(cut, packing.x[pair.first], packing.y[pair.first], packing.x[pair.second],
                    packing.y[pair.second])) {
          cut_bonds_.push_back(pair);
          return true;
        }
      return false;
    });
  const std::size_t nb = pairs.size();
  bond_i_.resize(nb);
  bond_j_.resize(nb);
  bond_len_.resize(nb);
  bond_ka_.resize(nb);
  bond_kb_.resize(nb);
  bond_n0x_.resize(nb);
  bond_n0y_.resize(nb);
  bond_eta_a_.resize(nb);
  bond_eta_b_.resize(nb);
  const double zeta = settings.bond_damping_ratio;
  for (std::size_t b = 0; b < nb; ++b) {
    const auto [i, j] = pairs[b];
    const double dx = x_[j] - x_[i], dy = y_[j] - y_[i];
    const double len = std::hypot(dx, dy);
    const BeamStiffness k = beam_stiffness(settings.youngs_modulus, settings.radius_ratio,
                                           settings.depth, radius_[i], radius_[j], len);
    bond_i_[b] = i;
    bond_j_[b] = j;
    bond_len_[b] = len;
    bond_ka_[b] = k.axial;
    bond_kb_[b] = k.bending;
    bond_n0x_[b] = dx / len;
    bond_n0y_[b] = dy / len;
    // Two-body estimates of the bond's modes: axial sqrt(ka/m*); bending, its stiffest
    // (rotation and shear together) sqrt(6kb/J* + 12kb/(L² m*)). ζ = η·ω/2 at them.
    const double m_red = mass_[i] * mass_[j] / (mass_[i] + mass_[j]);
    const double j_red = inertia_[i] * inertia_[j] / (inertia_[i] + inertia_[j]);
    const double w_axial = std::sqrt(k.axial / m_red);
    const double w_bend =
        std::sqrt(6.0 * k.bending / j_red + 12.0 * k.bending / (len * len * m_red));
    bond_eta_a_[b] = 2.0 * zeta / w_axial;
    bond_eta_b_[b] = 2.0 * zeta / w_bend;
  }

  // Incidence in bond order (so every particle sums its bonds in a fixed order): the bonds
  // where p is the j end, listed; those where it is the i end, a range (sorted by i).
  jend_start_.assign(n + 1, 0);
  iend_start_.assign(n + 1, 0);
  for (std::size_t b = 0; b < nb; ++b) {
    ++iend_start_[bond_i_[b] + 1];
    ++jend_start_[bond_j_[b] + 1];
  }
  std::partial_sum(iend_start_.begin(), iend_start_.end(), iend_start_.begin());
  std::partial_sum(jend_start_.begin(), jend_start_.end(), jend_start_.begin());
  jend_bond_.resize(nb);
  std::vector<std::int32_t> fill(jend_start_.begin(), jend_start_.end() - 1);
  for (std::size_t b = 0; b < nb; ++b)
    jend_bond_[fill[bond_j_[b]]++] = static_cast<std::int32_t>(b);
  build_slots();
  summed_at_.assign(n, 0);
  select_kernels();
  compute_forces();
}

void BondedBody::build_slots() {
  const std::size_t n = size(), nb = bond_count();
  const std::size_t groups = (n + kLanes - 1) / kLanes;
  group_width_.assign(groups, 0);
  group_base_.assign(groups + 1, 0);
  group_first_i_.assign(groups, INT32_MAX);
  for (std::size_t p = 0; p < n; ++p) {
    const std::size_t g = p / kLanes;
    group_width_[g] = std::max<std::int32_t>(group_width_[g], std::int32_t(bonds_of(p)));
    if (jend_start_[p] < jend_start_[p + 1])
      group_first_i_[g] = std::min(group_first_i_[g], bond_i_[jend_bond_[jend_start_[p]]]);
  }
  for (std::size_t g = 0; g < groups; ++g)
    group_base_[g + 1] = group_base_[g] + std::int32_t(kLanes) * group_width_[g];
  // Slot values: 2b for bond b's i end, 2b + 1 for its j end; unused slots 2·nb, whose
  // loads are −0.0: added to any x it gives x (also x = +0.0), the same bits as a sum
  // without it.
  const auto unused = std::int32_t(2 * nb);
  slot_end_.assign(std::size_t(group_base_[groups]), unused);
  for (std::size_t p = 0; p < n; ++p) {
    std::int32_t slot = group_base_[p / kLanes] + std::int32_t(p % kLanes);
    for (std::int32_t e = jend_start_[p]; e < jend_start_[p + 1]; ++e, slot += kLanes)
      slot_end_[std::size_t(slot)] = 2 * jend_bond_[e] + 1;
    for (std::int32_t b = iend_start_[p]; b < iend_start_[p + 1]; ++b, slot += kLanes)
      slot_end_[std::size_t(slot)] = 2 * b;
  }
  end_fx_.assign(2 * nb + 1, -0.0);
  end_fy_.assign(2 * nb + 1, -0.0);
  end_tq_.assign(2 * nb + 1, -0.0);
}

BeamStiffness BondedBody::bond_stiffness(std::size_t b) const {
  return {bond_len_[b], bond_ka_[b], bond_kb_[b]};
}

void BondedBody::select_kernels() {
  if (settings_.bond_damping_ratio > 0) {
    bond_pass_ = &BondedBody::bond_pass<true>;
  } else {
    bond_pass_ = &BondedBody::bond_pass<false>;
  }
  if (settings_.global_damping > 0) {
    kick_drift_ = &BondedBody::kick_drift<true>;
    kick_only_ = &BondedBody::kick_only<true>;
    gather_kick_ = &BondedBody::gather_kick<true>;
  } else {
    kick_drift_ = &BondedBody::kick_drift<false>;
    kick_only_ = &BondedBody::kick_only<false>;
    gather_kick_ = &BondedBody::gather_kick<false>;
  }
}

int BondedBody::threads() const {
#ifdef _OPENMP
  if (size() < kMinParallelSize) return 1;
  return settings_.threads > 0 ? settings_.threads : omp_get_max_threads();
#else
  return 1;
#endif
}

void BondedBody::set_pose(std::size_t i, double x, double y, double theta) {
  forces_stale_ = true;
  x_[i] = x;
  y_[i] = y;
  th_[i] = theta;
  co_[i] = std::cos(theta);
  si_[i] = std::sin(theta);
}

void BondedBody::set_velocity(std::size_t i, double vx, double vy, double omega) {
  forces_stale_ = true;
  vx_[i] = vx;
  vy_[i] = vy;
  w_[i] = omega;
}

void BondedBody::translate(std::span<const int> group, double dx, double dy) {
  forces_stale_ = true;
  for (int i : group) {
    x_[i] += dx;
    y_[i] += dy;
  }
}

void BondedBody::fix(std::size_t i, bool x, bool y, bool rotation) {
  inv_mx_[i] = x ? 0.0 : 1.0 / mass_[i];
  inv_my_[i] = y ? 0.0 : 1.0 / mass_[i];
  inv_j_[i] = rotation ? 0.0 : 1.0 / inertia_[i];
}

void BondedBody::set_external_load(std::size_t i, double fx, double fy, double torque) {
  settle_resultants();  // the deferred sums belong to the loads as they were
  forces_stale_ = true;
  ext_fx_[i] = fx;
  ext_fy_[i] = fy;
  ext_tq_[i] = torque;
}

void BondedBody::group_force(std::span<const int> group, double& fx, double& fy) const {
  settle_resultants();
  fx = fy = 0.0;
  for (int i : group) {
    fx += fx_[i];
    fy += fy_[i];
  }
}

// --- the hot loop ----------------------------------------------------------------------------

namespace {

// The bond pass's arrays: bond constants, particle state, and the bonds' load slots.
struct BondPassData {
  const int *bi, *bj;
  const double *len, *ka, *kb, *n0x, *n0y, *eta_a, *eta_b;
  const double *x, *y, *c, *s, *vx, *vy, *w;
  double *fx, *fy, *tq;  // per bond end (2b: i, 2b + 1: j)
};

// Bonds [begin, end), vectorised: the two particles' states gathered lane by lane, the
// bond constants loaded and the loads stored contiguously (check with -fopt-info-vec:
// "loop vectorized" at this loop). Lanes compute exactly what the scalar loop did (no
// reassociation, and -ffp-contract=off: mechanics/CMakeLists.txt), so results are unchanged.
template <bool kBondDamping>
[[gnu::always_inline]] inline void bond_kernel(std::ptrdiff_t begin, std::ptrdiff_t end,
                                               const BondPassData& d) {
  const int* __restrict bi = d.bi;
  const int* __restrict bj = d.bj;
  const double* __restrict len = d.len;
  const double* __restrict ka = d.ka;
  const double* __restrict kb = d.kb;
  const double* __restrict n0x = d.n0x;
  const double* __restrict n0y = d.n0y;
  const double* __restrict eta_a = d.eta_a;
  const double* __restrict eta_b = d.eta_b;
  const double* __restrict x = d.x;
  const double* __restrict y = d.y;
  const double* __restrict c = d.c;
  const double* __restrict s = d.s;
  const double* __restrict vx = d.vx;
  const double* __restrict vy = d.vy;
  const double* __restrict w = d.w;
  double* __restrict fx = d.fx;
  double* __restrict fy = d.fy;
  double* __restrict tq = d.tq;
  // simd: the bonds are independent (each writes its own slots); with -fno-math-errno
  // (mechanics/CMakeLists.txt) sqrt has no error branch and the loop vectorises.
  BONDED_OMP("omp simd")
  for (std::ptrdiff_t b = begin; b < end; ++b) {
    const int i = bi[b], j = bj[b];
    const BeamStiffness k{len[b], ka[b], kb[b]};
    BeamEndLoads l;
    if constexpr (kBondDamping) {
      l = beam_end_loads<true>(k, n0x[b], n0y[b], x[i], y[i], c[i], s[i], x[j], y[j], c[j], s[j],
                               eta_a[b], eta_b[b], vx[i], vy[i], w[i], vx[j], vy[j], w[j]);
    } else {
      l = beam_end_loads<false>(k, n0x[b], n0y[b], x[i], y[i], c[i], s[i], x[j], y[j], c[j], s[j]);
    }
    // End 2b is i, 2b + 1 is j (the force negated: exact).
    fx[2 * b] = l.fx;
    fx[2 * b + 1] = -l.fx;
    fy[2 * b] = l.fy;
    fy[2 * b + 1] = -l.fy;
    tq[2 * b] = l.torque_i;
    tq[2 * b + 1] = l.torque_j;
  }
}

// The kernels compiled for the baseline x86-64 (2 lanes), AVX2 (4 lanes, hardware
// gathers) and AVX-512 (8 lanes), the one the CPU runs chosen when the program loads. The
// same IEEE operations on every path (AVX-512 has FMA, but -ffp-contract=off keeps a·b + c
// two roundings: mechanics/CMakeLists.txt), so all give the same bits.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define BONDED_CLONES [[gnu::target_clones("avx512f", "avx2", "default")]]
#else
#define BONDED_CLONES
#endif
BONDED_CLONES void bond_kernel_undamped(std::ptrdiff_t begin, std::ptrdiff_t end,
                                        const BondPassData& d) {
  bond_kernel<false>(begin, end, d);
}
BONDED_CLONES void bond_kernel_damped(std::ptrdiff_t begin, std::ptrdiff_t end,
                                      const BondPassData& d) {
  bond_kernel<true>(begin, end, d);
}

// This thread's share [begin, end) of n items, in thread order (as schedule(static)).
void thread_share(std::ptrdiff_t n, std::ptrdiff_t& begin, std::ptrdiff_t& end) {
#ifdef _OPENMP
  const std::ptrdiff_t nt = omp_get_num_threads(), t = omp_get_thread_num();
#else
  const std::ptrdiff_t nt = 1, t = 0;
#endif
  BondedBody::share_of(n, int(t), int(nt), begin, end);
}

// The particle passes work in chunks of this many particles: the chunk's resultants are
// summed, then kicked and drifted while its arrays are still in the L1 cache.
constexpr std::ptrdiff_t kChunk = 256;  // a multiple of kLanes

// The particles' arrays for the passes over particles (each iteration touches its own
// particle only: `omp simd` vectorises them).
struct ParticlePassData {
  double *x, *y, *th, *c, *s, *vx, *vy, *w;
  const double *fx, *fy, *tq, *imx, *imy, *ij;
};

// Half kick of one degree of freedom; mass-proportional damping on free ones only (a
// prescribed velocity stays).
template <bool kGlobalDamping>
inline double kicked(double v, double f, double inv_m, double h, double ch) {
  double out = v + h * f * inv_m;
  if constexpr (kGlobalDamping) out -= (inv_m > 0.0 ? ch : 0.0) * v;
  return out;
}

// Turns (c, s) by the angle a: cos a, sin a by series (|a| < 0.05 below the stable step:
// exact to rounding), then one Newton step towards unit length so that rounding does not
// accumulate over millions of steps.
inline void turn(double& c, double& s, double a) {
  const double a2 = a * a;
  const double ca = 1.0 - a2 * (0.5 - a2 * (1.0 / 24.0 - a2 * (1.0 / 720.0)));
  const double sa = a * (1.0 - a2 * (1.0 / 6.0 - a2 * (1.0 / 120.0 - a2 * (1.0 / 5040.0))));
  const double cn = c * ca - s * sa, sn = s * ca + c * sa;
  const double f = 1.5 - 0.5 * (cn * cn + sn * sn);
  c = cn * f;
  s = sn * f;
}

// What a pass over particles does to each: a half kick by h1; that kick and the drift by
// dt; or a half kick by h2 (the end of a step), then by h1 and the drift (the next one's
// start). Two kicks are two roundings, as in separate passes.
enum class ParticleMove { kick, kick_drift, kick_kick_drift };

template <bool kGlobalDamping>
[[gnu::always_inline]] inline void particle_kernel(std::ptrdiff_t begin, std::ptrdiff_t end,
                                                   const ParticlePassData& d, ParticleMove move,
                                                   double h2, double h1, double dt,
                                                   double damping) {
  double* __restrict px = d.x;
  double* __restrict py = d.y;
  double* __restrict pth = d.th;
  double* __restrict pc = d.c;
  double* __restrict ps = d.s;
  double* __restrict pvx = d.vx;
  double* __restrict pvy = d.vy;
  double* __restrict pw = d.w;
  const double* __restrict pfx = d.fx;
  const double* __restrict pfy = d.fy;
  const double* __restrict ptq = d.tq;
  const double* __restrict pimx = d.imx;
  const double* __restrict pimy = d.imy;
  const double* __restrict pij = d.ij;
  const double ch2 = damping * h2, ch1 = damping * h1;
  if (move == ParticleMove::kick) {
    BONDED_OMP("omp simd")
    for (std::ptrdiff_t i = begin; i < end; ++i) {
      pvx[i] = kicked<kGlobalDamping>(pvx[i], pfx[i], pimx[i], h1, ch1);
      pvy[i] = kicked<kGlobalDamping>(pvy[i], pfy[i], pimy[i], h1, ch1);
      pw[i] = kicked<kGlobalDamping>(pw[i], ptq[i], pij[i], h1, ch1);
    }
    return;
  }
  // The drift, after one kick (kTwice false) or two: a lambda so that each loop is
  // branch-free (omp simd does not if-convert the choice).
  auto kick_drift = [&]<bool kTwice>() {
    BONDED_OMP("omp simd")
    for (std::ptrdiff_t i = begin; i < end; ++i) {
      double vxi = pvx[i], vyi = pvy[i], wi = pw[i];
      if constexpr (kTwice) {
        vxi = kicked<kGlobalDamping>(vxi, pfx[i], pimx[i], h2, ch2);
        vyi = kicked<kGlobalDamping>(vyi, pfy[i], pimy[i], h2, ch2);
        wi = kicked<kGlobalDamping>(wi, ptq[i], pij[i], h2, ch2);
      }
      vxi = kicked<kGlobalDamping>(vxi, pfx[i], pimx[i], h1, ch1);
      vyi = kicked<kGlobalDamping>(vyi, pfy[i], pimy[i], h1, ch1);
      wi = kicked<kGlobalDamping>(wi, ptq[i], pij[i], h1, ch1);
      pvx[i] = vxi;
      pvy[i] = vyi;
      pw[i] = wi;
      px[i] += vxi * dt;
      py[i] += vyi * dt;
      pth[i] += wi * dt;
      turn(pc[i], ps[i], wi * dt);
    }
  };
  if (move == ParticleMove::kick_kick_drift)
    kick_drift.template operator()<true>();
  else
    kick_drift.template operator()<false>();
}

BONDED_CLONES void particle_kernel_undamped(std::ptrdiff_t begin, std::ptrdiff_t end,
                                            const ParticlePassData& d, ParticleMove move, double h2,
                                            double h1, double dt, double damping) {
  particle_kernel<false>(begin, end, d, move, h2, h1, dt, damping);
}
BONDED_CLONES void particle_kernel_damped(std::ptrdiff_t begin, std::ptrdiff_t end,
                                          const ParticlePassData& d, ParticleMove move, double h2,
                                          double h1, double dt, double damping) {
  particle_kernel<true>(begin, end, d, move, h2, h1, dt, damping);
}

// One call of the kernel for the damping chosen at set-up.
template <bool kGlobalDamping>
inline void move_particles(std::ptrdiff_t begin, std::ptrdiff_t end, const ParticlePassData& d,
                           ParticleMove move, double h2, double h1, double dt, double damping) {
  if constexpr (kGlobalDamping)
    particle_kernel_damped(begin, end, d, move, h2, h1, dt, damping);
  else
    particle_kernel_undamped(begin, end, d, move, h2, h1, dt, damping);
}

}  // namespace

// The arrays a particle's resultant is summed from, and where it goes.
struct BondedBody::GatherData {
  const std::int32_t *width, *base;        // per group of kLanes particles
  const std::int32_t* slot_end;            // the bond end each slot takes
  const double *fx, *fy, *tq;              // the bond ends' loads
  const double *ext_fx, *ext_fy, *ext_tq;  // external loads
  std::uint32_t* stamp;                    // particle p's resultant is summed iff stamp[p] == now
  std::uint32_t now;
  double *out_fx, *out_fy, *out_tq;
};

BondedBody::GatherData BondedBody::gather_data(std::uint32_t now) const {
  return {group_width_.data(),
          group_base_.data(),
          slot_end_.data(),
          end_fx_.data(),
          end_fy_.data(),
          end_tq_.data(),
          ext_fx_.data(),
          ext_fy_.data(),
          ext_tq_.data(),
          summed_at_.data(),
          now,
          fx_.data(),
          fy_.data(),
          tq_.data()};
}

namespace {

constexpr std::ptrdiff_t kLanes = BondedBody::kLanes;

// Particles [begin, end) not summed yet (stamp ≠ now), one at a time: the external load,
// then the bond ends of the particle's slots in order (where it is the j end, then where
// it is the i end: bond order; the unused slots' −0.0 last).
[[gnu::optimize("no-tree-vectorize")]] void gather_kernel(std::ptrdiff_t begin, std::ptrdiff_t end,
                                                          const BondedBody::GatherData& g) {
  const double* __restrict lfx = g.fx;
  const double* __restrict lfy = g.fy;
  const double* __restrict ltq = g.tq;
  for (std::ptrdiff_t p = begin; p < end; ++p) {
    if (g.stamp[p] == g.now) continue;  // summed already (the bond pass, a contact's add_force)
    double fx = g.ext_fx[p], fy = g.ext_fy[p], tq = g.ext_tq[p];
    const std::ptrdiff_t group = p / kLanes, width = g.width[group];
    const std::int32_t* slot = g.slot_end + g.base[group] + p % kLanes;
    for (std::ptrdiff_t k = 0; k < width; ++k) {
      const std::int32_t e = slot[k * kLanes];
      fx += lfx[e];
      fy += lfy[e];
      tq += ltq[e];
    }
    g.out_fx[p] = fx;
    g.out_fy[p] = fy;
    g.out_tq[p] = tq;
  }
}

// Whole groups [group_begin, group_end), none summed yet: the same sums, the kLanes
// particles of a group side by side (vectors, the bond ends' loads gathered lane by lane;
// one loop trip per slot row, no branch per particle), then stamped.
BONDED_CLONES void gather_groups(std::ptrdiff_t group_begin, std::ptrdiff_t group_end,
                                 const BondedBody::GatherData& g) {
  const double* __restrict lfx = g.fx;
  const double* __restrict lfy = g.fy;
  const double* __restrict ltq = g.tq;
  for (std::ptrdiff_t group = group_begin; group < group_end; ++group) {
    const std::ptrdiff_t p0 = group * kLanes, width = g.width[group];
    const std::int32_t* __restrict slot = g.slot_end + g.base[group];
    double fx[kLanes], fy[kLanes], tq[kLanes];
    for (std::ptrdiff_t l = 0; l < kLanes; ++l) {
      fx[l] = g.ext_fx[p0 + l];
      fy[l] = g.ext_fy[p0 + l];
      tq[l] = g.ext_tq[p0 + l];
    }
    for (std::ptrdiff_t k = 0; k < width; ++k)
      for (std::ptrdiff_t l = 0; l < kLanes; ++l) {
        const std::int32_t e = slot[k * kLanes + l];
        fx[l] += lfx[e];
        fy[l] += lfy[e];
        tq[l] += ltq[e];
      }
    for (std::ptrdiff_t l = 0; l < kLanes; ++l) {
      g.out_fx[p0 + l] = fx[l];
      g.out_fy[p0 + l] = fy[l];
      g.out_tq[p0 + l] = tq[l];
      g.stamp[p0 + l] = g.now;
    }
  }
}

}  // namespace

// Called inside a parallel region: the bonds whose i end is in this thread's share of the
// particles, a chunk of particles at a time; after each chunk, the resultants of its
// groups whose bonds are all done are summed while their loads are still in the cache
// (stamped `now`). Every bond of particle p has its i end at or below p, so p's bonds are
// done with its chunk, unless one has its i end in an earlier thread's share: those
// groups are summed later (their stamp is not `now`). No barrier: the caller puts one
// before anything that reads other particles' loads.
template <bool kBondDamping>
void BondedBody::bond_pass(std::uint32_t now) {
  const BondPassData d{bond_i_.data(),     bond_j_.data(),   bond_len_.data(), bond_ka_.data(),
                       bond_kb_.data(),    bond_n0x_.data(), bond_n0y_.data(), bond_eta_a_.data(),
                       bond_eta_b_.data(), x_.data(),        y_.data(),        co_.data(),
                       si_.data(),         vx_.data(),       vy_.data(),       w_.data(),
                       end_fx_.data(),     end_fy_.data(),   end_tq_.data()};
  const GatherData g = gather_data(now);
  std::ptrdiff_t begin = 0, end = 0;
  thread_share(static_cast<std::ptrdiff_t>(size()), begin, end);
  for (std::ptrdiff_t c = begin; c < end; c += kChunk) {
    const std::ptrdiff_t e = std::min(end, c + kChunk);
    const std::ptrdiff_t b0 = iend_start_[c], b1 = iend_start_[e];
    if constexpr (kBondDamping)
      bond_kernel_damped(b0, b1, d);
    else
      bond_kernel_undamped(b0, b1, d);
    // Shares and chunks start at multiples of kLanes: only the last group can be partial.
    const std::ptrdiff_t g_end = e / kLanes;
    for (std::ptrdiff_t group = c / kLanes; group < g_end;) {
      std::ptrdiff_t run = group;
      while (run < g_end && group_first_i_[run] >= begin) ++run;
      gather_groups(group, run, g);
      group = run + 1;  // group `run` waits for another thread's bonds
    }
  }
}

void BondedBody::fresh_stamps() {
  if (++evaluation_ == 0) {  // the counter wrapped: no stamp may match by accident
    std::fill(summed_at_.begin(), summed_at_.end(), 0u);
    evaluation_ = 1;
  }
}

void BondedBody::begin_evaluation() {
  fresh_stamps();
  resultants_pending_ = true;
}

void BondedBody::gather_range(std::ptrdiff_t begin, std::ptrdiff_t end, std::uint32_t now) const {
  gather_kernel(begin, end, gather_data(now));
}

void BondedBody::settle(std::span<const int> particles) {
  if (!resultants_pending_) return;
  const GatherData g = gather_data(evaluation_);
  for (const int i : particles) {
    gather_kernel(i, i + 1, g);
    summed_at_[i] = evaluation_;
  }
}

void BondedBody::run_share_task(const ParticleShareTask& task) {
#ifdef _OPENMP
  const int t = omp_get_thread_num(), nt = omp_get_num_threads();
#else
  const int t = 0, nt = 1;
#endif
  std::ptrdiff_t begin = 0, end = 0;
  thread_share(static_cast<std::ptrdiff_t>(size()), begin, end);
  task.run(task.context, begin, end, t, nt);
}

void BondedBody::gather_one(std::size_t i) const {
  if (summed_at_[i] == evaluation_) return;
  gather_range(std::ptrdiff_t(i), std::ptrdiff_t(i) + 1);
  summed_at_[i] = evaluation_;
}

void BondedBody::settle_resultants() const {
  if (!resultants_pending_) return;
  const int nt = threads();
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(size());
  BONDED_OMP("omp parallel num_threads(nt)") {
    std::ptrdiff_t begin = 0, end = 0;
    thread_share(n, begin, end);
    gather_range(begin, end);
  }
  (void)nt;
  resultants_pending_ = false;
}

// Half kick with the current resultants (summed first where deferred), then the drift.
template <bool kGlobalDamping>
void BondedBody::kick_drift(double h, double dt) {
  const ParticlePassData d{x_.data(),  y_.data(),      th_.data(),     co_.data(),   si_.data(),
                           vx_.data(), vy_.data(),     w_.data(),      fx_.data(),   fy_.data(),
                           tq_.data(), inv_mx_.data(), inv_my_.data(), inv_j_.data()};
  const bool gather = resultants_pending_;
  std::ptrdiff_t begin = 0, end = 0;
  thread_share(static_cast<std::ptrdiff_t>(size()), begin, end);
  for (std::ptrdiff_t c = begin; c < end; c += kChunk) {
    const std::ptrdiff_t e = std::min(end, c + kChunk);
    if (gather) gather_range(c, e);
    move_particles<kGlobalDamping>(c, e, d, ParticleMove::kick_drift, 0.0, h, dt,
                                   settings_.global_damping);
  }
}

template <bool kGlobalDamping>
void BondedBody::gather_kick(double h2, double h1, double dt, std::uint32_t now) {
  const ParticlePassData d{x_.data(),  y_.data(),      th_.data(),     co_.data(),   si_.data(),
                           vx_.data(), vy_.data(),     w_.data(),      fx_.data(),   fy_.data(),
                           tq_.data(), inv_mx_.data(), inv_my_.data(), inv_j_.data()};
  std::ptrdiff_t begin = 0, end = 0;
  thread_share(static_cast<std::ptrdiff_t>(size()), begin, end);
  for (std::ptrdiff_t c = begin; c < end; c += kChunk) {
    const std::ptrdiff_t e = std::min(end, c + kChunk);
    gather_range(c, e, now);
    if (h2 == 0.0) continue;  // resultants only
    if (dt > 0.0)
      move_particles<kGlobalDamping>(c, e, d, ParticleMove::kick_kick_drift, h2, h1, dt,
                                     settings_.global_damping);
    else
      move_particles<kGlobalDamping>(c, e, d, ParticleMove::kick, 0.0, h2, 0.0,
                                     settings_.global_damping);
  }
}

template <bool kGlobalDamping>
void BondedBody::kick_only(double h) {
  const ParticlePassData d{x_.data(),  y_.data(),      th_.data(),     co_.data(),   si_.data(),
                           vx_.data(), vy_.data(),     w_.data(),      fx_.data(),   fy_.data(),
                           tq_.data(), inv_mx_.data(), inv_my_.data(), inv_j_.data()};
  std::ptrdiff_t begin = 0, end = 0;
  thread_share(static_cast<std::ptrdiff_t>(size()), begin, end);
  move_particles<kGlobalDamping>(begin, end, d, ParticleMove::kick, 0.0, h, 0.0,
                                 settings_.global_damping);
}

void BondedBody::kick(double h) {
  settle_resultants();
  const int nt = threads();
  BONDED_OMP("omp parallel num_threads(nt)") {
    (this->*kick_only_)(h);
  }
  (void)nt;
}

void BondedBody::kick_and_drift(double h, double dt, ParticleShareTask then) {
  const int nt = threads();
  BONDED_OMP("omp parallel num_threads(nt)") {
    (this->*kick_drift_)(h, dt);
    // The task sees this thread's own particles, drifted: no barrier before it.
    if (then.run) run_share_task(then);
  }
  (void)nt;
  resultants_pending_ = false;
  forces_stale_ = true;
}

void BondedBody::drift(double dt) {
  const int nt = threads();
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(size());
  BONDED_OMP("omp parallel for num_threads(nt) schedule(static)")
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    x_[i] += vx_[i] * dt;
    y_[i] += vy_[i] * dt;
    th_[i] += w_[i] * dt;
    turn(co_[i], si_[i], w_[i] * dt);
  }
  (void)nt;
  forces_stale_ = true;
}

void BondedBody::add_bond_virial(std::span<double> sxx, std::span<double> sxy,
                                 std::span<double> syx, std::span<double> syy) const {
  for (std::size_t b = 0; b < bond_count(); ++b) {
    const int i = bond_i_[b], j = bond_j_[b];
    const double dx = x_[j] - x_[i], dy = y_[j] - y_[i];
    const double share_i = radius_[i] / (radius_[i] + radius_[j]);
    const double share_j = 1.0 - share_i;
    const double fx = end_fx_[2 * b], fy = end_fy_[2 * b];  // on i; on j: minus
    // i: r = share_i·d, f;  j: r = −share_j·d, −f: the same sign of f ⊗ d on both.
    sxx[i] += fx * dx * share_i;
    sxy[i] += fx * dy * share_i;
    syx[i] += fy * dx * share_i;
    syy[i] += fy * dy * share_i;
    sxx[j] += fx * dx * share_j;
    sxy[j] += fx * dy * share_j;
    syx[j] += fy * dx * share_j;
    syy[j] += fy * dy * share_j;
  }
}

void BondedBody::compute_forces() {
  begin_evaluation();
  const int nt = threads();
  BONDED_OMP("omp parallel num_threads(nt)") {
    (this->*bond_pass_)(evaluation_);
    BONDED_OMP("omp barrier")
    (this->*gather_kick_)(0.0, 0.0, 0.0, evaluation_);
  }
  (void)nt;
  resultants_pending_ = false;
  forces_stale_ = false;
}

void BondedBody::compute_bond_loads(ParticleShareTask then) {
  begin_evaluation();
  const int nt = threads();
  BONDED_OMP("omp parallel num_threads(nt)") {
    (this->*bond_pass_)(evaluation_);
    if (then.run) {
      BONDED_OMP("omp barrier")  // the task may sum any particle's resultant
      run_share_task(then);
    }
  }
  (void)nt;
  forces_stale_ = false;
}

void BondedBody::step() {
  run(1);
}

void BondedBody::run(long long steps) {
  // Each step's evaluation has its own stamp (evaluation_ + 1 + s): at most 2^30 at a time,
  // so that the counter cannot wrap inside.
  constexpr long long kMaxSteps = 1ll << 30;
  for (; steps > kMaxSteps; steps -= kMaxSteps) run(kMaxSteps);
  if (steps <= 0) return;
  if (forces_stale_) compute_forces();
  settle_resultants();
  if (evaluation_ > UINT32_MAX - std::uint32_t(steps) - 1u) {
    std::fill(summed_at_.begin(), summed_at_.end(), 0u);
    evaluation_ = 0;
  }
  const std::uint32_t first_stamp = evaluation_ + 1;
  const int nt = threads();
  const double dt = dt_, h = 0.5 * dt_;
  // One parallel region for all the steps: each pass ends in the barrier the next pass
  // needs. Step k's second half kick is fused with step k+1's first half kick and drift.
  BONDED_OMP("omp parallel num_threads(nt)") {
    (this->*kick_drift_)(h, dt);
    for (long long s = 0; s < steps; ++s) {
      const std::uint32_t now = first_stamp + std::uint32_t(s);
      BONDED_OMP("omp barrier")  // positions drifted
      (this->*bond_pass_)(now);
      BONDED_OMP("omp barrier")  // bond loads done
      const bool last = s + 1 == steps;
      (this->*gather_kick_)(h, h, last ? 0.0 : dt, now);
    }
  }
  (void)nt;
  evaluation_ = first_stamp + std::uint32_t(steps) - 1;
  for (long long s = 0; s < steps; ++s) time_ += dt;
  steps_ += steps;
}

// --- diagnostics -----------------------------------------------------------------------------

double BondedBody::critical_time_step() const {
  // Gershgorin on M^-1/2 K M^-1/2 with each bond's local 6×6 Euler–Bernoulli matrix
  // (u, v, θ at both ends; ka = EA/L, kt = 12EI/L³, kc = 6EI/L², kr = EI/L). A rotation
  // to the global frame mixes u and v: the translational rows take both, times √2.
  const std::size_t n = size();
  std::vector<double> row_t(n, 0.0), row_r(n, 0.0);
  for (std::size_t b = 0; b < bond_count(); ++b) {
    const int i = bond_i_[b], j = bond_j_[b];
    const double L = bond_len_[b], ka = bond_ka_[b], kr = bond_kb_[b];
    const double kt = 12.0 * kr / (L * L), kc = 6.0 * kr / L;
    const double mi = mass_[i], mj = mass_[j], ji = inertia_[i], jj = inertia_[j];
    const double mij = std::sqrt(mi * mj), jij = std::sqrt(ji * jj);
    auto trans = [&](double m, double jm_own, double jm_other) {
      return std::sqrt(2.0) * ((ka + kt) * (1.0 / m + 1.0 / mij) +
                               kc * (1.0 / std::sqrt(m * jm_own) + 1.0 / std::sqrt(m * jm_other)));
    };
    auto rot = [&](double jm, double m_own, double m_other) {
      return std::sqrt(2.0) * kc * (1.0 / std::sqrt(jm * m_own) + 1.0 / std::sqrt(jm * m_other)) +
             4.0 * kr / jm + 2.0 * kr / jij;
    };
    row_t[i] += trans(mi, ji, jj);
    row_t[j] += trans(mj, jj, ji);
    row_r[i] += rot(ji, mi, mj);
    row_r[j] += rot(jj, mj, mi);
  }
  double lambda = 0.0;
  for (std::size_t i = 0; i < n; ++i) lambda = std::max({lambda, row_t[i], row_r[i]});
  if (lambda <= 0.0) return INFINITY;
  const double zeta = settings_.bond_damping_ratio;
  return 2.0 / std::sqrt(lambda) * (std::sqrt(1.0 + zeta * zeta) - zeta);
}

double BondedBody::spectral_time_step(int iterations) const {
  const std::size_t n = size();
  if (bond_count() == 0) return INFINITY;
  BondedBody probe(*this);  // the state is perturbed on a copy
  probe.settings_.bond_damping_ratio = 0.0;
  probe.select_kernels();
  probe.compute_forces();
  const std::vector<double> f0x = probe.fx_, f0y = probe.fy_, f0t = probe.tq_;
  // Scaled coordinates y = M^1/2 u; a fixed degree of freedom has inv mass 0 and stays 0.
  std::vector<double> sx(n), sy(n), st(n), y(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    sx[i] = std::sqrt(inv_mx_[i]);
    sy[i] = std::sqrt(inv_my_[i]);
    st[i] = std::sqrt(inv_j_[i]);
  }
  // A deterministic start with every mode in it.
  std::uint64_t seed = 0x9E3779B97F4A7C15ull;
  auto uniform = [&] {
    seed ^= seed << 13;
    seed ^= seed >> 7;
    seed ^= seed << 17;
    return double(seed >> 11) * 0x1.0p-53 - 0.5;
  };
  for (double& v : y) v = uniform();
  double lambda = 0.0, previous = 0.0;
  int stable = 0;
  for (int it = 0; it < iterations; ++it) {
    double norm = 0.0;
    for (double v : y) norm += v * v;
    norm = std::sqrt(norm);
    if (norm == 0.0) return INFINITY;
    for (double& v : y) v /= norm;
    // u = M^-1/2 y, scaled so that the largest displacement is 1e-7 mean radius.
    double umax = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      umax = std::max({umax, std::abs(sx[i] * y[3 * i]), std::abs(sy[i] * y[3 * i + 1]),
                       std::abs(st[i] * y[3 * i + 2]) * radius_[i]});
    if (umax == 0.0) return INFINITY;
    const double eps = 1e-7 * mean_radius_ / umax;
    for (std::size_t i = 0; i < n; ++i)
      probe.set_pose(i, x_[i] + eps * sx[i] * y[3 * i], y_[i] + eps * sy[i] * y[3 * i + 1],
                     th_[i] + eps * st[i] * y[3 * i + 2]);
    probe.compute_forces();
    // z = M^-1/2 K u = −M^-1/2 (F − F0)/ε; Rayleigh quotient y·z / y·y.
    double yz = 0.0, yy = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double zx = -sx[i] * (probe.fx_[i] - f0x[i]) / eps;
      const double zy = -sy[i] * (probe.fy_[i] - f0y[i]) / eps;
      const double zt = -st[i] * (probe.tq_[i] - f0t[i]) / eps;
      yz += y[3 * i] * zx + y[3 * i + 1] * zy + y[3 * i + 2] * zt;
      yy += y[3 * i] * y[3 * i] + y[3 * i + 1] * y[3 * i + 1] + y[3 * i + 2] * y[3 * i + 2];
      y[3 * i] = zx;
      y[3 * i + 1] = zy;
      y[3 * i + 2] = zt;
    }
    lambda = yz / yy;
    stable = std::abs(lambda - previous) < 2e-5 * std::abs(lambda) ? stable + 1 : 0;
    if (stable >= 5) break;
    previous = lambda;
  }
  if (!(lambda > 0.0)) return critical_time_step();
  const double omega = 1.05 * std::sqrt(lambda);
  const double zeta = settings_.bond_damping_ratio;
  return 2.0 / omega * (std::sqrt(1.0 + zeta * zeta) - zeta);
}

BondedEnergy BondedBody::energy() const {
  BondedEnergy e;
  for (std::size_t i = 0; i < size(); ++i) {
    e.kinetic +=
        0.5 * mass_[i] * (vx_[i] * vx_[i] + vy_[i] * vy_[i]) + 0.5 * inertia_[i] * w_[i] * w_[i];
  }
  for (std::size_t b = 0; b < bond_count(); ++b) {
    const int i = bond_i_[b], j = bond_j_[b];
    const BeamStiffness k = bond_stiffness(b);
    const BeamEndLoads l = beam_end_loads<false>(k, bond_n0x_[b], bond_n0y_[b], x_[i], y_[i],
                                                 co_[i], si_[i], x_[j], y_[j], co_[j], si_[j]);
    const double stretch = std::hypot(x_[j] - x_[i], y_[j] - y_[i]) - k.length;
    e.elastic += beam_energy(k, stretch, l.beta_i, l.beta_j);
  }
  return e;
}

}  // namespace bearingsim::mechanics
