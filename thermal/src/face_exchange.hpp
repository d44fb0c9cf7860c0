#pragma once
// Heat lost through an end face of the column: the half cell between the cell
// centre and the face (resistance r_half = (dz/2)/k) in series with the
// exchange h (T_f - T_env) + eps sigma (T_f^4 - T_env^4) at the face.
#include "sinter/thermal/column1d.hpp"

namespace sinter::thermal::detail {

inline constexpr double kStefanBoltzmann = 5.670374419e-8;  // W/(m^2 K^4)

// Exchange flux at face temperature T_f (positive = leaving the column), W/m^2.
double face_exchange_flux(const FaceExchange& fx, double T_face) noexcept;

// Loss [W/m^2] through the face for cell-centre temperature T_cell. Solves
// (T_cell - T_f)/r_half = exchange(T_f) for T_f by Newton's method (the
// residual is increasing and convex in T_f, so Newton converges monotonically
// after at most one overshoot). Allocation-free and noexcept (RHS-safe).
double face_loss(const FaceExchange& fx, double T_cell, double r_half) noexcept;

}  // namespace sinter::thermal::detail
