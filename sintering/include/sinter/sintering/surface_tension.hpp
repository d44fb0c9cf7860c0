#pragma once
// Surface tension of the melt, linear in temperature (Wu 1982 form):
// gamma(T) = gamma_ref + slope (T - T_ref), floored at 10 % of gamma_ref.
namespace sinter::sintering {

struct SurfaceTension {
  double gamma_ref = 0.0277;  // N/m at T_ref
  double T_ref = 473.15;      // K
  double slope = -7.2e-5;     // N/(m K)
  double operator()(double T) const;
};

}  // namespace sinter::sintering
