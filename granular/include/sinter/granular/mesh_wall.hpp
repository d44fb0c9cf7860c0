#pragma once
// A moving triangle-mesh wall part (issue 4): its mesh in a reference frame,
// its prescribed rigid motion, and the contacts of particles with it. Each
// particle keeps up to kSlots mesh contacts, keyed by the mesh feature (face,
// edge, vertex) it touches, with the same tangential and rolling history as a
// particle pair; the contact law is the pair's (contact_law.hpp). Particles
// are searched only near the mesh: a Verlet list built with the mesh's pose at
// the build, valid while neither the particles nor the mesh have moved more
// than half the skin. When a contact moves from one feature to a neighbouring
// one (a sphere sliding across the triangles of a flat or gently curved
// surface), the new contact inherits the ended contact's history if their
// normals are within 45 degrees, so the tangential spring is not reset at
// every triangle boundary.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "sinter/granular/contact_law.hpp"
#include "sinter/granular/mesh_contact.hpp"
#include "sinter/granular/particle_store.hpp"
#include "sinter/granular/wall_motion.hpp"

namespace sinter::granular {

class MeshWall {
public:
  static constexpr int kSlots = 6;

  MeshWall(std::string name, TriangleMesh reference_mesh, PartKinematics kinematics, std::int32_t type,
           double bin_size);

  const std::string& name() const { return name_; }
  std::int32_t type() const { return type_; }
  const TriangleMesh& mesh() const { return *mesh_; }
  PartKinematics& kinematics() { return kin_; }
  const PartKinematics& kinematics() const { return kin_; }

  void resize(std::size_t particles);
  // Reorder per-particle state: new index k holds old particle order[k].
  void permute(const std::vector<std::int32_t>& order);
  // The particles within reach of the mesh at its pose at `time`: radius + skin from the positions
  // x, y, z (the particles' positions at their last neighbour build, whose drift the engine bounds by
  // skin/2; the mesh's own drift since this build is bounded by skin/2 too, so the list holds every
  // contact until either has moved that far).
  void build_near(const double* x, const double* y, const double* z, const double* radius, std::size_t n,
                  double skin, double time);
  void build_near(const ParticleStore& p, double skin, double time) {
    build_near(p.x.data(), p.y.data(), p.z.data(), p.radius.data(), p.size(), skin, time);
  }
  // The same split over particle ranges for threads: begin_near(time), then
  // build_near_part on disjoint ranges [begin, end) with a NearPart each (any
  // thread), then finish_near(parts) in range order: the same list as build_near.
  struct NearPart {
    std::vector<std::int32_t> near, tri, scratch;
    MeshQueryScratch query;
    std::vector<std::int64_t> count;  // triangles per near particle
  };
  void begin_near(double time);
  void build_near_part(const double* x, const double* y, const double* z, const double* radius, double skin,
                       std::size_t begin, std::size_t end, NearPart& part);
  void finish_near(const std::vector<NearPart>& parts);
  // Upper bound of how far any point of the mesh has moved since the last build.
  double drift_since_build(double time) const;
  // Upper bound of the speed of any point of the mesh at `time`.
  double max_point_speed(double time) const;

  struct ContactRecord { std::int32_t particle; Vec3 point; Vec3 force_on_wall; };
  // Adds the mesh's contact forces on the particles at `time`; coeffs is the pair table
  // (ntypes x ntypes, type ids from 1). Returns the number of contacts; raises max_overlap.
  long add_forces(const ParticleStore& p, const std::vector<double>& mass, const PairCoefficients* coeffs,
                  int ntypes, double time, double dt, double* fx, double* fy, double* fz, double* tx, double* ty,
                  double* tz, std::int32_t* ncontact, double& max_overlap);

  // The same split over particle blocks for threads. Each block task calls add_forces_part on
  // its own particles [begin, end) with its own ForcePart (they touch disjoint particles and
  // history), then finish_parts(parts) sums the load in block order. The particles' forces are
  // bitwise those of add_forces; the load differs from it by round-off.
  struct ForcePart {
    std::array<double, 6> load{};
    double axial_torque = 0.0, max_overlap = 0.0;
    long count = 0, overflow = 0;
    std::vector<MeshContact> contacts, raw;  // scratch
    std::vector<int> slot_of;                 // scratch
    std::vector<ContactRecord> records;
  };
  void add_forces_part(const ParticleStore& p, const std::vector<double>& mass, const PairCoefficients* coeffs,
                       int ntypes, double time, double dt, std::size_t begin, std::size_t end, double* fx, double* fy,
                       double* fz, double* tx, double* ty, double* tz, std::int32_t* ncontact, ForcePart& part);
  // Sums the parts into load(), axial_torque() and the overflow count; returns the contacts, raises max_overlap.
  long finish_parts(std::vector<ForcePart>& parts, double& max_overlap);

  // Force exerted by the particles on the part, torque about the origin, at the last add_forces.
  const std::array<double, 6>& load() const { return load_; }
  // Torque about the part's own axis (through its current position), N m.
  double axial_torque() const { return axial_torque_; }
  long overflowed_contacts() const { return overflow_; }  // contacts beyond kSlots (history not kept)
  // Keep every contact of the next add_forces calls (off by default): for diagnostics and tests.
  void record_contacts(bool on) { record_ = on; }
  const std::vector<ContactRecord>& recorded_contacts() const { return records_; }

  // Checkpoint state.
  std::vector<std::int32_t>& slot_features() { return feature_; }
  std::vector<double>& slot_shear() { return shear_; }
  std::vector<double>& slot_roll() { return roll_; }
  std::vector<double>& slot_normals() { return slot_normal_; }
  const std::vector<double>& slot_normals() const { return slot_normal_; }
  const std::vector<std::int32_t>& slot_features() const { return feature_; }
  const std::vector<double>& slot_shear() const { return shear_; }
  const std::vector<double>& slot_roll() const { return roll_; }
  double build_time() const { return build_time_; }

private:
  std::string name_;
  std::shared_ptr<const TriangleMesh> mesh_;  // on the heap: the finder refers to it, and walls move
  double build_time_ = 0.0;
  PartKinematics kin_;
  std::unique_ptr<MeshContactFinder> finder_;
  std::int32_t type_;
  double max_extent_ = 0.0;  // largest distance of a mesh vertex from the axis line (reference frame)
  std::vector<std::int32_t> near_;
  // For each near particle, the triangles within its radius + skin at the build (CSR): only they can
  // touch it before the next build, so the force pass tests them alone, without the bins.
  std::vector<std::int64_t> near_off_;
  std::vector<std::int32_t> near_tri_;
  std::vector<NearPart> near_parts_;  // build_near's one part (reused)
  Pose build_pose_{};
  std::vector<std::int32_t> feature_;  // kSlots per particle, -1 = free
  std::vector<double> shear_, roll_;   // 3 per slot
  std::vector<double> slot_normal_;    // 3 per slot: the contact normal at the last step (reference frame)
  std::vector<std::uint8_t> touched_;  // kSlots per particle, scratch
  std::vector<ForcePart> serial_parts_ = std::vector<ForcePart>(1);  // add_forces' one part: scratch and sums
  std::array<double, 6> load_{};
  double axial_torque_ = 0.0;
  long overflow_ = 0;
  bool record_ = false;
  std::vector<ContactRecord> records_;
};

}  // namespace sinter::granular
