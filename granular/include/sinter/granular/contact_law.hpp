#pragma once
// Contact physics of spheres, in one place: Hertz-Mindlin normal and
// tangential forces with history, rolling friction (cdt, epsd2) and SJKR
// cohesion. The hot loop (dem_system.cpp) calls evaluate() inline for every
// touching pair and wall contact: no virtual call, no allocation.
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
  // LIGGGHTS caps friction (and rolling) at mu |F_n| with the cohesive pull
  // included, so strong cohesion unloads friction. false: the cap uses the
  // contact (elastic + viscous) force only, as in adhesive-contact theory
  // where adhesion does not lubricate the contact.
  bool cohesion_reduces_friction = true;
  bool tangential = true;                // false: frictionless (normal force only)
};

// Per-pair coefficients the kernel uses, precomputed once.
struct PairCoefficients {
  NormalModel normal = NormalModel::HertzMaterial;
  double a_kn = 0, a_kt = 0;   // multiply sqrt(R* d) (material, stiffness) or sqrt(d) (paper)
  double a_gn = 0, a_gt = 0;   // damping prefactors, see contact_law.cpp
  double friction = 0, rolling_friction = 0, cohesion = 0;
  RollingModel rolling = RollingModel::None;
  bool cohesion_reduces_friction = true;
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

// Geometry and kinematics of one contact, from particle i's point of view:
// en points from the partner (particle j or the wall) to i.
struct ContactKinematics {
  double en[3];
  double overlap;       // > 0
  double r_eff, m_eff;  // R*, m*
  double cr_i, cr_j;    // lever arms from the centres to the contact point (cr_j = 0 for walls)
  double vrel[3];       // v_i - v_j (or v_i - v_wall at the contact point)
  double wi[3], wj[3];  // angular velocities (wj = wall's for walls)
  double contact_area;  // for SJKR: pi a^2
};

struct ContactResult {
  double force[3];      // on i (on j: -force)
  double torque_i[3];
  double torque_j[3];
  double normal_force;  // scalar Fn along en, including cohesion
};

// History per contact: tangential spring (3) and rolling torque (3).
struct ContactHistoryRef {
  double* shear;
  double* roll;
};

inline void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

// The contact force model. Readable physics in one function; inlined into the loop.
[[gnu::always_inline]] inline ContactResult evaluate(const PairCoefficients& c, const ContactKinematics& k, ContactHistoryRef h, double dt) {
  ContactResult r{};
  const double d = k.overlap;
  const double sd = std::sqrt(d);
  double kn, kt, gn, gt;
  if (c.normal == NormalModel::HertzPaper) {
    const double qd = std::sqrt(sd);
    kn = c.a_kn * sd;
    kt = c.a_kt * sd;
    gn = c.a_gn * qd;
    gt = c.a_gt * qd;
  } else {
    const double p = std::sqrt(k.r_eff) * sd;  // sqrt(R* d)
    kn = c.a_kn * p;
    kt = c.a_kt * p;
    if (c.normal == NormalModel::HertzMaterial) {
      // g = -2 sqrt(5/6) beta sqrt(S m*), S proportional to sqrt(R* d): a_g holds -2 sqrt(5/6) beta sqrt(S/sqrt(R* d))
      const double sp = std::sqrt(p * k.m_eff);
      gn = c.a_gn * sp;
      gt = c.a_gt * sp;
    } else {
      gn = c.a_gn * k.m_eff * p;
      gt = c.a_gt * k.m_eff * p;
    }
  }
  const double* en = k.en;
  const double vn = k.vrel[0] * en[0] + k.vrel[1] * en[1] + k.vrel[2] * en[2];
  const double fn_contact = kn * d - gn * vn;  // elastic + viscous, along en
  const double fn = fn_contact - c.cohesion * k.contact_area;  // SJKR: -kappa A
  const double load = std::abs(c.cohesion_reduces_friction ? fn : fn_contact);  // for the friction caps
  r.normal_force = fn;
  double f[3] = {fn * en[0], fn * en[1], fn * en[2]};

  if (c.tangential) {
    // Relative velocity of the contact point, tangential part.
    double wsum[3] = {k.cr_i * k.wi[0] + k.cr_j * k.wj[0], k.cr_i * k.wi[1] + k.cr_j * k.wj[1],
                      k.cr_i * k.wi[2] + k.cr_j * k.wj[2]};
    double wxn[3];
    cross(wsum, en, wxn);
    double vt[3];
    for (int a = 0; a < 3; ++a) vt[a] = k.vrel[a] - vn * en[a] - wxn[a];
    double* s = h.shear;
    for (int a = 0; a < 3; ++a) s[a] += vt[a] * dt;
    // Rotate the spring into the current tangent plane.
    const double sn = s[0] * en[0] + s[1] * en[1] + s[2] * en[2];
    for (int a = 0; a < 3; ++a) s[a] -= sn * en[a];
    double ft[3] = {-kt * s[0], -kt * s[1], -kt * s[2]};
    const double fshear = kt * std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    const double fmax = c.friction * load;
    if (fshear > fmax) {  // sliding: cap at mu |Fn|, spring rescaled to the cap
      const double ratio = fshear > 0.0 ? fmax / fshear : 0.0;
      for (int a = 0; a < 3; ++a) { ft[a] *= ratio; s[a] = kt > 0.0 ? -ft[a] / kt : 0.0; }
    } else {
      for (int a = 0; a < 3; ++a) ft[a] -= gt * vt[a];
    }
    for (int a = 0; a < 3; ++a) f[a] += ft[a];
    double nxf[3];
    cross(en, ft, nxf);
    for (int a = 0; a < 3; ++a) {
      r.torque_i[a] = -k.cr_i * nxf[a];
      r.torque_j[a] = -k.cr_j * nxf[a];
    }

    if (c.rolling != RollingModel::None) {
      double wr[3] = {k.wi[0] - k.wj[0], k.wi[1] - k.wj[1], k.wi[2] - k.wj[2]};
      const double wn = wr[0] * en[0] + wr[1] * en[1] + wr[2] * en[2];
      for (int a = 0; a < 3; ++a) wr[a] -= wn * en[a];
      const double mmax = load * k.r_eff * c.rolling_friction;
      double m[3];
      if (c.rolling == RollingModel::EPSD2) {
        // Elastic-plastic spring: k_r = k_t R*^2, capped at mu_r |Fn| R*.
        const double kr = kt * k.r_eff * k.r_eff;
        for (int a = 0; a < 3; ++a) m[a] = h.roll[a] + kr * wr[a] * dt;
        const double mag = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
        if (mag > mmax && mag > 0.0)
          for (int a = 0; a < 3; ++a) m[a] *= mmax / mag;
        for (int a = 0; a < 3; ++a) h.roll[a] = m[a];
      } else {  // CDT: constant torque against the relative rolling
        const double mag = std::sqrt(wr[0] * wr[0] + wr[1] * wr[1] + wr[2] * wr[2]);
        for (int a = 0; a < 3; ++a) m[a] = mag > 0.0 ? mmax * wr[a] / mag : 0.0;
      }
      for (int a = 0; a < 3; ++a) {
        r.torque_i[a] -= m[a];
        r.torque_j[a] += m[a];
      }
    }
  }
  for (int a = 0; a < 3; ++a) r.force[a] = f[a];
  return r;
}

}  // namespace sinter::granular
