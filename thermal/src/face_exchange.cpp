#include "face_exchange.hpp"

#include <cmath>

namespace sinter::thermal::detail {

double face_exchange_flux(const FaceExchange& fx, double T_face) noexcept {
  const double Te = fx.T_env;
  const double T2 = T_face * T_face, Te2 = Te * Te;
  return fx.h * (T_face - Te) + fx.emissivity * kStefanBoltzmann * (T2 * T2 - Te2 * Te2);
}

double face_loss(const FaceExchange& fx, double T_cell, double r_half) noexcept {
  if (fx.h == 0.0 && fx.emissivity == 0.0) return 0.0;
  const double Te = fx.T_env;
  const double es = fx.emissivity * kStefanBoltzmann;
  // Start from the combined linear conductance with radiation linearised at T_cell:
  // eps sigma (T^4 - Te^4) = h_rad (T - Te), h_rad = eps sigma (T^2 + Te^2)(T + Te).
  const double h_lin = fx.h + es * (T_cell * T_cell + Te * Te) * (T_cell + Te);
  const double q_lin = (T_cell - Te) * h_lin / (1.0 + h_lin * r_half);
  if (fx.emissivity == 0.0) return q_lin;  // exact for pure convection
  double Tf = T_cell - q_lin * r_half;
  const double g_r = 1.0 / r_half;
  for (int it = 0; it < 50; ++it) {
    const double F = face_exchange_flux(fx, Tf) - (T_cell - Tf) * g_r;
    const double dF = fx.h + 4.0 * es * Tf * Tf * Tf + g_r;
    if (!(dF > 0.0)) break;
    const double step = F / dF;
    Tf -= step;
    if (std::abs(step) <= 1e-14 * std::abs(Tf)) return face_exchange_flux(fx, Tf);
  }
  if (!std::isfinite(Tf)) return q_lin;
  return face_exchange_flux(fx, Tf);
}

}  // namespace sinter::thermal::detail
