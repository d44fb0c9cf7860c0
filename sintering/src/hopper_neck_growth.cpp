// Hopper's (1990) exact solution for two coalescing viscous cylinders; see neck_growth.hpp.
//
// With nu = exp(-v) the exact time integral (physics.md 2.3) becomes
//   d tau_f / d v = (pi/2) / (sqrt(1 + nu^2) K(nu^2)),   tau_f = gamma t / (eta R_f),  R_f = sqrt(2) a0,
// which vanishes logarithmically at contact (v -> 0, K -> infinity) and tends to 1 as the pair
// becomes one cylinder (v -> infinity). In y = ln v the integrand v d tau_f/dv is smooth and decays
// exponentially towards contact, so tau_f(y) is tabulated once on a uniform y grid by 8-point
// Gauss-Legendre per interval, and inverted by Newton. K is evaluated by the arithmetic-geometric
// mean with the complementary modulus k' = sqrt(1 - nu^4) computed without cancellation.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "sinter/sintering/neck_growth.hpp"

namespace sinter::sintering {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSqrt2 = std::numbers::sqrt2;

constexpr std::array<double, 8> kGLx{-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                     -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                     0.7966664774136267,  0.9602898564975363};
constexpr std::array<double, 8> kGLw{0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                     0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                     0.2223810344533745, 0.1012285362903763};

// Complete elliptic integral of the first kind, K = pi / (2 AGM(1, k')), from the complementary modulus.
double elliptic_k_from_complement(double kc) {
  double a = 1.0, b = kc;
  for (int i = 0; i < 40 && std::abs(a - b) > 1e-16 * a; ++i) {
    const double m = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = m;
  }
  return kPi / (2.0 * a);
}

// K(nu^2) at nu = exp(-v): k' = sqrt(1 - exp(-4 v)).
double elliptic_k_at(double v) { return elliptic_k_from_complement(std::sqrt(-std::expm1(-4.0 * v))); }

double dtauf_dv(double v) {
  const double nu = std::exp(-v);
  return 0.5 * kPi / (std::sqrt(1.0 + nu * nu) * elliptic_k_at(v));
}

double dtauf_dy(double y) {
  const double v = std::exp(y);
  return v * dtauf_dv(v);
}

double gauss(double y0, double y1) {
  const double m = 0.5 * (y0 + y1), h = 0.5 * (y1 - y0);
  double sum = 0.0;
  for (std::size_t q = 0; q < kGLx.size(); ++q) sum += kGLw[q] * dtauf_dy(m + h * kGLx[q]);
  return h * sum;
}

// Below y_min (v < 4e-18, necks below 1e-17 a0) K(nu^2) = ln(4/k') = (1/2) ln(4/v) and
// sqrt(1 + nu^2) = sqrt(2) to 1e-17, so d tau_f/dv = (pi/sqrt 2)/ln(4/v) and, with L = ln(4/v),
//   tau_f = (pi/sqrt 2) Integral_0^v dv'/ln(4/v') = 4 (pi/sqrt 2) E1(L)   (E1(L) = -Ei(-L)).
constexpr double kNearContact = 4.0 * kPi / kSqrt2;
// e^L E1(L) for L >= 1 by its continued fraction 1/(L+1- 1/(L+3- 4/(L+5- ...))) (modified Lentz);
// libstdc++'s expint loses accuracy beyond L ~ 100 (0.7 % at 146).
double scaled_e1(double L) {
  double b = L + 1.0, c = 1e300, d = 1.0 / b, h = d;
  for (int i = 1; i < 500; ++i) {
    const double a = -static_cast<double>(i) * i;
    b += 2.0;
    d = 1.0 / (a * d + b);
    c = b + a / c;
    const double delta = c * d;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return h;
}
double tauf_near_contact(double v) {
  const double L = std::log(4.0 / v);
  return kNearContact * std::exp(-L) * scaled_e1(L);
}
// Inverse by Newton on ln E1(L) = -L + ln(e^L E1) = ln(t / c), nearly linear in L (slope -1/(L e^L E1)).
double v_near_contact(double t, double v_start) {
  double L = std::log(4.0 / v_start);
  const double target = std::log(t / kNearContact);
  for (int k = 0; k < 100; ++k) {
    const double se = scaled_e1(L);
    const double f = -L + std::log(se) - target;
    const double df = -1.0 / (L * se);
    const double next = std::max(L - f / df, 0.5 * L);
    const bool done = std::abs(next - L) <= 1e-14 * L;
    L = next;
    if (done) break;
  }
  return 4.0 * std::exp(-L);
}

struct Table {
  static constexpr double y_min = -40.0, y_max = 4.0, dy = 0.05;
  static constexpr int n = 880;  // (y_max - y_min) / dy
  std::vector<double> tauf;      // tau_f(y_min + i dy)

  Table() : tauf(n + 1) {
    tauf[0] = tauf_near_contact(std::exp(y_min));
    for (int i = 0; i < n; ++i) tauf[i + 1] = tauf[i] + gauss(node(i), node(i + 1));
  }
  static double node(int i) { return y_min + dy * i; }

  double tauf_of_v(double v) const {
    if (v <= 0.0) return 0.0;
    const double y = std::log(v);
    if (y <= y_min) return tauf_near_contact(v);
    // Beyond y_max nu < 1e-23: the slope is 1 to double precision.
    if (y >= y_max) return tauf[n] + (v - std::exp(y_max));
    const int i = std::min(n - 1, static_cast<int>((y - y_min) / dy));
    return tauf[i] + gauss(node(i), y);
  }

  double v_of_tauf(double t) const {
    if (t <= 0.0) return 0.0;
    if (t <= tauf[0]) {
      return v_near_contact(t, std::exp(y_min));
    }
    if (t >= tauf[n]) return std::exp(y_max) + (t - tauf[n]);
    const auto it = std::upper_bound(tauf.begin(), tauf.end(), t);
    const int i = static_cast<int>(it - tauf.begin()) - 1;
    const double lo = node(i), hi = node(i + 1);
    double y = lo + dy * (t - tauf[i]) / (tauf[i + 1] - tauf[i]);
    for (int k = 0; k < 30; ++k) {
      const double f = tauf[i] + gauss(lo, y) - t;
      const double next = std::clamp(y - f / dtauf_dy(y), lo, hi);
      const bool done = std::abs(next - y) <= 1e-15 * std::max(1.0, std::abs(y));
      y = next;
      if (done) break;
    }
    return std::exp(y);
  }
};

const Table& table() {
  static const Table t;  // built once, immutable: safe to share between threads
  return t;
}

// Geometry at nu = exp(-v), with s = 1 - nu carried without cancellation.
struct Shape {
  double nu, s;
  double neck_ratio() const { return kSqrt2 * s / std::sqrt(1.0 + nu * nu); }  // x / a0
  // dL/L0 = 1 - sqrt(q), q = (1 + nu)^2 / (2 (1 + nu^2)) = 1 - s^2 / (2 (1 + nu^2)).
  double shrinkage() const {
    const double one_minus_q = s * s / (2.0 * (1.0 + nu * nu));
    return one_minus_q / (1.0 + std::sqrt(1.0 - one_minus_q));
  }
};
Shape shape_of_v(double v) { return {std::exp(-v), -std::expm1(-v)}; }

// v at which the centre approach is dL/L0 = e (0 <= e <= 1 - 1/sqrt 2): from q = (1 - e)^2,
// c = 2q - 1, nu = c / (1 + sqrt(1 - c^2)); 1 - c = 2 (1 - q) = 2 e (2 - e) keeps precision near contact.
double v_at_shrinkage(double e) {
  if (e <= 0.0) return 0.0;
  const double one_minus_c = 2.0 * e * (2.0 - e);
  if (one_minus_c >= 1.0) return std::numeric_limits<double>::infinity();
  const double c = 1.0 - one_minus_c, r = std::sqrt(one_minus_c * (1.0 + c));
  const double s = (1.0 + r - c) / (1.0 + r);  // 1 - nu
  return -std::log1p(-s);
}

constexpr double kFinalShrinkage = 1.0 - 1.0 / kSqrt2;  // one cylinder of radius sqrt(2) a0

NeckState state_at(double v, double initial_density) {
  const Shape g = shape_of_v(v);
  return isotropic_centre_approach(g.neck_ratio(), g.shrinkage(), initial_density);
}

}  // namespace

double HopperNeckGrowth::nu(double tau) const { return std::exp(-table().v_of_tauf(std::max(0.0, tau) / kSqrt2)); }

double HopperNeckGrowth::clock_at_nu(double nu_value) {
  if (nu_value >= 1.0) return 0.0;
  if (nu_value <= 0.0) return std::numeric_limits<double>::infinity();
  return kSqrt2 * table().tauf_of_v(-std::log(nu_value));
}

NeckState HopperNeckGrowth::state(double tau, double initial_density) const {
  return state_at(table().v_of_tauf(std::max(0.0, tau) / kSqrt2), initial_density);
}

// rho = rho0 / (1 - e)^3: d rho/d tau = 3 rho / (1 - e) de/dtau, and from the shape and the time integral
//   de/dtau = (1 - nu) nu K(nu^2) / (pi (1 + nu^2)),
// which vanishes at contact like s ln(1/s): shrinkage of two cylinders starts as (tau ln tau)^2.
double HopperNeckGrowth::density_rate_at(double density, double initial_density) const {
  const double rho = std::max(density, initial_density);
  const double e = std::min(1.0 - std::cbrt(initial_density / rho), kFinalShrinkage);
  const double v = v_at_shrinkage(e);
  if (!std::isfinite(v)) return 0.0;
  const Shape g = shape_of_v(v);
  const double de = g.s * g.nu * elliptic_k_at(v) / (kPi * (1.0 + g.nu * g.nu));
  return 3.0 * rho / (1.0 - e) * de;
}

double HopperNeckGrowth::clock_at_density(double density, double initial_density) const {
  const double rho = std::min(std::max(density, initial_density), 1.0);
  const double e = 1.0 - std::cbrt(initial_density / rho);
  if (e >= kFinalShrinkage) return std::numeric_limits<double>::infinity();
  return kSqrt2 * table().tauf_of_v(v_at_shrinkage(e));
}

}  // namespace sinter::sintering
