#include "sinter/granular/mesh_wall.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sinter::granular {

MeshWall::MeshWall(std::string name, TriangleMesh reference_mesh, PartKinematics kinematics, std::int32_t type,
                   double bin_size)
    : name_(std::move(name)), mesh_(std::move(reference_mesh)), kin_(std::move(kinematics)), type_(type) {
  finder_ = std::make_unique<MeshContactFinder>(mesh_, bin_size);
  const Vec3& c = kin_.axis_point();
  for (std::size_t v = 0; v < mesh_.vertex_count(); ++v) {
    const Vec3& x = mesh_.vertex(v);
    max_extent_ = std::max(max_extent_, std::hypot(x[0] - c[0], x[1] - c[1], x[2] - c[2]));
  }
}

void MeshWall::resize(std::size_t n) {
  feature_.assign(n * kSlots, -1);
  shear_.assign(n * kSlots * 3, 0.0);
  roll_.assign(n * kSlots * 3, 0.0);
  touched_.assign(n * kSlots, 0);
  near_.clear();
}

void MeshWall::permute(const std::vector<std::int32_t>& order) {
  const std::size_t n = order.size();
  std::vector<std::int32_t> f(n * kSlots);
  std::vector<double> s(n * kSlots * 3), r(n * kSlots * 3);
  for (std::size_t k = 0; k < n; ++k) {
    const auto o = static_cast<std::size_t>(order[k]);
    std::copy_n(&feature_[o * kSlots], kSlots, &f[k * kSlots]);
    std::copy_n(&shear_[o * kSlots * 3], kSlots * 3, &s[k * kSlots * 3]);
    std::copy_n(&roll_[o * kSlots * 3], kSlots * 3, &r[k * kSlots * 3]);
  }
  feature_.swap(f);
  shear_.swap(s);
  roll_.swap(r);
  near_.clear();  // rebuilt with the neighbour list
}

void MeshWall::build_near(const ParticleStore& p, double skin, double time) {
  build_pose_ = kin_.pose(time);
  near_.clear();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 c = kin_.to_reference({p.x[i], p.y[i], p.z[i]}, build_pose_);
    finder_->find(c, p.radius[i] + skin, contacts_);
    if (!contacts_.empty()) near_.push_back(static_cast<std::int32_t>(i));
    else std::fill_n(&feature_[i * kSlots], kSlots, -1);  // out of reach: any history ends
  }
}

double MeshWall::drift_since_build(double time) const {
  const Pose now = kin_.pose(time);
  const double dx = now.offset[0] - build_pose_.offset[0], dy = now.offset[1] - build_pose_.offset[1],
               dz = now.offset[2] - build_pose_.offset[2];
  // A rotation by d theta moves a point at distance rho from the axis by 2 rho sin(|d theta|/2) <= rho |d theta|.
  return std::sqrt(dx * dx + dy * dy + dz * dz) + max_extent_ * std::abs(now.angle - build_pose_.angle);
}

long MeshWall::add_forces(const ParticleStore& p, const std::vector<double>& mass, const PairCoefficients* coeffs,
                          int ntypes, double time, double dt, double* fx, double* fy, double* fz, double* tx,
                          double* ty, double* tz, std::int32_t* ncontact, double& max_overlap) {
  load_.fill(0.0);
  axial_torque_ = 0.0;
  const Pose pose = kin_.pose(time);
  const Vec3& axis = kin_.axis();
  const Vec3 axis_at{kin_.axis_point()[0] + pose.offset[0], kin_.axis_point()[1] + pose.offset[1],
                     kin_.axis_point()[2] + pose.offset[2]};
  long count = 0;
  for (const std::int32_t ii : near_) {
    const auto i = static_cast<std::size_t>(ii);
    const double r = p.radius[i];
    finder_->find(kin_.to_reference({p.x[i], p.y[i], p.z[i]}, pose), r, contacts_);
    std::int32_t* feat = &feature_[i * kSlots];
    std::uint8_t* touched = &touched_[i * kSlots];
    std::fill_n(touched, kSlots, std::uint8_t{0});
    const PairCoefficients& co = coeffs[static_cast<std::size_t>((p.type[i] - 1) * ntypes + (type_ - 1))];
    for (const MeshContact& m : contacts_) {
      int slot = -1;
      for (int s = 0; s < kSlots; ++s)
        if (feat[s] == m.feature) { slot = s; break; }
      if (slot < 0)
        for (int s = 0; s < kSlots; ++s)
          if (feat[s] < 0 && !touched[s]) {
            slot = s;
            feat[s] = m.feature;
            std::fill_n(&shear_[(i * kSlots + static_cast<std::size_t>(s)) * 3], 3, 0.0);
            std::fill_n(&roll_[(i * kSlots + static_cast<std::size_t>(s)) * 3], 3, 0.0);
            break;
          }
      double scratch_shear[3] = {0, 0, 0}, scratch_roll[3] = {0, 0, 0};
      double* shear = scratch_shear;
      double* roll = scratch_roll;
      if (slot >= 0) {
        touched[slot] = 1;
        shear = &shear_[(i * kSlots + static_cast<std::size_t>(slot)) * 3];
        roll = &roll_[(i * kSlots + static_cast<std::size_t>(slot)) * 3];
      } else {
        ++overflow_;
      }
      const Vec3 n = kin_.rotate(m.normal, pose.angle);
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
      const ContactResult res = evaluate(co, k, {shear, roll}, dt);
      fx[i] += res.force[0];
      fy[i] += res.force[1];
      fz[i] += res.force[2];
      tx[i] += res.torque_i[0];
      ty[i] += res.torque_i[1];
      tz[i] += res.torque_i[2];
      ++ncontact[i];
      ++count;
      max_overlap = std::max(max_overlap, k.overlap);
      const double fw[3] = {-res.force[0], -res.force[1], -res.force[2]};
      const double c[3] = {cp[0], cp[1], cp[2]};
      double tw[3];
      cross(c, fw, tw);
      const double arm[3] = {cp[0] - axis_at[0], cp[1] - axis_at[1], cp[2] - axis_at[2]};
      double ta[3];
      cross(arm, fw, ta);
      for (std::size_t a = 0; a < 3; ++a) {
        load_[a] += fw[a];
        load_[3 + a] += tw[a] + res.torque_j[a];
        axial_torque_ += (ta[a] + res.torque_j[a]) * axis[a];
      }
    }
    for (int s = 0; s < kSlots; ++s)
      if (!touched[s]) feat[s] = -1;  // contact ended: its history goes
  }
  return count;
}

}  // namespace sinter::granular
