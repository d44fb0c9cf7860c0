#include "sinter/sintering/thermal_degradation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace sinter::sintering {

namespace {
// 5-point Gauss-Legendre on [-1, 1].
constexpr std::array<double, 5> kNodes{-0.9061798459386640, -0.5384693101056831, 0.0,
                                       0.5384693101056831, 0.9061798459386640};
constexpr std::array<double, 5> kWeights{0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                         0.4786286704993665, 0.2369268850561891};
constexpr double kNegligible = 1e-15;   // k dt below this: the step does not count
constexpr double kMaxLogChange = 1.0;   // per Gauss sub-interval: ln k changes by at most this
constexpr double kTruncation = 40.0;    // ln k this far below the hot end's: the rest of the step does not count
}  // namespace

ThermalDegradation::ThermalDegradation(const DegradationParameters& p) : p_(p) {
  if (!(p_.pre_exponential >= 0.0) || !std::isfinite(p_.pre_exponential))
    throw std::invalid_argument("ThermalDegradation: the pre-exponential factor must be finite and >= 0");
  if (!(p_.activation_energy >= 0.0) || !std::isfinite(p_.activation_energy))
    throw std::invalid_argument("ThermalDegradation: the activation energy must be finite and >= 0");
  if (!(p_.order >= 0.0) || !std::isfinite(p_.order))
    throw std::invalid_argument("ThermalDegradation: the reaction order must be finite and >= 0");
  E_over_R_ = p_.activation_energy / kGasConstant;
  // k(T) < 1e-30 1/s below T_cold: ln A - E/(R T) < ln 1e-30.
  if (active()) {
    const double span = std::log(p_.pre_exponential) - std::log(1e-30);
    T_cold_ = span > 0.0 ? E_over_R_ / span : 0.0;
  }
}

double ThermalDegradation::rate_constant(double T) const {
  if (!active() || !(T > 0.0)) return 0.0;
  return p_.pre_exponential * std::exp(-E_over_R_ / T);
}

double ThermalDegradation::rate_constant_after(double k0, double T0, double T1) const {
  if (!(k0 > 0.0) || !(T0 > 0.0) || !(T1 > 0.0)) return rate_constant(T1);
  const double d = E_over_R_ * (T1 - T0) / (T0 * T1);
  if (std::abs(d) >= 1e-3) return rate_constant(T1);
  return k0 * (1.0 + d * (1.0 + d * (0.5 + d * (1.0 / 6.0 + d * (1.0 / 24.0)))));
}

double ThermalDegradation::integral(double T0, double T1, double dt) const {
  if (!active() || !(dt > 0.0)) return 0.0;
  const double Tmax = std::max(T0, T1);
  if (Tmax < T_cold_) return 0.0;
  const double k_hot = rate_constant(Tmax);
  if (k_hot * dt < kNegligible) return 0.0;
  if (T0 == T1) return k_hot * dt;  // isothermal: exact
  // With T linear in t, the step's integral is dt/(Tmax - Tmin) times the integral of k over T. In u = 1/T
  // and x = (E/R)(u - 1/Tmax), k = k(Tmax) exp(-x) and dT = -du/u^2, so
  //     K = dt k(Tmax) / (Tmin Tmax) * (1/X) integral_0^X exp(-x) / u(x)^2 dx,   X = (E/R)(1/Tmin - 1/Tmax),
  // the cold end's share falling as exp(-x): parts of width <= 1 in x (5-point Gauss-Legendre, relative error
  // < 1e-13 each) from the hot end, and nothing past x = 40 (a share below 5e-18).
  // A step that crosses 0 K counts its part above it: T is linear in t, so that part lasts dt Tmax/(Tmax - Tmin).
  const double Tlow = std::min(T0, T1);
  if (!(Tlow > 0.0)) dt *= Tmax / (Tmax - Tlow);
  const double Tmin = std::max(Tlow, 1e-3);
  const double X = E_over_R_ * (Tmax - Tmin) / (Tmin * Tmax);
  if (!(X > 0.0)) return k_hot * dt;  // E = 0: k does not depend on T
  const double span = std::min(X, kTruncation);
  // Parts of at most 1 in x, and narrow enough that 1/u^2 changes by at most 10 % over one (a low activation
  // energy: u changes by h Tmax R/E relative over a part).
  const double part_max = std::min(kMaxLogChange, 0.1 * E_over_R_ / Tmax);
  const int n = static_cast<int>(std::clamp(std::ceil(span / part_max), 1.0, 1e7));
  const double h = span / n;
  std::array<double, kNodes.size()> decay{};  // exp(-x) at the nodes relative to the part's start
  for (std::size_t q = 0; q < kNodes.size(); ++q) decay[q] = std::exp(-0.5 * h * (1.0 + kNodes[q]));
  const double u_hot = 1.0 / Tmax, per_x = E_over_R_ > 0.0 ? 1.0 / E_over_R_ : 0.0, step_decay = std::exp(-h);
  double start_decay = 1.0, sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double x0 = k * h;
    double part = 0.0;
    for (std::size_t q = 0; q < kNodes.size(); ++q) {
      const double u = u_hot + (x0 + 0.5 * h * (1.0 + kNodes[q])) * per_x;
      part += kWeights[q] * decay[q] / (u * u);
    }
    sum += start_decay * part;
    start_decay *= step_decay;
  }
  // sum * h/2 is the integral over [0, span]; divided by X (h/X = 1/n when nothing was truncated).
  return dt * k_hot / (Tmin * Tmax) * sum * (0.5 * h / X);
}

double ThermalDegradation::integral(double T0, double T1, double dt, double k0, double k1) const {
  if (!active() || !(dt > 0.0)) return 0.0;
  if (std::max(k0, k1) * dt < kNegligible) return 0.0;
  if (T0 == T1) return k0 * dt;
  // d = ln k1 - ln k0. ln k = ln A - (E/R)/T is not linear in t; its curvature makes the log-mean wrong by about
  // |d| |T1 - T0| / (6 min T) relative: the plain log-mean where that is below 1e-10, corrected below otherwise.
  const double Tmin = std::min(T0, T1);
  if (!(Tmin > 0.0)) return integral(T0, T1, dt);
  const double d = E_over_R_ * (T1 - T0) / (T0 * T1);
  // (exp(d) - 1) / d, by its series where expm1(d)/d would lose digits (|d| < 1e-4: error below d^4/120).
  const double phi = std::abs(d) < 1e-4 ? 1.0 + d * (0.5 + d * (1.0 / 6.0 + d / 24.0)) : std::expm1(d) / d;
  if (std::abs(d) * std::abs(T1 - T0) <= 6e-10 * Tmin) return k0 * dt * phi;
  // Along the step (s = 0..1, T = T0 (1 + e s)), ln k leaves its chord d s by -c2 (s^2 - s) + c3 (s^3 - s) + ...,
  // c2 = (E/R) e^2 / T0, c3 = c2 e: ln k is concave in s. Keeping the first term,
  //     K = k0 dt (phi(d) + c2 J(d)),   J(d) = -integral_0^1 (s^2 - s) exp(d s) ds = sum_n d^n / (n! (n+2)(n+3)),
  // is off by about c2^2/60 + |c3|/4 relative: used where that is below 1e-12 (the history's small steps),
  // the quadrature elsewhere.
  const double e = (T1 - T0) / T0, c2 = E_over_R_ * e * e / T0, c3 = c2 * std::abs(e);
  if (std::abs(d) > 1.0 || c2 * c2 / 60.0 + 0.25 * c3 > 1e-12) return integral(T0, T1, dt);
  // |d| <= 1: the first term left out (n = 17) is below 7.4e-18, and J enters times c2 (< 1e-5 where this is
  // used); tabulated 1/(n! (n+2)(n+3)).
  static constexpr auto kJ = [] {
    std::array<double, 17> c{};
    double factorial = 1.0;
    for (std::size_t n = 0; n < c.size(); ++n) {
      if (n > 0) factorial *= static_cast<double>(n);
      c[n] = 1.0 / (factorial * static_cast<double>((n + 2) * (n + 3)));
    }
    return c;
  }();
  const std::size_t terms = std::abs(d) < 0.05 ? 8 : kJ.size();  // |d| < 0.05: the n = 8 term is below 9e-18
  double J = 0.0;
  for (std::size_t n = terms; n-- > 0;) J = J * d + kJ[n];
  return k0 * dt * (phi + c2 * J);
}

bool ThermalDegradation::negligible(double Tmax, double duration) const {
  if (!active() || !(duration > 0.0) || Tmax < T_cold_) return true;
  return rate_constant(Tmax) * duration < kNegligible;
}

double ThermalDegradation::degraded(double w0, double K) const {
  if (!(K > 0.0)) return w0;
  const double u0 = 1.0 - w0;  // the remaining fraction
  if (!(u0 > 0.0)) return 1.0;
  const double n = p_.order;
  // The loss written as w0 + u0 (1 - u1/u0), 1 - u1/u0 by expm1, so a small loss keeps its digits.
  if (n == 1.0) return std::min(1.0, w0 + u0 * -std::expm1(-K));
  // (u1/u0)^(1-n) = 1 - r,  r = (1 - n) K / u0^(1-n)
  const double r = (1.0 - n) * K / std::pow(u0, 1.0 - n);
  if (r >= 1.0) return 1.0;  // n < 1: consumed in finite time
  return std::min(1.0, w0 + u0 * -std::expm1(std::log1p(-r) / (1.0 - n)));
}

}  // namespace sinter::sintering
