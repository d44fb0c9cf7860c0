// Pokluda et al. (1997) modified Frenkel neck growth; see neck_growth.hpp.
//
// With v = ln tan(theta) the separable ODE becomes
//   dtau/dv = (dtheta/dv) / (dtheta/dtau) = 2^(5/3) (1 - c) (1 + c)^(1/3) / (2 - c)^(1/3),  c = cos(theta),
// smooth and bounded on the whole real line: ~2 e^(2v) at contact (tau ~ theta^2),
// -> 2^(4/3) as theta -> pi/2 (tau grows linearly in v there, theta approaches pi/2
// exponentially in tau). tau(v) is tabulated once on a uniform v grid; between
// nodes it is the node value plus an 8-point Gauss-Legendre integral, exact to
// rounding for this integrand on intervals of 0.05.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "sinter/sintering/neck_contact_law.hpp"
#include "sinter/sintering/neck_growth.hpp"

namespace sinter::sintering {
namespace {

constexpr double k2to5over3 = 3.1748021039363987;  // 2^(5/3)
constexpr double k2to4over3 = 2.5198420997897464;  // 2^(4/3), dtau/dv as theta -> pi/2
constexpr double k2tominus5over3 = 1.0 / k2to5over3;

constexpr std::array<double, 8> kGLx{-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                     -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                     0.7966664774136267,  0.9602898564975363};
constexpr std::array<double, 8> kGLw{0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                     0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                     0.2223810344533745, 0.1012285362903763};

struct Trig {
  double c, s;  // cos(theta), sin(theta)
};

// cos and sin of theta = atan(e^v), without cancellation at either end.
Trig trig_of_v(double v) {
  if (v > 0.0) {
    const double t = std::exp(-v), r = 1.0 / std::sqrt(1.0 + t * t);
    return {t * r, r};
  }
  const double t = std::exp(v), r = 1.0 / std::sqrt(1.0 + t * t);
  return {r, t * r};
}

double dtau_dv(double v) {
  const Trig g = trig_of_v(v);
  const double one_minus_c = g.s * g.s / (1.0 + g.c);
  return k2to5over3 * one_minus_c * std::cbrt(1.0 + g.c) / std::cbrt(2.0 - g.c);
}

double gauss(double v0, double v1) {
  const double m = 0.5 * (v0 + v1), h = 0.5 * (v1 - v0);
  double sum = 0.0;
  for (std::size_t q = 0; q < kGLx.size(); ++q) sum += kGLw[q] * dtau_dv(m + h * kGLx[q]);
  return h * sum;
}

struct Table {
  static constexpr double v_min = -20.0, v_max = 40.0, dv = 0.05;
  static constexpr int n = 1200;  // intervals: (v_max - v_min) / dv
  std::vector<double> tau;        // tau(v_min + i dv), i = 0..n

  Table() : tau(n + 1) {
    // Below v_min (theta < 2.1e-9) the series tau = theta^2 + theta^4/6 is exact in double.
    const double th = std::atan(std::exp(v_min));
    tau[0] = th * th * (1.0 + th * th / 6.0);
    for (int i = 0; i < n; ++i) tau[i + 1] = tau[i] + gauss(node(i), node(i + 1));
  }
  static double node(int i) { return v_min + dv * i; }

  double tau_of_v(double v) const {
    if (v <= v_min) {
      const double th = std::atan(std::exp(v));
      return th * th * (1.0 + th * th / 6.0);
    }
    if (v >= v_max) return tau[n] + k2to4over3 * (v - v_max);
    const int i = std::min(n - 1, static_cast<int>((v - v_min) / dv));
    return tau[i] + gauss(node(i), v);
  }

  // theta(tau) as (cos, sin).
  Trig trig_of_tau(double t) const {
    if (t <= tau[0]) {
      const double th = std::sqrt(t * (1.0 - t / 6.0));  // inverse of the series above
      return {std::cos(th), std::sin(th)};
    }
    if (t >= tau[n]) return trig_of_v(v_max + (t - tau[n]) / k2to4over3);
    const auto it = std::upper_bound(tau.begin(), tau.end(), t);
    const int i = static_cast<int>(it - tau.begin()) - 1;  // tau[i] <= t < tau[i+1]
    const double lo = node(i), hi = node(i + 1);
    double v = lo + dv * (t - tau[i]) / (tau[i + 1] - tau[i]);
    // Newton on tau(v) = t (tau is increasing and smooth in v): quadratic from the secant guess.
    for (int k = 0; k < 20; ++k) {
      const double f = tau[i] + gauss(lo, v) - t;
      const double step = f / dtau_dv(v);
      const double next = std::clamp(v - step, lo, hi);
      const bool done = std::abs(next - v) <= 1e-15 * std::max(1.0, std::abs(v));
      v = next;
      if (done) break;
    }
    return trig_of_v(v);
  }
};

const Table& table() {
  static const Table t;  // built once, immutable: safe to share between threads
  return t;
}

// m = 1 - cos(theta) at which ((a/a0) cos theta)^3 = 4 c^3 / ((1 + c)^2 (2 - c)) = rho0/rho. In m,
// 1 - that = F(m) = m (12 - 15 m + 5 m^2) / ((2 - m)^2 (1 + m)), increasing from F(0) = 0 (F ~ 3m) to
// F(1) = 1 (theta = pi/2); F(m) <= 3m, so Newton from m = (1 - rho0/rho)/3 approaches from below.
double one_minus_cos_at(double target) {  // target = 1 - ((a/a0) cos theta)^3
  if (target <= 0.0) return 0.0;
  if (target >= 1.0) return 1.0;
  double lo = 0.0, hi = 1.0, m = target / 3.0;
  for (int k = 0; k < 60; ++k) {
    const double N = m * (12.0 - 15.0 * m + 5.0 * m * m), D = (2.0 - m) * (2.0 - m) * (1.0 + m);
    const double f = N / D - target;
    if (f == 0.0) break;
    if (f > 0.0) hi = m; else lo = m;
    const double dN = 12.0 - 30.0 * m + 15.0 * m * m, dD = -3.0 * m * (2.0 - m);
    double next = m - f * D * D / (dN * D - N * dD);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // safeguard: bisection
    const bool done = std::abs(next - m) <= 1e-15 * m;
    m = next;
    if (done) break;
  }
  return m;
}

double one_minus_cos_at_density(double density, double initial_density) {
  return one_minus_cos_at((density - initial_density) / density);  // 1 - rho0/rho
}

}  // namespace

double pokluda_one_minus_cos_at_shrinkage(double shrinkage) {
  const double g = 1.0 - std::clamp(shrinkage, 0.0, 1.0);
  // 1 - g^3 without cancellation near contact: (1 - g)(1 + g + g^2).
  return one_minus_cos_at(std::clamp(shrinkage, 0.0, 1.0) * (1.0 + g + g * g));
}

double PokludaNeckGrowth::angle(double tau) const {
  const Trig g = table().trig_of_tau(std::max(0.0, tau));
  return std::atan2(g.s, g.c);
}

NeckState PokludaNeckGrowth::state(double tau, double initial_density) const {
  const Trig g = table().trig_of_tau(std::max(0.0, tau));
  const double c = g.c, m = g.s * g.s / (1.0 + c);  // m = 1 - cos(theta), without cancellation
  const double d = (1.0 + c) * (1.0 + c) * (2.0 - c);
  NeckState s;
  s.neck_ratio = std::cbrt(4.0 / d) * g.s;
  // q = ((a/a0) cos theta)^3 = (1 - dL/L0)^3 = 4 c^3 / d, and 1 - q = m (12 - 15 m + 5 m^2) / d exactly,
  // so dL/L0 = 1 - q^(1/3) = (1 - q) / (1 + q^(1/3) + q^(2/3)) keeps full precision near contact.
  const double q = 4.0 * c * c * c / d, cq = std::cbrt(q);
  s.shrinkage = m * (12.0 - 15.0 * m + 5.0 * m * m) / d / (1.0 + cq + cq * cq);
  // Full density when rho0 / q = 1; beyond it the cell is dense (as in Frenkel).
  const double dense_shrinkage = 1.0 - std::cbrt(initial_density);
  if (s.shrinkage >= dense_shrinkage) {
    s.shrinkage = dense_shrinkage;
    s.density = 1.0;
  } else {
    s.density = std::min(1.0, initial_density / q);
  }
  return s;
}

// rho = rho0 / g^3 with g = (a/a0) cos(theta), so d rho/d tau = -3 rho (d ln g/d theta) (d theta/d tau);
// the product simplifies (sin^2 / (1 - cos) = 1 + cos) to a form regular at theta = 0:
//   d rho/d tau = 3 rho 2^(-5/3) (1 + c)^(2/3) (2 - c)^(1/3) [1 - c/3 (2/(1 + c) - 1/(2 - c))],
// which is 3/2 rho at contact (the small-angle law dL/L0 = tau/2).
double PokludaNeckGrowth::density_rate_at(double density, double initial_density) const {
  const double rho = std::max(density, initial_density);
  const double m = one_minus_cos_at_density(rho, initial_density), c = 1.0 - m;
  const double bracket = 1.0 - c / 3.0 * (2.0 / (2.0 - m) - 1.0 / (1.0 + m));
  return 3.0 * rho * k2tominus5over3 * std::cbrt((2.0 - m) * (2.0 - m) * (1.0 + m)) * bracket;
}

double PokludaNeckGrowth::clock_at_density(double density, double initial_density) const {
  const double rho = std::min(std::max(density, initial_density), 1.0);
  const double m = one_minus_cos_at_density(rho, initial_density);
  if (m <= 0.0) return 0.0;
  return table().tau_of_v(std::log(std::sqrt(m * (2.0 - m)) / (1.0 - m)));
}

}  // namespace sinter::sintering
