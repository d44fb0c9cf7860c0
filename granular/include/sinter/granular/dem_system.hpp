#pragma once
// The DEM engine: spheres in structure-of-arrays storage, a cell list with a
// Verlet skin (rebuilt when a particle has moved half the skin), contact
// history kept contiguously beside the neighbour list and carried across
// rebuilds, velocity-Verlet time integration of translation and rotation.
#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sinter/granular/contact_law.hpp"
#include "sinter/granular/mesh_wall.hpp"
#include "sinter/granular/neighbour_list.hpp"
#include "sinter/granular/particle_store.hpp"
#include "sinter/granular/periodic_box.hpp"
#include "sinter/granular/walls.hpp"

namespace sinter::granular {

class ThreadTeam;  // thread_team.hpp

struct MaterialType {
  double density = 1050.0;         // kg/m^3
  double youngs_modulus = 5e6;     // Pa (material form)
  double poisson = 0.3;
  // Particles of a kinematic type are parts of one rigid body moved by a program (a printed part bound to the
  // platform): they neither feel forces nor gravity and keep the velocity they are given (set_type_velocity).
  // Against a free sphere they act as a wall does: the pair's effective mass is the free sphere's.
  bool kinematic = false;
};

// A numerical blow-up: non-finite values, excessive overlap or an energy jump.
class DemBlowUp : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

struct GravityChange {
  double time;     // s: from this time on
  double g[3];     // m/s^2
};

struct StabilityReport {
  double hertz_time = 0.0;       // s, contact duration at the largest expected impact speed
  double rayleigh_time = 0.0;    // s, 0 if not defined (stiffness forms)
  double damping_limit = 0.0;    // s, 2 m*/(z c) at the expected maximum overlap, z = 6 contacts per sphere
  double oscillation_limit = 0.0;// s, 2/omega of the linearised contact at that overlap
  // The tangential spring and dashpot act on the contact point's sliding velocity, which the spheres'
  // rotation makes respond to a force with 2/7 of m* (solid spheres): inf when the pair is frictionless.
  double tangential_damping_limit = 0.0;      // s, 2 m_t/(z c_t) at that overlap
  double tangential_oscillation_limit = 0.0;  // s, 2/omega_t
  double safe_dt = 0.0;          // s
  std::string limiting;          // name of the term that sets safe_dt
};

// Everything that evolves in a DemSystem: a checkpoint. Restoring it into a
// system built from the same scene continues the run bit for bit.
struct DemState {
  ParticleStore particles;
  double time = 0.0;
  long steps = 0, builds = 0;
  double gravity[3] = {0, 0, 0};
  std::vector<double> gravity_schedule;  // time, gx, gy, gz per pending change
  std::vector<double> forces;            // fx, fy, fz, tx, ty, tz per particle (interleaved)
  std::vector<std::int32_t> contacts_per_particle;
  std::vector<std::int64_t> nbr_offset;
  std::vector<std::int32_t> nbr;
  std::vector<double> shear, roll, wall_shear, wall_roll;
  std::vector<double> build_positions;   // x0, y0, z0 interleaved
  std::vector<double> plane_points;      // 3 per plane (planes move)
  std::vector<double> plane_points_build;// 3 per plane, at the last neighbour build
  double last_ke = -1.0, peak_overlap = 0.0, max_overlap = 0.0;
  long contacts = 0;
  // Mesh walls, concatenated in wall order: kSlots features, 3 kSlots shear and roll per particle.
  std::vector<std::int32_t> mesh_features;
  std::vector<double> mesh_shear, mesh_roll, mesh_normals;
  std::vector<double> mesh_build_times;  // one per mesh wall
  long mesh_builds = 0;                   // rebuilds of one mesh's list alone
};

struct DemSettings {
  double dt = 1e-6;
  double skin = 0.0;                   // m; 0 = 0.1 * largest diameter
  double max_overlap_fraction = 0.2;   // blow-up if overlap / radius exceeds it
  double kinetic_jump_factor = 1e6;    // blow-up if KE grows by this factor within one check
  // Blow-up if a sphere moves faster than this many times the fastest speed the scene accounts for
  // (max_impact_speed, the walls' fastest points, the largest gravity times the time since t = 0, the
  // fastest given initial speed); 0 = off. A runaway dashpot or spring gains speed long before it overlaps.
  double runaway_speed_factor = 10.0;
  int check_interval = 100;            // steps between blow-up checks in step(); 0 = none there
  double max_impact_speed = 1.0;       // m/s, for the stability analysis
  // Threads of the step; the result depends only on this count, and is the
  // same for every count from 2 to 8 (the blocks of the split do not change).
  int threads = 1;
  // Reorder the particle storage along a Morton (Z-order) curve over the cell
  // grid at the first neighbour build and then every reorder_interval builds,
  // so that spatial neighbours are neighbours in memory; 0 = never. Outputs
  // (particles(), forces, snapshots, CSV) stay in id order.
  int reorder_interval = 10;
  // A moving mesh wall that has drifted by half the skin rebuilds its own particle list alone, from the
  // positions of the last neighbour build (the particle lists stay valid: the particles have not moved
  // that far); false: it forces a full neighbour build, as before. The forces are the same either way.
  bool mesh_lists_alone = true;
  // Before this time (s) every pair slides and rolls without friction, from then on with its own: a dense
  // fill, since frictionless spheres settle to random close packing and frictional ones stay looser (the
  // paper's "sequential generation of RCP"). 0 = the pairs' own friction throughout.
  double frictionless_until = 0.0;
  PeriodicBox periodic;  // none by default
};

class DemSystem {
public:
  // types[t-1] describes material type t; pair(t1, t2) parameters via set_pair.
  DemSystem(ParticleStore particles, std::vector<MaterialType> types, DemSettings settings);
  ~DemSystem();
  DemSystem(DemSystem&&) noexcept;
  DemSystem& operator=(DemSystem&&) noexcept;

  void set_pair(std::int32_t t1, std::int32_t t2, const PairParameters& p);
  void add_plane(const PlaneWall& w);
  void add_cylinder(const CylinderWall& w);
  // A moving triangle-mesh part; returns its index among the mesh walls.
  std::size_t add_mesh(MeshWall w);
  std::size_t mesh_count() const { return meshes_.size(); }
  MeshWall& mesh(std::size_t w) { return meshes_.at(w); }
  const MeshWall& mesh(std::size_t w) const { return meshes_.at(w); }
  void set_gravity(double gx, double gy, double gz);
  // The velocity of every particle of a kinematic type (MaterialType::kinematic), zero spin.
  void set_type_velocity(std::int32_t type, double vx, double vy, double vz);
  void schedule_gravity(const GravityChange& c);  // applied when time reaches c.time

  // Critical time step analysis of the current parameters; check_time_step()
  // throws std::invalid_argument naming the limiting term and a safe dt.
  StabilityReport stability() const;
  void check_time_step() const;
  // Why the current state fails the blow-up checks (a non-finite position or velocity, an overlap above
  // max_overlap_fraction since the last check, a runaway speed, a kinetic energy kinetic_jump_factor times
  // that of the last check in step()), or "" if it passes; reads the state only.
  std::string health_problem() const;
  // Throws DemBlowUp(health_problem()) unless it is empty: call it before keeping or writing a state, which
  // may be up to check_interval - 1 steps past the last check made by step().
  void require_healthy() const;

  void step();
  // steps x step(), faster: each step's closing half kick is fused into the
  // next step's drift (bitwise the same result).
  void run(long steps);
  DemState state() const;
  // Record the normal force of every particle-particle contact during the
  // next steps (off by default: it costs a store per neighbour slot).
  void record_contact_forces(bool on) { record_fn_ = on; }
  // Normal forces (N, cohesion included) of the touching pairs at the last recorded step.
  std::vector<double> contact_normal_forces() const;
  // Throws std::invalid_argument if the state does not fit this system (particle or wall counts).
  void restore(const DemState& s);

  // The particles in id order (the order given to the constructor), whatever
  // the storage order; a cached copy after a reorder, refreshed when the state
  // has changed. Do not keep the reference across step().
  const ParticleStore& particles() const;
  // The storage order (what the force loop walks): ids of the stored particles.
  const std::vector<std::int32_t>& storage_ids() const { return p_.id; }
  long reorders() const { return reorders_; }
  double time() const { return time_; }
  long steps_done() const { return steps_; }
  double dt() const { return settings_.dt; }
  const PeriodicBox& periodic() const { return settings_.periodic; }
  double translational_energy() const;
  double rotational_energy() const;
  double potential_energy() const;  // gravitational, relative to z = 0
  // Elastic energy stored in the normal springs, sum of 2/5 K d^2.5 over contacts
  // (exact for the Hertz forms; the tangential spring is not included).
  double elastic_energy() const;
  long contact_count() const { return contacts_; }
  double max_overlap() const { return max_overlap_; }
  // Forces and contact counts per particle, in id order (cached like particles()).
  const std::vector<double>& force_x() const { return id_ordered(fx_, view_fx_, view_fx_version_); }
  const std::vector<double>& force_y() const { return id_ordered(fy_, view_fy_, view_fy_version_); }
  const std::vector<double>& force_z() const { return id_ordered(fz_, view_fz_, view_fz_version_); }
  const std::vector<std::int32_t>& contacts_per_particle() const { return id_ordered(ncontact_, view_nc_, view_nc_version_); }
  // Force and torque (about the origin) exerted by the particles on a wall.
  std::array<double, 6> plane_load(std::size_t w) const { return plane_load_.at(w); }
  std::array<double, 6> cylinder_load(std::size_t w) const { return cylinder_load_.at(w); }
  PlaneWall& plane(std::size_t w) { return planes_.at(w); }
  CylinderWall& cylinder(std::size_t w) { return cylinders_.at(w); }
  long neighbour_builds() const { return builds_; }
  long mesh_list_builds() const { return mesh_builds_; }  // a mesh's list rebuilt alone (mesh_lists_alone)
  double mass(std::size_t id) const { return mass_[static_cast<std::size_t>(index_of_id_[id])]; }

private:
  void compute_forces();
  void step(bool defer_kick);
  bool has_kinematic_ = false;  // a kinematic particle exists: the integrator leaves those alone
  std::vector<std::uint8_t> kinematic_;  // per particle (storage order): of a kinematic type
  bool kick_deferred_ = false;  // within run() only: the last step's closing half kick is still to do
  bool ghosts_deferred_ = false;  // and, with threads and no mesh walls, its ghosts
  void build_neighbours();
  void check_health();
  std::string diagnose(double& kinetic_energy) const;  // health_problem(), also giving the kinetic energy
  // The fastest speed the scene accounts for now (runaway_speed_factor), with its parts named.
  struct ReferenceSpeed { double total = 0.0, walls = 0.0, free_fall = 0.0; };
  ReferenceSpeed reference_speed() const;
  // Sorts the storage along the Morton curve of the cell grid of a build
  // (origin lo, cell size h, dims cells), carrying every per-particle array and
  // the contact history; ties keep the current order, so it is deterministic.
  void reorder(const CellGrid& g);
  void derive_per_particle();  // masses, inertias, their inverses, index_of_id_
  void setup_threads();        // row split, ghost slots, wall split; after a build or a restore
  void derive_live();          // live_ from the history (after a build or a restore)
  void derive_images();        // image_ from the build positions (after a build or a restore)
  void wrap_positions();       // every centre into the periodic box (at a build)
  void check_periodic_box() const;  // the box against the particles and the skin; throws std::invalid_argument
  const PairCoefficients& coeff(std::int32_t ti, std::int32_t tj) const {
    return coeffs_[static_cast<std::size_t>((ti - 1) * ntypes_ + (tj - 1))];
  }
  template <class T>
  const std::vector<T>& id_ordered(const std::vector<T>& stored, std::vector<T>& view, long& version) const {
    if (version != version_) {
      const std::size_t n = p_.size();
      view.resize(n);
      for (std::size_t k = 0; k < n; ++k) view[static_cast<std::size_t>(p_.id[k])] = stored[k];
      version = version_;
    }
    return view;
  }

  ParticleStore p_;
  std::vector<MaterialType> types_;
  int ntypes_;
  DemSettings settings_;
  std::vector<PairCoefficients> coeffs_;  // in effect now: params_'s, without friction before frictionless_until
  bool friction_off_ = false;             // time_ < settings_.frictionless_until
  PairCoefficients coefficients_now(const PairParameters& q) const;
  void apply_friction_schedule();         // switches coeffs_ when time_ crosses frictionless_until
  std::vector<PairParameters> params_;
  std::vector<bool> pair_set_;
  std::vector<double> mass_, inertia_, inv_mass_, inv_inertia_;
  // Per stored particle; with threads > 1 followed by the ghost slots (below).
  std::vector<double> fx_, fy_, fz_, tx_, ty_, tz_;
  std::vector<std::int32_t> ncontact_;
  double g_[3] = {0, 0, 0};
  std::vector<GravityChange> gravity_schedule_;
  double initial_speed_ = 0.0;  // fastest given speed at construction (a resume rebuilds the same system)
  double g_peak_ = 0.0;         // largest |g| set or scheduled (set up the same way on a resume)

  NeighbourList nl_;  // the half Verlet list, its contact history and the build positions
  std::vector<std::vector<std::int32_t>> ghost_scratch_;  // per block: its foreign partners (setup_threads)
  // Runs f(0) .. f(parts - 1): on the team with threads, else in order. For the
  // loops of a rebuild over particle ranges, whose results are put together in
  // range order, so that they are those of the serial loop.
  template <class F>
  void run_parts(F& f, std::size_t parts);
  std::size_t build_part_count() const;
  PartRunner part_runner();  // run_parts for the neighbour list's loops

  // Threads: the rows are cut into blocks [row_split_[b], row_split_[b+1]), the
  // tasks of every parallel phase. Block b owns its particles and writes their
  // forces directly; a partner j of another block is written to a ghost slot
  // n + g of the force arrays instead (nbr_write_), and the ghosts are added to
  // their particles after the loop by the partner's block in a fixed order:
  // bitwise the same result for the same thread count, whichever thread ran
  // which block, and no per-step zeroing or reduction of whole arrays.
  std::vector<std::size_t> row_split_;      // blocks of rows (1 with 1 thread, else max(32, 4 threads))
  std::size_t split_threads_ = 0;           // the thread count row_split_ was made for
  std::vector<std::int32_t> owner_;         // per stored particle: the block that owns it
  std::vector<std::int32_t> nbr_write_;     // per slot: where the partner's reaction goes
  std::vector<std::size_t> ghost_split_;    // block b's ghosts: [ghost_split_[b], ghost_split_[b+1])
  std::vector<std::int32_t> ghost_target_;  // per ghost: the stored particle it adds to
  std::vector<std::size_t> ghost_in_offset_;  // block b adds ghosts ghost_in_[ghost_in_offset_[b] ..)
  std::vector<std::int32_t> ghost_in_;        // ghost indices grouped by target block, in ghost order
  std::vector<std::int32_t> touch_slot_, touch_row_;  // compacted touching slots, in each thread's slot range
  struct alignas(64) ThreadTally {
    long contacts = 0;
    double overlap = 0.0;
    std::vector<std::array<double, 6>> loads;  // per wall
  };
  std::vector<ThreadTally> tally_;
  // Pairs and walls of block bl's own particles; zero_own: zero their forces first
  // (false in step(), where the drift has zeroed them).
  void thread_forces(std::size_t bl, bool zero_own);
  template <bool kPeriodic>
  void thread_forces_impl(std::size_t bl, bool zero_own);
  void add_ghosts(std::size_t bl);    // the ghosts of block bl's particles, after all thread_forces
  void finish_forces();               // contact count, overlap and wall loads, in block order
  void kick(std::size_t begin, std::size_t end, const double g[3]);
  bool kick_drift(std::size_t begin, std::size_t end, const double g[3]);
  bool advance_walls_and_time();
  std::vector<char> moved_;           // per block, within a step
  // The worker threads of a multi-threaded step (persistent, created at the
  // first such step). Each parallel phase of a step is one task per block,
  // run by whichever team threads are free (the caller too); waits spin
  // briefly and then sleep (thread_team.hpp).
  std::unique_ptr<ThreadTeam> team_;
  ThreadTeam& team();

  std::vector<PlaneWall> planes_;
  std::vector<CylinderWall> cylinders_;
  std::vector<double> wall_shear_, wall_roll_;  // 3 per entry of the wall list (wall_i_, wall_w_)
  // The (particle, wall) pairs within radius + skin at the last build, sorted by
  // particle: only they can touch before the next build (the Verlet argument).
  std::vector<std::int32_t> wall_i_, wall_w_;
  std::vector<std::size_t> wall_split_;          // per block, into wall_i_
  std::vector<double> plane_points0_;           // plane points at the last build (moving planes)
  // Distance of a centre (x, y, z) from wall w, with plane w's point taken from plane_points.
  double wall_distance(std::size_t w, double x, double y, double z, const std::vector<double>& plane_points) const;
  void build_wall_lists();  // from x0_ and plane_points0_
  std::vector<std::array<double, 6>> plane_load_, cylinder_load_;
  std::vector<MeshWall> meshes_;
  void mesh_forces();
  // The near lists of the meshes (all, or those flagged in due) from the build positions x0_ at their
  // current pose.
  void build_mesh_near(const std::vector<char>* due = nullptr);
  std::vector<char> mesh_due_;  // per mesh: drifted by half the skin this step
  long mesh_builds_ = 0;
  std::vector<std::vector<MeshWall::NearPart>> near_parts_;  // per mesh, per particle range (threads)
  std::vector<std::vector<MeshWall::ForcePart>> mesh_parts_;  // per mesh, per block (threads)
  long mesh_contacts_ = 0;
  double mesh_overlap_ = 0.0;

  double skin_ = 0.0;
  double time_ = 0.0;
  long steps_ = 0, builds_ = 0, contacts_ = 0;
  double max_overlap_ = 0.0;
  double peak_overlap_ = 0.0;  // largest overlap since the last health check
  double last_ke_ = -1.0;
  bool record_fn_ = false;
  std::vector<double> slot_fn_;  // per neighbour slot, when recording

  // Id order of the outputs.
  std::vector<std::int32_t> index_of_id_;  // storage index of each id
  bool identity_ = true;                   // storage order == id order
  long version_ = 0;                       // bumped whenever the state changes
  long reorders_ = 0;
  mutable ParticleStore view_;
  mutable long view_version_ = -1;
  mutable std::vector<double> view_fx_, view_fy_, view_fz_;
  mutable std::vector<std::int32_t> view_nc_;
  mutable long view_fx_version_ = -1, view_fy_version_ = -1, view_fz_version_ = -1, view_nc_version_ = -1;
};

}  // namespace sinter::granular
