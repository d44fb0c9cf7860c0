#pragma once
// Sintering at every neck of a particle packing. Sintering takes seconds and
// contacts ring in microseconds, so this phase has no inertia: each step
// solves the force balance of viscous contacts (neck_contact_law.hpp),
//   sum over contacts of [ -K_c v_rel - gamma a0 S n ] + body force = 0   per particle,
//   K_c = eta_c a0 C (n n^T + beta (I - n n^T)),
// for the particle velocities, as discrete sintering models do
// (Parhami & McMeeking 1998; Martin, Bouvard & Shima 2003, dp3D). The
// equations are the stationarity of dissipation minus the power of the
// sintering forces, the loads and the box pressure, so the matrix is
// symmetric positive definite and conjugate gradients solve it. Positions and
// each contact's approach then move by one forward-Euler step, sized so no
// contact's approach changes by more than max_approach_step.
//
// Unknowns: the velocity of every free particle; one vertical velocity shared
// by the particles bound to a loaded platform; the strain rate of each
// periodic axis whose length is free (zero mean stress, or a pressure).
// Particles do not rotate: the tangential term (beta > 0) stands for the
// neck's resistance to sliding and rolling both.
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "sinter/sintering/neck_contact_law.hpp"
#include "sinter/sintering/surface_tension.hpp"
#include "sinter/sintering/viscosity.hpp"

namespace sinter::sintering {

enum class ParticleMotion : std::uint8_t {
  Free,      // moves by the force balance
  Platform,  // bound to the platform: moves with it (vertically only)
  Fixed,     // does not move (beyond the box's strain)
};

struct NeckNetworkParticles {
  std::vector<double> x, y, z;            // m
  std::vector<double> radius;             // m, of the sphere before sintering (its volume is kept)
  std::vector<double> temperature;        // K
  std::vector<ParticleMotion> motion;
  std::size_t size() const { return x.size(); }
  void push_back(double px, double py, double pz, double r, double T, ParticleMotion m);
};

struct NeckNetworkSettings {
  // Periodic lengths along x, y, z (0: not periodic), and whether each periodic length follows the stress
  // (free sintering of a representative volume) or is held (the layer is bonded to a wide part).
  std::array<double, 3> period{0.0, 0.0, 0.0};
  std::array<bool, 3> free_strain{false, false, false};
  double box_pressure = 0.0;  // Pa, compressive, on the free axes; needs all three axes periodic
  // A frictionless plane at this height that pushes but neither pulls nor bonds (the window).
  double window_z = -std::numeric_limits<double>::infinity();
  // The platform: held in place, or pushed toward the window (-z) by platform_force.
  bool platform_loaded = false;
  double platform_force = 0.0;        // N
  std::array<double, 3> gravity{0.0, 0.0, 0.0};  // m/s^2, on free particles
  double solid_density = 1050.0;      // kg/m^3
  double tangential_ratio = 1.0;      // beta: tangential / normal viscous coefficient, > 0
  double max_approach_step = 2e-3;    // largest change of a contact's u = h/a0 in one step
  // Necks colder than the flow range, or at approach_limit, are rigid: their spheres move as one group (one
  // velocity; rigid_contacts). A flowing neck more viscous than this factor times the most fluid neck of the
  // step gets that bound, which keeps the system's condition number finite; its approach over the step is
  // then at most 1/viscosity_contrast of the fluid necks' (capped_contacts).
  double viscosity_contrast = 1e4;
  double overlap_to_approach = 1.0;   // a contact found at overlap delta starts at u = this * delta / a0
  // A neck that has approached this far stops flowing (a crosslinked network's arrest, the continuum model's
  // network_strain_limit: u = 2 dL/L0 for a pair): it becomes rigid. Infinite: none.
  double approach_limit = std::numeric_limits<double>::infinity();
  double solver_tolerance = 1e-10;    // relative residual
  int solver_max_iterations = 20000;
};

struct NeckContact {
  std::uint32_t i = 0, j = 0;
  double approach = 0.0;  // u = h / a0
  double neck_radius = 0.0;  // m, from the law at the current approach
};

struct NeckStepReport {
  double dt = 0.0;              // s taken
  double max_rate = 0.0;        // 1/s, the largest |du/dt| of the step
  int solver_iterations = 0;
  double solver_error = 0.0;    // relative residual reached
  std::size_t contacts = 0, capped_contacts = 0, window_contacts = 0, pinned_clusters = 0;
  std::size_t rigid_contacts = 0;  // necks that cannot flow: their spheres move as one group
  double platform_velocity = 0.0;           // m/s, +z away from the window
  std::array<double, 3> strain_rate{0.0, 0.0, 0.0};  // 1/s, of the free periodic axes
};

class NeckNetwork {
public:
  // `contacts`: necks carried over from an earlier network of the same particles (their approach kept); any
  // other touching pair becomes a new contact at overlap_to_approach * overlap / a0.
  NeckNetwork(NeckNetworkParticles particles, NeckNetworkSettings settings,
              std::shared_ptr<const NeckContactLaw> law, std::shared_ptr<const ViscosityModel> viscosity,
              SurfaceTension gamma, std::span<const NeckContact> contacts = {});
  ~NeckNetwork();
  NeckNetwork(NeckNetwork&&) noexcept;
  NeckNetwork& operator=(NeckNetwork&&) noexcept;

  // One step of at most dt_limit seconds at the current temperatures. Returns the step taken; dt = dt_limit
  // when nothing can flow. Throws std::runtime_error naming the cause if the force balance cannot be solved.
  NeckStepReport step(double dt_limit);
  // Steps until `duration` seconds have passed; returns the last step's report (dt = the total).
  NeckStepReport advance(double duration);

  void set_temperatures(std::span<const double> T);
  void set_motions(std::span<const ParticleMotion> motion);
  const NeckNetworkParticles& particles() const;
  std::span<const NeckContact> contacts() const;
  std::array<double, 3> period() const;  // current periodic lengths
  double time() const;

  // Sphere volume (before sintering, so conserved) inside z0 <= z < z1, over the box's lateral area;
  // needs x and y periodic. Spheres crossing a face count by the exact cap volume.
  double solid_fraction_in_slab(double z0, double z1) const;
  // Total sphere volume over the periodic box volume; needs all three axes periodic.
  double solid_fraction() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sinter::sintering
