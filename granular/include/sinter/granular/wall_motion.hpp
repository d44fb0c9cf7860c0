#pragma once
// Prescribed rigid motion of a wall part (issue 4): a superposition of moves,
// each active over its own [start, end) window. Rotations are about the
// part's own axis (the printer's parts all turn about the container axis), so
// their angles add; translations add.
//   translation:          offset += v (t - t0)
//   rotation:             angle  += 2 pi (t - t0) / period        (signed period)
//   oscillating rotation: angle  += A sin(2 pi f (t - t0))
//   shaking:              offset += A e sin(2 pi f (t - t0))
// with t clamped to the window, so a finished move keeps its displacement.
// A translation or rotation may ramp its speed linearly from 0 over ramp_up
// and back to 0 over ramp_down before its planned end (a motor's trapezoidal
// profile); (t - t0) above is then replaced by the integral of the speed
// factor, so position and speed stay continuous. A move stopped early by a
// condition stops where it is, its ramp-down unused.
#include <limits>
#include <vector>

#include "sinter/granular/triangle_mesh.hpp"

namespace sinter::granular {

enum class MotionKind { Translation, Rotation, OscillatingRotation, Shaking };

struct Motion {
  MotionKind kind = MotionKind::Translation;
  Vec3 velocity{0, 0, 0};   // m/s (translation)
  double period = 0.0;      // s (rotation; negative turns clockwise about the axis)
  double amplitude = 0.0;   // rad (oscillating rotation) or m (shaking)
  double frequency = 0.0;   // Hz (oscillating rotation, shaking)
  Vec3 direction{1, 0, 0};  // unit (shaking)
  double start = 0.0, end = std::numeric_limits<double>::infinity();  // s
  double ramp_up = 0.0, ramp_down = 0.0;  // s (translation, rotation)
  // When the ramp-down reaches zero speed; the schedule sets it to the planned end, which a
  // conditional stop does not move (end does). Infinite: no ramp-down.
  double planned_end = std::numeric_limits<double>::infinity();
};

// The trapezoidal profile of a ramped move, s seconds after its start: the elapsed time at full
// speed that gives the same displacement, and the speed as a fraction of full.
struct RampProgress {
  double elapsed = 0.0;  // s
  double speed = 1.0;    // 1
};
RampProgress ramp_progress(const Motion& m, double s);

struct Pose {
  Vec3 offset{0, 0, 0};  // m
  double angle = 0.0;    // rad about the axis
  Vec3 velocity{0, 0, 0};
  double omega = 0.0;    // rad/s
  double cos_angle = 1.0, sin_angle = 0.0;  // of angle, computed once by pose(): the contact pass maps every contact with them
};

class PartKinematics {
public:
  PartKinematics() = default;
  PartKinematics(Vec3 axis_point, Vec3 axis);
  void add(const Motion& m);  // throws std::invalid_argument on an inconsistent move
  std::vector<Motion>& motions() { return motions_; }
  const std::vector<Motion>& motions() const { return motions_; }

  Pose pose(double t) const;
  // Reference-frame point -> world at pose, and back.
  Vec3 to_world(const Vec3& ref, const Pose& p) const;
  Vec3 to_reference(const Vec3& world, const Pose& p) const;
  // Rotate a direction by the pose's angle (reference -> world), and back.
  Vec3 rotate(const Vec3& d, double angle) const;
  Vec3 rotate(const Vec3& d, double cos_angle, double sin_angle) const;
  // Velocity of the part's material point at world position x.
  Vec3 velocity_at(const Vec3& x, const Pose& p) const;
  const Vec3& axis() const { return axis_; }
  const Vec3& axis_point() const { return point_; }

private:
  Vec3 point_{0, 0, 0}, axis_{0, 0, 1};
  std::vector<Motion> motions_;
};

// The per-contact transforms are inline: the mesh force pass calls them for every near particle each step.
// cos and sin are even and odd exactly (glibc), so rotating by -angle with (c, -s) gives the bits of rotate(d, -angle).
inline Vec3 PartKinematics::rotate(const Vec3& d, double c, double s) const {
  const Vec3 kd = {axis_[1] * d[2] - axis_[2] * d[1], axis_[2] * d[0] - axis_[0] * d[2], axis_[0] * d[1] - axis_[1] * d[0]};
  const double k = (axis_[0] * d[0] + axis_[1] * d[1] + axis_[2] * d[2]) * (1.0 - c);
  return {d[0] * c + kd[0] * s + axis_[0] * k, d[1] * c + kd[1] * s + axis_[1] * k, d[2] * c + kd[2] * s + axis_[2] * k};
}

inline Vec3 PartKinematics::to_world(const Vec3& ref, const Pose& p) const {
  const Vec3 r = rotate({ref[0] - point_[0], ref[1] - point_[1], ref[2] - point_[2]}, p.cos_angle, p.sin_angle);
  return {r[0] + point_[0] + p.offset[0], r[1] + point_[1] + p.offset[1], r[2] + point_[2] + p.offset[2]};
}

inline Vec3 PartKinematics::to_reference(const Vec3& world, const Pose& p) const {
  const Vec3 r = rotate({world[0] - point_[0] - p.offset[0], world[1] - point_[1] - p.offset[1],
                         world[2] - point_[2] - p.offset[2]},
                        p.cos_angle, -p.sin_angle);
  return {r[0] + point_[0], r[1] + point_[1], r[2] + point_[2]};
}

inline Vec3 PartKinematics::velocity_at(const Vec3& x, const Pose& p) const {
  // The axis moves with the part's translation.
  const Vec3 r{x[0] - point_[0] - p.offset[0], x[1] - point_[1] - p.offset[1], x[2] - point_[2] - p.offset[2]};
  const Vec3 w = {axis_[1] * r[2] - axis_[2] * r[1], axis_[2] * r[0] - axis_[0] * r[2], axis_[0] * r[1] - axis_[1] * r[0]};
  return {p.velocity[0] + p.omega * w[0], p.velocity[1] + p.omega * w[1], p.velocity[2] + p.omega * w[2]};
}

}  // namespace sinter::granular
