#pragma once
// The particle-scale build (docs/column.md): a column of the real powder, periodic in x and y, built layer by
// layer as the printer builds it. Each layer:
//   rise      the part (every particle placed so far, one rigid body with the platform) rises by `rise`;
//   fill      fresh spheres are placed at random, without overlap, in the gap between the window and the part
//             (random sequential addition, to fill_packing of the gap), then settle under the scene's gravity
//             (DEM, the part kinematic);
//   compress  the part descends by `descent` at compression_speed, pressing the fresh layer onto the window,
//             then the bed relaxes (DEM);
//   sinter    over the thermal stage's temperature history every particle takes its temperature at its
//             height, and every neck sinters (sintering/neck_network.hpp): fresh particles and any part
//             particle above the glass transition move by the force balance, colder part particles stay
//             bound to the platform, which is held (or pressed with hold_pressure).
// z = 0 is the window's face; the part grows downward from the platform, upside down as in the printer.
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "sinter/coupling/column_state.hpp"
#include "sinter/sintering/neck_contact_law.hpp"
#include "sinter/sintering/neck_network.hpp"
#include "sinter/sintering/surface_tension.hpp"
#include "sinter/sintering/thermal_degradation.hpp"
#include "sinter/sintering/viscosity.hpp"

namespace sinter::coupling {

struct ParticleColumnSettings {
  double width = 1.6e-3;          // m, the periodic side along x and y (20 diameters of the 80 um powder)
  double radius = 40e-6;          // m
  double rise = 1000e-6;          // m, platform rise per layer
  double descent = 500e-6;        // m, compression per layer
  double fill_packing = 0.32;     // solid fraction of the gap's random fill
  double gravity = -9.81;         // m/s^2 along z: negative pulls toward the window (+1 g), 0, positive (-1 g)
  double initial_temperature = 298.15;  // K of fresh powder
  // DEM of the fill and the compression
  double density = 1050.0;        // kg/m^3
  double youngs_modulus = 5e6;    // Pa, softened (docs/column.md: the cost it saves and what it changes)
  double poisson = 0.35;
  double restitution = 0.5;
  double friction = 0.5;
  double rolling_friction = 0.0;
  double cohesion_energy_density = 0.0;  // J/m^3 (SJKR)
  double dt = 0.0;                // s; 0: a fifth of the Rayleigh time
  double settle_time = 0.02;      // s
  double compression_speed = 0.05;  // m/s
  double relax_time = 0.005;      // s after the descent
  int threads = 1;
  std::uint64_t seed = 1;
  // Sintering
  double tangential_ratio = 1.0;
  double max_approach_step = 2e-3;
  double viscosity_contrast = 1e4;
  double hold_pressure = 0.0;     // Pa on the platform while sintering; 0: the platform is held in place
  double network_strain_limit = 0.0;  // a neck stops at this linear shrinkage (u = 2 x it); 0: the textbook melt
  // Thermal degradation of the spheres (sintering/thermal_degradation.hpp, the cells' law): each sphere loses
  // solid over its own temperature history and shrinks in place, r = radius (1 - w)^(1/3); none when the
  // pre-exponential factor is 0.
  sintering::DegradationParameters degradation;
  // A sphere that has lost more than this fraction of its solid stops the build: a decomposing melt foams and
  // flows, which a sphere shrinking in place among its necks does not describe.
  double max_degraded_fraction = 0.05;
};

// The temperature a sphere at height z sees at time t of the layer's cycle (t from 0).
using ColumnTemperature = std::function<double(double z, double t)>;

class ParticleColumn {
public:
  ParticleColumn(ParticleColumnSettings settings, std::shared_ptr<const sintering::NeckContactLaw> law,
                 std::shared_ptr<const sintering::ViscosityModel> viscosity, sintering::SurfaceTension gamma);
  ~ParticleColumn();

  // Rise, fill, settle and compress the next layer.
  ParticleColumnLayer& place_layer();
  // Sinter over one cycle, stepping at the given sample times (from 0; temperatures taken at each interval's
  // middle).
  void sinter(const ColumnTemperature& temperature, std::span<const double> sample_times);

  const std::vector<ParticleColumnLayer>& layers() const { return st_.layers; }
  // Particle arrays (id order), their layer (1-based) and the necks.
  std::span<const double> x() const { return st_.x; }
  std::span<const double> y() const { return st_.y; }
  std::span<const double> z() const { return st_.z; }
  std::span<const double> radius() const { return st_.radius; }
  std::span<const std::int32_t> layer_of() const { return st_.layer; }
  std::span<const double> temperature() const { return st_.temperature; }
  std::span<const double> degraded() const { return st_.degraded; }
  std::span<const sintering::NeckContact> contacts() const { return st_.necks; }
  double platform_height() const { return st_.platform_z; }
  const ParticleColumnSettings& settings() const { return s_; }
  // Everything the column carries between layers (a checkpoint), and the column continued from one.
  const ColumnState& state() const { return st_; }
  void restore(ColumnState state);
  // Sphere volume in z0 <= z < z1 over the column's area.
  double solid_fraction_in_slab(double z0, double z1) const;

private:
  void measure_layer(ParticleColumnLayer& L, bool sintered) const;
  // Applies each sphere's degradation exposure (integral of k dt over the cycle) and refreshes the layers' loss.
  void degrade(const sintering::ThermalDegradation& law, std::span<const double> exposure, int layer);

  ParticleColumnSettings s_;
  std::shared_ptr<const sintering::NeckContactLaw> law_;
  std::shared_ptr<const sintering::ViscosityModel> viscosity_;
  sintering::SurfaceTension gamma_;
  ColumnState st_;
};

}  // namespace sinter::coupling
