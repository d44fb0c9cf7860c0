#pragma once
// Contact physics of spheres, in one place: Hertz-Mindlin normal and
// tangential forces with history, rolling friction (cdt, epsd2) and SJKR
// cohesion. The hot loop (dem_system.cpp) gathers touching pairs and wall
// contacts into batches and calls evaluate() inline on each: no virtual call,
// no allocation.
//
// Three ways to give the normal/tangential stiffness and damping, per
// material pair (docs/dem.md states each formula and its units):
//   Material  ("hertz"): Young's modulus, Poisson ratio, restitution, as in
//             LIGGGHTS' `hertz` model:
//               k_n = 4/3 Y* sqrt(R* d), k_t = 8 G* sqrt(R* d),
//               g_n = -2 sqrt(5/6) beta sqrt(S_n m*), S_n = 2 Y* sqrt(R* d), same for t with S_t = 8 G* sqrt(R* d),
//             beta from the restitution e either by LIGGGHTS' formula
//             beta = ln e / sqrt(ln^2 e + pi^2) or by the exact inversion of the
//             Hertz dashpot equation (restitution_exact = true).
//   Stiffness ("hertz/stiffness", LIGGGHTS' form): k_n = kn sqrt(R* d),
//             g_n = gn m* sqrt(R* d), k_t = kt sqrt(R* d), g_t = gt m* sqrt(R* d).
//   Paper     ("hertz/paper", the reference paper's printed form):
//             F = (kn d^1.5 - gn v_n d^0.25) n + (kt xi d^0.5 - gt v_t d^0.25) t.
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace sinter::granular {

enum class NormalModel : std::int32_t { HertzMaterial = 0, HertzStiffness = 1, HertzPaper = 2 };
enum class RollingModel : std::int32_t { None = 0, CDT = 1, EPSD2 = 2 };

// What the scene gives for one material pair.
struct PairParameters {
  NormalModel normal = NormalModel::HertzMaterial;
  // Material form
  double youngs_modulus_i = 5e6, youngs_modulus_j = 5e6;  // Pa
  double poisson_i = 0.3, poisson_j = 0.3;
  double restitution = 0.5;
  bool restitution_exact = false;  // true: beta from the exact Hertz-dashpot inversion
  // Stiffness / paper forms
  double kn = 0.0, kt = 0.0, gn = 0.0, gt = 0.0;
  // Friction, rolling, cohesion
  double friction = 0.5;
  RollingModel rolling = RollingModel::None;
  double rolling_friction = 0.0;
  double cohesion_energy_density = 0.0;  // J/m^3 (SJKR kappa)
  // What the Coulomb cap mu |F_n| and the rolling cap mu_r |F_n| R* see.
  // false (default, LIGGGHTS 3.8.0's default `tangential_reduce off`): the
  // contact's elastic + viscous force only; the cohesive pull does not load or
  // unload friction. true (LIGGGHTS `tangential_reduce on`): F_n includes the
  // pull -kappa A, so strong cohesion unloads friction near F_n ~ 0.
  // LIGGGHTS-PUBLIC cohesion_model_sjkr.h: registerOnOff("tangential_reduce",
  // tangentialReduce_, false); ... if(tangentialReduce_) sidata.Fn += Fn_coh;
  bool tangential_reduce = false;
  bool tangential = true;                // false: frictionless (normal force only)
};

// Per-pair coefficients the kernel uses, precomputed once.
struct PairCoefficients {
  NormalModel normal = NormalModel::HertzMaterial;
  double a_kn = 0, a_kt = 0;   // multiply sqrt(R* d) (material, stiffness) or sqrt(d) (paper)
  double a_gn = 0, a_gt = 0;   // damping prefactors, see contact_law.cpp
  double friction = 0, rolling_friction = 0, cohesion = 0;
  RollingModel rolling = RollingModel::None;
  bool tangential_reduce = false;
  bool tangential = true;
};

PairCoefficients make_coefficients(const PairParameters& p);

// LIGGGHTS' damping ratio from restitution: ln e / sqrt(ln^2 e + pi^2) (negative).
double liggghts_beta(double restitution);
// The coefficient of restitution that the Hertz contact with damping
// g_n = -2 sqrt(5/6) beta sqrt(S_n m*) actually produces (velocity independent),
// from the dimensionless equation of motion integrated to 1e-10.
double hertz_restitution(double beta);
// Inverse of hertz_restitution, by bisection.
double exact_beta(double restitution);

// Hertz theory for an elastic head-on impact at speed v.
double hertz_contact_time(double m_eff, double r_eff, double y_eff, double v);
double hertz_max_overlap(double m_eff, double r_eff, double y_eff, double v);
// Effective moduli of the pair.
double effective_youngs(double yi, double nui, double yj, double nuj);
double effective_shear(double yi, double nui, double yj, double nuj);

// A batch of up to N contacts of one material pair, structure of arrays, from
// particle i's point of view: en points from the partner (particle j or the
// wall) to i. The caller fills the inputs and the history, evaluate() computes
// the forces and updates the history. Each lane is one independent contact;
// the physics is written once, as loops over the lanes, stage by stage, so the
// compiler vectorises every loop and the CPU overlaps independent contacts.
// Lane results do not depend on N or on the other lanes.
template <int N>
struct ContactBatch {
  static constexpr int capacity = N;
  int count = 0;
  // Inputs
  double enx[N], eny[N], enz[N];
  double overlap[N];            // > 0
  double r_eff[N], m_eff[N];    // R*, m*
  double cr_i[N], cr_j[N];      // lever arms from the centres to the contact point (cr_j = 0 for walls)
  double vx[N], vy[N], vz[N];   // v_i - v_j (or v_i - v_wall at the contact point)
  double wix[N], wiy[N], wiz[N], wjx[N], wjy[N], wjz[N];  // angular velocities (wall's for walls)
  double area[N];               // for SJKR: pi a^2
  // History, in and out: tangential spring (m) and rolling torque (N m).
  double sx[N], sy[N], sz[N], rx[N], ry[N], rz[N];
  // Outputs: force on i (on j: -force), torques on i and j, scalar Fn along en (cohesion included).
  double fx[N], fy[N], fz[N], tix[N], tiy[N], tiz[N], tjx[N], tjy[N], tjz[N], fn[N];
  // Stage values
  double kn[N], kt[N], gn[N], gt[N], load[N];
};

inline void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

// The contact force model, all of it.
template <int N>
inline void evaluate(const PairCoefficients& c, ContactBatch<N>& b, double dt) {
  const int n = b.count;
  // 1. Stiffness and damping at the current overlap d.
  if (c.normal == NormalModel::HertzPaper) {
#pragma omp simd
    for (int l = 0; l < n; ++l) {
      const double sd = std::sqrt(b.overlap[l]), qd = std::sqrt(sd);
      b.kn[l] = c.a_kn * sd;
      b.kt[l] = c.a_kt * sd;
      b.gn[l] = c.a_gn * qd;
      b.gt[l] = c.a_gt * qd;
    }
  } else if (c.normal == NormalModel::HertzMaterial) {
    // g = -2 sqrt(5/6) beta sqrt(S m*), S proportional to sqrt(R* d): a_g holds -2 sqrt(5/6) beta sqrt(S/sqrt(R* d))
#pragma omp simd
    for (int l = 0; l < n; ++l) {
      const double p = std::sqrt(b.r_eff[l] * b.overlap[l]);  // sqrt(R* d)
      const double sp = std::sqrt(p * b.m_eff[l]);
      b.kn[l] = c.a_kn * p;
      b.kt[l] = c.a_kt * p;
      b.gn[l] = c.a_gn * sp;
      b.gt[l] = c.a_gt * sp;
    }
  } else {  // HertzStiffness
#pragma omp simd
    for (int l = 0; l < n; ++l) {
      const double p = std::sqrt(b.r_eff[l] * b.overlap[l]);
      b.kn[l] = c.a_kn * p;
      b.kt[l] = c.a_kt * p;
      b.gn[l] = c.a_gn * b.m_eff[l] * p;
      b.gt[l] = c.a_gt * b.m_eff[l] * p;
    }
  }
  // 2. Normal force: elastic + viscous along en, SJKR cohesion -kappa A.
  const double kappa = c.cohesion;
  const bool cohesive_load = c.tangential_reduce;
#pragma omp simd
  for (int l = 0; l < n; ++l) {
    const double vn = b.vx[l] * b.enx[l] + b.vy[l] * b.eny[l] + b.vz[l] * b.enz[l];
    const double fn_contact = b.kn[l] * b.overlap[l] - b.gn[l] * vn;
    const double fn = fn_contact - kappa * b.area[l];
    b.load[l] = std::abs(cohesive_load ? fn : fn_contact);  // for the friction caps
    b.fn[l] = fn;
    b.fx[l] = fn * b.enx[l];
    b.fy[l] = fn * b.eny[l];
    b.fz[l] = fn * b.enz[l];
  }
  if (!c.tangential) {  // no torques (the tangential stage sets them, and rolling needs it)
    for (int l = 0; l < n; ++l) b.tix[l] = b.tiy[l] = b.tiz[l] = b.tjx[l] = b.tjy[l] = b.tjz[l] = 0.0;
    return;
  }
  // 3. Tangential spring with history, rotated into the current tangent plane,
  //    capped at mu |Fn| (sliding: the spring is rescaled to the cap).
  const double mu = c.friction;
#pragma omp simd
  for (int l = 0; l < n; ++l) {
    const double ex = b.enx[l], ey = b.eny[l], ez = b.enz[l];
    const double vn = b.vx[l] * ex + b.vy[l] * ey + b.vz[l] * ez;
    // Relative velocity of the contact point, tangential part: v - vn n - (cr_i w_i + cr_j w_j) x n.
    const double ox = b.cr_i[l] * b.wix[l] + b.cr_j[l] * b.wjx[l];
    const double oy = b.cr_i[l] * b.wiy[l] + b.cr_j[l] * b.wjy[l];
    const double oz = b.cr_i[l] * b.wiz[l] + b.cr_j[l] * b.wjz[l];
    const double vtx = b.vx[l] - vn * ex - (oy * ez - oz * ey);
    const double vty = b.vy[l] - vn * ey - (oz * ex - ox * ez);
    const double vtz = b.vz[l] - vn * ez - (ox * ey - oy * ex);
    double sx = b.sx[l] + vtx * dt, sy = b.sy[l] + vty * dt, sz = b.sz[l] + vtz * dt;
    const double sn = sx * ex + sy * ey + sz * ez;
    sx -= sn * ex;
    sy -= sn * ey;
    sz -= sn * ez;
    const double kt = b.kt[l];
    const double fshear = kt * std::sqrt(sx * sx + sy * sy + sz * sz);
    const double fmax = mu * b.load[l];
    const double gtl = b.gt[l];
    // Selects rather than branches, so the loop vectorises; the quotient is
    // only used when sliding (then fshear > fmax >= 0 and kt > 0).
    const bool slide = fshear > fmax;
    const double q = fmax / fshear;
    const double ratio = slide ? q : 1.0;
    const double gt = slide ? 0.0 : gtl;  // sticking: viscous part
    const double ftx = -kt * sx * ratio - gt * vtx;
    const double fty = -kt * sy * ratio - gt * vty;
    const double ftz = -kt * sz * ratio - gt * vtz;
    b.sx[l] = sx * ratio;  // sliding: the spring that gives the capped force, -ft / kt
    b.sy[l] = sy * ratio;
    b.sz[l] = sz * ratio;
    b.fx[l] += ftx;
    b.fy[l] += fty;
    b.fz[l] += ftz;
    // Torques -cr (n x ft).
    const double nx = ey * ftz - ez * fty, ny = ez * ftx - ex * ftz, nz = ex * fty - ey * ftx;
    b.tix[l] = -b.cr_i[l] * nx;
    b.tiy[l] = -b.cr_i[l] * ny;
    b.tiz[l] = -b.cr_i[l] * nz;
    b.tjx[l] = -b.cr_j[l] * nx;
    b.tjy[l] = -b.cr_j[l] * ny;
    b.tjz[l] = -b.cr_j[l] * nz;
  }
  if (c.rolling == RollingModel::None) return;
  // 4. Rolling resistance on the relative rolling w_i - w_j (tangential part),
  //    limit mu_r |Fn| R*.
  const double mur = c.rolling_friction;
  auto relative_rolling = [&](int l, double& wrx, double& wry, double& wrz) {
    const double ex = b.enx[l], ey = b.eny[l], ez = b.enz[l];
    wrx = b.wix[l] - b.wjx[l];
    wry = b.wiy[l] - b.wjy[l];
    wrz = b.wiz[l] - b.wjz[l];
    const double wn = wrx * ex + wry * ey + wrz * ez;
    wrx -= wn * ex;
    wry -= wn * ey;
    wrz -= wn * ez;
  };
  if (c.rolling == RollingModel::EPSD2) {
#pragma omp simd
    for (int l = 0; l < n; ++l) {
      double wrx, wry, wrz;
      relative_rolling(l, wrx, wry, wrz);
      const double mmax = b.load[l] * b.r_eff[l] * mur;
      // Elastic-plastic spring: k_r = k_t R*^2, capped at mu_r |Fn| R*.
      const double kr = b.kt[l] * b.r_eff[l] * b.r_eff[l];
      double mx = b.rx[l] + kr * wrx * dt;
      double my = b.ry[l] + kr * wry * dt;
      double mz = b.rz[l] + kr * wrz * dt;
      const double mag = std::sqrt(mx * mx + my * my + mz * mz);
      const bool cap = (mag > mmax) & (mag > 0.0);
      const double q = mmax / mag;  // used only when capped
      const double scale = cap ? q : 1.0;
      mx *= scale;
      my *= scale;
      mz *= scale;
      b.rx[l] = mx;
      b.ry[l] = my;
      b.rz[l] = mz;
      b.tix[l] -= mx;
      b.tiy[l] -= my;
      b.tiz[l] -= mz;
      b.tjx[l] += mx;
      b.tjy[l] += my;
      b.tjz[l] += mz;
    }
  } else {  // CDT: constant torque mu_r |Fn| R* against the relative rolling
#pragma omp simd
    for (int l = 0; l < n; ++l) {
      double wrx, wry, wrz;
      relative_rolling(l, wrx, wry, wrz);
      const double mmax = b.load[l] * b.r_eff[l] * mur;
      const double mag = std::sqrt(wrx * wrx + wry * wry + wrz * wrz);
      const double q = mmax / mag;  // used only when rolling
      const double mx = mag > 0.0 ? q * wrx : 0.0;
      const double my = mag > 0.0 ? q * wry : 0.0;
      const double mz = mag > 0.0 ? q * wrz : 0.0;
      b.tix[l] -= mx;
      b.tiy[l] -= my;
      b.tiz[l] -= mz;
      b.tjx[l] += mx;
      b.tjy[l] += my;
      b.tjz[l] += mz;
    }
  }
}

// One contact, for code off the hot loop (mesh walls, tests): the batch law on a
// batch of one, so the physics stays in evaluate() above.
struct ContactKinematics {
  double en[3];
  double overlap;       // > 0
  double r_eff, m_eff;  // R*, m*
  double cr_i, cr_j;    // lever arms (cr_j = 0 for walls)
  double vrel[3];       // v_i - v_j (or v_i - v_wall at the contact point)
  double wi[3], wj[3];
  double contact_area;  // pi a^2
};
struct ContactResult {
  double force[3], torque_i[3], torque_j[3], normal_force;
};
inline ContactResult evaluate_one(const PairCoefficients& c, const ContactKinematics& k, double* shear, double* roll,
                                  double dt) {
  ContactBatch<1> b;
  b.count = 1;
  b.enx[0] = k.en[0]; b.eny[0] = k.en[1]; b.enz[0] = k.en[2];
  b.overlap[0] = k.overlap;
  b.r_eff[0] = k.r_eff; b.m_eff[0] = k.m_eff;
  b.cr_i[0] = k.cr_i; b.cr_j[0] = k.cr_j;
  b.vx[0] = k.vrel[0]; b.vy[0] = k.vrel[1]; b.vz[0] = k.vrel[2];
  b.wix[0] = k.wi[0]; b.wiy[0] = k.wi[1]; b.wiz[0] = k.wi[2];
  b.wjx[0] = k.wj[0]; b.wjy[0] = k.wj[1]; b.wjz[0] = k.wj[2];
  b.area[0] = k.contact_area;
  b.sx[0] = shear[0]; b.sy[0] = shear[1]; b.sz[0] = shear[2];
  b.rx[0] = roll[0]; b.ry[0] = roll[1]; b.rz[0] = roll[2];
  evaluate(c, b, dt);
  shear[0] = b.sx[0]; shear[1] = b.sy[0]; shear[2] = b.sz[0];
  roll[0] = b.rx[0]; roll[1] = b.ry[0]; roll[2] = b.rz[0];
  return {{b.fx[0], b.fy[0], b.fz[0]}, {b.tix[0], b.tiy[0], b.tiz[0]}, {b.tjx[0], b.tjy[0], b.tjz[0]}, b.fn[0]};
}

}  // namespace sinter::granular
