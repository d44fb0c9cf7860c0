#include "sinter/granular/mesh_wall.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sinter::granular {
namespace {
constexpr double kInheritCosine = 0.70710678118654752;  // cos 45 degrees
}  // namespace

MeshWall::MeshWall(std::string name, TriangleMesh reference_mesh, PartKinematics kinematics, std::int32_t type,
                   double bin_size)
    : name_(std::move(name)), mesh_(std::make_shared<const TriangleMesh>(std::move(reference_mesh))),
      kin_(std::move(kinematics)), type_(type) {
  finder_ = std::make_unique<MeshContactFinder>(*mesh_, bin_size);
  // A turn by d theta moves a point by 2 rho sin(|d theta|/2), rho its distance from the axis *line*; the
  // distance from the axis point (which counts the part's height too) overstated the drift of a tall part
  // (the outer tube by 1.7x, the inner cylinder by 2.7x) and rebuilt its list that much more often.
  const Vec3& c = kin_.axis_point();
  const Vec3& a = kin_.axis();
  const double a_len = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  for (std::size_t v = 0; v < mesh_->vertex_count(); ++v) {
    const Vec3& x = mesh_->vertex(v);
    const double u[3] = {x[0] - c[0], x[1] - c[1], x[2] - c[2]};
    const double along = (u[0] * a[0] + u[1] * a[1] + u[2] * a[2]) / a_len;
    const double u2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    max_extent_ = std::max(max_extent_, std::sqrt(std::max(0.0, u2 - along * along)));
  }
}

void MeshWall::resize(std::size_t n) {
  feature_.assign(n * kSlots, -1);
  shear_.assign(n * kSlots * 3, 0.0);
  roll_.assign(n * kSlots * 3, 0.0);
  slot_normal_.assign(n * kSlots * 3, 0.0);
  touched_.assign(n * kSlots, 0);
  near_.clear();
  near_off_.assign(1, 0);
  near_tri_.clear();
}

void MeshWall::permute(const std::vector<std::int32_t>& order) {
  const std::size_t n = order.size();
  std::vector<std::int32_t> f(n * kSlots);
  std::vector<double> s(n * kSlots * 3), r(n * kSlots * 3), nn(n * kSlots * 3);
  for (std::size_t k = 0; k < n; ++k) {
    const auto o = static_cast<std::size_t>(order[k]);
    std::copy_n(&feature_[o * kSlots], kSlots, &f[k * kSlots]);
    std::copy_n(&shear_[o * kSlots * 3], kSlots * 3, &s[k * kSlots * 3]);
    std::copy_n(&roll_[o * kSlots * 3], kSlots * 3, &r[k * kSlots * 3]);
    std::copy_n(&slot_normal_[o * kSlots * 3], kSlots * 3, &nn[k * kSlots * 3]);
  }
  feature_.swap(f);
  shear_.swap(s);
  roll_.swap(r);
  slot_normal_.swap(nn);
  near_.clear();  // rebuilt with the neighbour list
  near_off_.assign(1, 0);
  near_tri_.clear();
}

void MeshWall::build_near(const double* x, const double* y, const double* z, const double* radius, std::size_t n,
                          double skin, double time) {
  begin_near(time);
  near_parts_.resize(1);
  build_near_part(x, y, z, radius, skin, 0, n, near_parts_[0]);
  finish_near(near_parts_);
}

void MeshWall::begin_near(double time) {
  build_time_ = time;
  build_pose_ = kin_.pose(time);
}

void MeshWall::build_near_part(const double* x, const double* y, const double* z, const double* radius, double skin,
                               std::size_t begin, std::size_t end, NearPart& part) {
  part.near.clear();
  part.tri.clear();
  part.count.clear();
  for (std::size_t i = begin; i < end; ++i) {
    const Vec3 c = kin_.to_reference({x[i], y[i], z[i]}, build_pose_);
    finder_->triangles_within(c, radius[i] + skin, part.scratch, part.query);
    if (!part.scratch.empty()) {
      part.near.push_back(static_cast<std::int32_t>(i));
      part.tri.insert(part.tri.end(), part.scratch.begin(), part.scratch.end());
      part.count.push_back(static_cast<std::int64_t>(part.scratch.size()));
    } else {
      std::fill_n(&feature_[i * kSlots], kSlots, -1);  // out of reach: any history ends
    }
  }
}

void MeshWall::finish_near(const std::vector<NearPart>& parts) {
  near_.clear();
  near_off_.assign(1, 0);
  near_tri_.clear();
  for (const NearPart& part : parts) {
    near_.insert(near_.end(), part.near.begin(), part.near.end());
    near_tri_.insert(near_tri_.end(), part.tri.begin(), part.tri.end());
    for (const std::int64_t c : part.count) near_off_.push_back(near_off_.back() + c);
  }
}

double MeshWall::drift_since_build(double time) const {
  const Pose now = kin_.pose(time);
  const double dx = now.offset[0] - build_pose_.offset[0], dy = now.offset[1] - build_pose_.offset[1],
               dz = now.offset[2] - build_pose_.offset[2];
  // A rotation by d theta moves a point at distance rho from the axis by 2 rho sin(|d theta|/2) <= rho |d theta|.
  return std::sqrt(dx * dx + dy * dy + dz * dz) + max_extent_ * std::abs(now.angle - build_pose_.angle);
}

double MeshWall::max_point_speed(double time) const {
  const Pose now = kin_.pose(time);
  return std::sqrt(now.velocity[0] * now.velocity[0] + now.velocity[1] * now.velocity[1] +
                   now.velocity[2] * now.velocity[2]) + max_extent_ * std::abs(now.omega);
}

long MeshWall::add_forces(const ParticleStore& p, const std::vector<double>& mass, const PairCoefficients* coeffs,
                          int ntypes, double time, double dt, double* fx, double* fy, double* fz, double* tx,
                          double* ty, double* tz, std::int32_t* ncontact, double& max_overlap) {
  add_forces_part(p, mass, coeffs, ntypes, time, dt, 0, p.size(), fx, fy, fz, tx, ty, tz, ncontact, serial_parts_[0]);
  return finish_parts(serial_parts_, max_overlap);
}

long MeshWall::finish_parts(std::vector<ForcePart>& parts, double& max_overlap) {
  load_.fill(0.0);
  axial_torque_ = 0.0;
  records_.clear();
  long count = 0;
  for (ForcePart& part : parts) {  // block order: deterministic
    for (std::size_t a = 0; a < 6; ++a) load_[a] += part.load[a];
    axial_torque_ += part.axial_torque;
    count += part.count;
    overflow_ += part.overflow;
    max_overlap = std::max(max_overlap, part.max_overlap);
    records_.insert(records_.end(), part.records.begin(), part.records.end());
  }
  return count;
}

void MeshWall::add_forces_part(const ParticleStore& p, const std::vector<double>& mass, const PairCoefficients* coeffs,
                               int ntypes, double time, double dt, std::size_t begin, std::size_t end, double* fx,
                               double* fy, double* fz, double* tx, double* ty, double* tz, std::int32_t* ncontact,
                               ForcePart& part) {
  part.load.fill(0.0);
  part.axial_torque = part.max_overlap = 0.0;
  part.count = part.overflow = 0;
  part.records.clear();
  std::vector<MeshContact>& found = part.contacts;
  std::vector<int>& slot_of = part.slot_of;
  const Pose pose = kin_.pose(time);
  const Vec3& axis = kin_.axis();
  const Vec3 axis_at{kin_.axis_point()[0] + pose.offset[0], kin_.axis_point()[1] + pose.offset[1],
                     kin_.axis_point()[2] + pose.offset[2]};
  // near_ is in particle order: this part's entries are a contiguous range.
  const auto first = static_cast<std::size_t>(
      std::lower_bound(near_.begin(), near_.end(), static_cast<std::int32_t>(begin)) - near_.begin());
  const auto last = static_cast<std::size_t>(
      std::lower_bound(near_.begin(), near_.end(), static_cast<std::int32_t>(end)) - near_.begin());
  for (std::size_t nk = first; nk < last; ++nk) {
    const std::int32_t ii = near_[nk];
    const auto i = static_cast<std::size_t>(ii);
    const double r = p.radius[i];
    const auto b = static_cast<std::size_t>(near_off_[nk]), e = static_cast<std::size_t>(near_off_[nk + 1]);
    finder_->find_among(kin_.to_reference({p.x[i], p.y[i], p.z[i]}, pose), r, near_tri_.data() + b, e - b, found,
                        part.raw);
    std::int32_t* feat = &feature_[i * kSlots];
    std::uint8_t* touched = &touched_[i * kSlots];
    std::fill_n(touched, kSlots, std::uint8_t{0});
    const PairCoefficients& co = coeffs[static_cast<std::size_t>((p.type[i] - 1) * ntypes + (type_ - 1))];
    // Pass 1: contacts continuing on the same feature keep their slot.
    slot_of.assign(found.size(), -1);
    for (std::size_t c = 0; c < found.size(); ++c)
      for (int q = 0; q < kSlots; ++q)
        if (feat[q] == found[c].feature) {
          slot_of[c] = q;
          touched[q] = 1;
          break;
        }
    // Pass 2: a new feature takes over the history of an ended contact with a similar normal (the sphere
    // moved across a triangle boundary), else a free slot with a fresh history.
    for (std::size_t c = 0; c < found.size(); ++c) {
      if (slot_of[c] >= 0) continue;
      const Vec3& nc = found[c].normal;
      int best = -1;
      double best_dot = kInheritCosine;
      for (int q = 0; q < kSlots; ++q) {
        if (feat[q] < 0 || touched[q]) continue;
        const double* nq = &slot_normal_[(i * kSlots + static_cast<std::size_t>(q)) * 3];
        const double d = nq[0] * nc[0] + nq[1] * nc[1] + nq[2] * nc[2];
        if (d > best_dot) { best_dot = d; best = q; }
      }
      if (best < 0)
        for (int q = 0; q < kSlots; ++q)
          if (feat[q] < 0 && !touched[q]) {
            best = q;
            std::fill_n(&shear_[(i * kSlots + static_cast<std::size_t>(q)) * 3], 3, 0.0);
            std::fill_n(&roll_[(i * kSlots + static_cast<std::size_t>(q)) * 3], 3, 0.0);
            break;
          }
      if (best >= 0) {
        feat[best] = found[c].feature;
        touched[best] = 1;
      }
      slot_of[c] = best;
    }
    for (std::size_t c = 0; c < found.size(); ++c) {
      const MeshContact& m = found[c];
      const int slot = slot_of[c];
      double scratch_shear[3] = {0, 0, 0}, scratch_roll[3] = {0, 0, 0};
      double* shear = scratch_shear;
      double* roll = scratch_roll;
      if (slot >= 0) {
        const std::size_t q = (i * kSlots + static_cast<std::size_t>(slot)) * 3;
        shear = &shear_[q];
        roll = &roll_[q];
        std::copy_n(m.normal.data(), 3, &slot_normal_[q]);
      } else {
        ++part.overflow;
      }
      const Vec3 n = kin_.rotate(m.normal, pose.cos_angle, pose.sin_angle);
      const Vec3 cp = kin_.to_world(m.point, pose);
      const Vec3 vw = kin_.velocity_at(cp, pose);
      ContactKinematics k{};
      for (std::size_t a = 0; a < 3; ++a) {
        k.en[a] = n[a];
        k.wj[a] = pose.omega * axis[a];
      }
      k.overlap = r - m.distance;
      k.r_eff = r;
      k.m_eff = mass[i];
      k.cr_i = m.distance;
      k.cr_j = 0.0;
      k.vrel[0] = p.vx[i] - vw[0];
      k.vrel[1] = p.vy[i] - vw[1];
      k.vrel[2] = p.vz[i] - vw[2];
      k.wi[0] = p.wx[i];
      k.wi[1] = p.wy[i];
      k.wi[2] = p.wz[i];
      k.contact_area = std::numbers::pi * (2.0 * r * k.overlap - k.overlap * k.overlap);
      const ContactResult res = evaluate_one(co, k, shear, roll, dt);
      fx[i] += res.force[0];
      fy[i] += res.force[1];
      fz[i] += res.force[2];
      tx[i] += res.torque_i[0];
      ty[i] += res.torque_i[1];
      tz[i] += res.torque_i[2];
      ++ncontact[i];
      ++part.count;
      part.max_overlap = std::max(part.max_overlap, k.overlap);
      const double fw[3] = {-res.force[0], -res.force[1], -res.force[2]};
      if (record_) part.records.push_back({ii, cp, {fw[0], fw[1], fw[2]}});
      const double cpw[3] = {cp[0], cp[1], cp[2]};
      double tw[3];
      cross(cpw, fw, tw);
      const double arm[3] = {cp[0] - axis_at[0], cp[1] - axis_at[1], cp[2] - axis_at[2]};
      double ta[3];
      cross(arm, fw, ta);
      for (std::size_t a = 0; a < 3; ++a) {
        part.load[a] += fw[a];
        part.load[3 + a] += tw[a] + res.torque_j[a];
        part.axial_torque += (ta[a] + res.torque_j[a]) * axis[a];
      }
    }
    for (int s = 0; s < kSlots; ++s)
      if (!touched[s]) feat[s] = -1;  // contact ended: its history goes
  }
}

}  // namespace sinter::granular
