#include "sinter/granular/contact_law.hpp"

#include <numbers>
#include <stdexcept>

namespace sinter::granular {

double effective_youngs(double yi, double nui, double yj, double nuj) {
  return 1.0 / ((1.0 - nui * nui) / yi + (1.0 - nuj * nuj) / yj);
}

double effective_shear(double yi, double nui, double yj, double nuj) {
  return 1.0 / (2.0 * (2.0 - nui) * (1.0 + nui) / yi + 2.0 * (2.0 - nuj) * (1.0 + nuj) / yj);
}

double liggghts_beta(double e) {
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

double hertz_restitution(double beta) {
  // Dimensionless head-on impact: x'' = -x^1.5 - c x^0.25 x', x(0) = 0, x'(0) = 1,
  // obtained from m x'' = -(4/3) Y sqrt(R) x^1.5 - g(x) x' with the LIGGGHTS
  // damping g = -2 sqrt(5/6) beta sqrt(2 Y sqrt(R x) m). Scaling x by
  // x0 = (m v^2 / K)^(2/5), K = 4/3 Y sqrt(R), and t by x0/v gives
  // c = -2 sqrt(5/6) beta sqrt(2 * 3/4) = -2 sqrt(5/4) beta, independent of v.
  const double c = -2.0 * std::sqrt(5.0 / 4.0) * beta;
  if (c == 0.0) return 1.0;
  auto acc = [&](double x, double v) { return x > 0.0 ? -std::pow(x, 1.5) - c * std::pow(x, 0.25) * v : 0.0; };
  double x = 0.0, v = 1.0;
  const double h = 1e-4;  // RK4: error ~h^4, far below 1e-8 in e
  for (int n = 0; n < 10000000; ++n) {
    // RK4 on (x, v)
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (xn <= 0.0 && n > 0) {
      // Linear interpolation of the exit velocity at x = 0.
      const double s = x / (x - xn);
      return -(v + s * (vn - v));
    }
    x = xn;
    v = vn;
  }
  throw std::runtime_error("hertz_restitution: no separation");
}

double exact_beta(double e) {
  if (!(e > 0.0 && e <= 1.0)) throw std::invalid_argument("restitution must be in (0, 1]");
  if (e == 1.0) return 0.0;
  double lo = -0.999999, hi = 0.0;  // beta <= 0; restitution falls as beta decreases
  for (int it = 0; it < 45; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (hertz_restitution(mid) > e) hi = mid;
    else lo = mid;
  }
  return 0.5 * (lo + hi);
}

double hertz_contact_time(double m, double r, double y, double v) {
  // t = 2 int_0^dmax dd / sqrt(v^2 - 4/5 (K/m) d^2.5) = 2.9432 dmax / v, dmax = (5 m v^2 / (4 K))^(2/5),
  // K = 4/3 Y sqrt(R); equivalently 2.868 (m^2 / (R Y^2 v))^(1/5) (Johnson, Contact Mechanics, 11.2).
  const double K = 4.0 / 3.0 * y * std::sqrt(r);
  return 2.9432 * std::pow(5.0 * m / (4.0 * K), 0.4) * std::pow(v, -0.2);
}

double hertz_max_overlap(double m, double r, double y, double v) {
  const double K = 4.0 / 3.0 * y * std::sqrt(r);
  return std::pow(5.0 * m * v * v / (4.0 * K), 0.4);
}

PairCoefficients make_coefficients(const PairParameters& p) {
  PairCoefficients c;
  c.normal = p.normal;
  c.friction = p.friction;
  c.rolling = p.rolling;
  c.rolling_friction = p.rolling_friction;
  c.cohesion = p.cohesion_energy_density;
  c.tangential = p.tangential;
  c.tangential_reduce = p.tangential_reduce;
  switch (p.normal) {
    case NormalModel::HertzMaterial: {
      const double Y = effective_youngs(p.youngs_modulus_i, p.poisson_i, p.youngs_modulus_j, p.poisson_j);
      const double G = effective_shear(p.youngs_modulus_i, p.poisson_i, p.youngs_modulus_j, p.poisson_j);
      const double beta = p.restitution_exact ? exact_beta(p.restitution) : liggghts_beta(p.restitution);
      c.a_kn = 4.0 / 3.0 * Y;
      c.a_kt = 8.0 * G;
      // g = -2 sqrt(5/6) beta sqrt(S m*), S = 2Y sqrt(R* d) (normal), 8G sqrt(R* d) (tangential)
      c.a_gn = -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(2.0 * Y);
      c.a_gt = -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(8.0 * G);
      break;
    }
    case NormalModel::HertzStiffness:
    case NormalModel::HertzPaper:
      c.a_kn = p.kn;
      c.a_kt = p.kt;
      c.a_gn = p.gn;
      c.a_gt = p.gt;
      break;
  }
  return c;
}

}  // namespace sinter::granular
