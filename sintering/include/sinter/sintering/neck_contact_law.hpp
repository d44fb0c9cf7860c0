#pragma once
// A viscous sintering contact between two particles, as the particle-scale
// sintering (neck_network.hpp) needs it: for a contact whose centres have
// approached by h since touching, the neck it has, the force surface tension
// pulls the centres together with, and the viscous resistance to approaching
// faster. With those two, a contact is the linear viscous law
//   F_n = eta a0 C(u) w - gamma a0 S(u)        (w = dh/dt, u = h / a0),
// positive F_n pushing the particles apart (Parhami & McMeeking 1998 and
// Martin's dp3D use the same form with grain-boundary-diffusion coefficients).
// Each law is one class and one row in neck_contact_law.cpp's registry.
#include <memory>
#include <string>
#include <vector>

namespace sinter::sintering {

struct NeckContactState {
  double angle = 0.0;       // rad, the neck's half-angle theta
  double neck_ratio = 0.0;  // neck radius / a0
  double force = 0.0;       // sintering force / (gamma a0)
  double resistance = 0.0;  // normal viscous coefficient / (eta a0)
  double free_rate = 0.0;   // du/dtau of an unloaded pair, tau = gamma t / (eta a0)
};

class NeckContactLaw {
public:
  virtual ~NeckContactLaw() = default;
  // The contact after a dimensionless approach u = h / a0 >= 0 (u = 0: touching).
  virtual NeckContactState at_approach(double u) const = 0;
  // The approach at which the law's geometry ends (the two particles have become one).
  virtual double max_approach() const = 0;
  virtual std::string name() const = 0;
};

// Pokluda, Bellehumeur & Vlachopoulos (1997) made a contact law by the same
// energy balance it rests on: viscous dissipation = surface-energy release +
// work of the load. Dissipation is quadratic in the approach rate w, the other
// two are linear, so  C w^2 = (gamma dS/dh + F) w  with S the pair's surface:
//   w = (gamma a0 S + F) / (eta a0 C),   S = -(dS/dtheta)/(dD/dtheta) / a0,
// and C is fixed by requiring that the unloaded pair (F = 0) follows the
// Pokluda ODE exactly. With r = a/a0 = [4 / ((1 + c)^2 (2 - c))]^(1/3), c = cos theta:
//   centre distance D = 2 a0 r c,   u = 2 (1 - r c)   (twice Pokluda's dL/L0),
//   S(u) = pi r c (1 + c)                                (2 pi at contact, 0 at coalescence),
//   C(u) = pi 2^(-1/3) (1 + c)^(4/3) (2 - c)^(2/3)       (2 pi at contact, 2^(1/3) pi at coalescence),
//   du/dtau = S / C = 2^(1/3) r c (1 + c)^(-1/3) (2 - c)^(-2/3)   (1 at contact: u = tau early).
// Under a load F (compressive positive) the approach is (1 + F / (gamma a0 S)) times the free one.
class PokludaNeckContact final : public NeckContactLaw {
public:
  NeckContactState at_approach(double u) const override;
  double max_approach() const override { return 2.0; }
  std::string name() const override { return "pokluda"; }
};

std::unique_ptr<NeckContactLaw> make_neck_contact_law(const std::string& name);
std::vector<std::string> neck_contact_laws();

// 1 - cos(theta) of Pokluda's geometry at the linear shrinkage dL/L0 = 1 - (a/a0) cos(theta), in [0, 1].
double pokluda_one_minus_cos_at_shrinkage(double shrinkage);

}  // namespace sinter::sintering
