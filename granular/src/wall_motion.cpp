#include "sinter/granular/wall_motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sinter::granular {
namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
}  // namespace

PartKinematics::PartKinematics(Vec3 axis_point, Vec3 axis) : point_(axis_point) {
  const double l = std::sqrt(dot(axis, axis));
  if (!(l > 0.0)) throw std::invalid_argument("part kinematics: the axis must be non-zero");
  axis_ = {axis[0] / l, axis[1] / l, axis[2] / l};
}

void PartKinematics::add(const Motion& m) {
  if (!(m.end > m.start)) throw std::invalid_argument("motion: end must be after start");
  if (m.kind == MotionKind::Rotation && !(m.period != 0.0 && std::isfinite(m.period)))
    throw std::invalid_argument("rotation: period must be non-zero");
  if ((m.kind == MotionKind::OscillatingRotation || m.kind == MotionKind::Shaking) && !(m.frequency > 0.0))
    throw std::invalid_argument("oscillation: frequency must be > 0");
  if (!(m.ramp_up >= 0.0) || !(m.ramp_down >= 0.0))
    throw std::invalid_argument("ramp: ramp_up and ramp_down must be >= 0");
  if ((m.ramp_up > 0.0 || m.ramp_down > 0.0) && m.kind != MotionKind::Translation && m.kind != MotionKind::Rotation)
    throw std::invalid_argument("ramp: only a translation or a rotation ramps its speed");
  Motion n = m;
  if (!std::isfinite(n.planned_end)) n.planned_end = n.end;
  if (m.ramp_down > 0.0 && !std::isfinite(n.planned_end))
    throw std::invalid_argument("ramp: a ramp-down needs a finite duration");
  if (m.ramp_down > 0.0 && m.ramp_up + m.ramp_down > n.planned_end - m.start)
    throw std::invalid_argument("ramp: ramp_up + ramp_down must not exceed the move's duration");
  if (m.kind == MotionKind::Shaking) {
    const double l = std::sqrt(dot(m.direction, m.direction));
    if (!(l > 0.0)) throw std::invalid_argument("shaking: direction must be non-zero");
    n.direction = {m.direction[0] / l, m.direction[1] / l, m.direction[2] / l};
  }
  motions_.push_back(n);
}

RampProgress ramp_progress(const Motion& m, double s) {
  RampProgress r{s, 1.0};
  if (m.ramp_up > 0.0) {
    if (s < m.ramp_up) return {0.5 * s * s / m.ramp_up, s / m.ramp_up};
    r.elapsed = s - 0.5 * m.ramp_up;
  }
  if (m.ramp_down > 0.0 && std::isfinite(m.planned_end)) {
    const double full = m.planned_end - m.start - m.ramp_down;  // the ramp-down starts here
    if (s > full) {
      const double q = std::min(s, m.planned_end - m.start) - full;
      r.elapsed = full - 0.5 * m.ramp_up + q - 0.5 * q * q / m.ramp_down;
      r.speed = std::max(0.0, 1.0 - q / m.ramp_down);
    }
  }
  return r;
}

Pose PartKinematics::pose(double t) const {
  Pose p;
  for (const Motion& m : motions_) {
    if (t <= m.start) continue;
    const double s = std::min(t, m.end) - m.start;
    const bool active = t < m.end;
    switch (m.kind) {
      case MotionKind::Translation: {
        const RampProgress r = ramp_progress(m, s);
        for (std::size_t a = 0; a < 3; ++a) {
          p.offset[a] += m.velocity[a] * r.elapsed;
          if (active) p.velocity[a] += m.velocity[a] * r.speed;
        }
        break;
      }
      case MotionKind::Rotation: {
        const RampProgress r = ramp_progress(m, s);
        p.angle += kTwoPi * r.elapsed / m.period;
        if (active) p.omega += kTwoPi * r.speed / m.period;
        break;
      }
      case MotionKind::OscillatingRotation: {
        const double w = kTwoPi * m.frequency;
        p.angle += m.amplitude * std::sin(w * s);
        if (active) p.omega += m.amplitude * w * std::cos(w * s);
        break;
      }
      case MotionKind::Shaking: {
        const double w = kTwoPi * m.frequency;
        for (std::size_t a = 0; a < 3; ++a) {
          p.offset[a] += m.amplitude * m.direction[a] * std::sin(w * s);
          if (active) p.velocity[a] += m.amplitude * m.direction[a] * w * std::cos(w * s);
        }
        break;
      }
    }
  }
  p.cos_angle = std::cos(p.angle);
  p.sin_angle = std::sin(p.angle);
  return p;
}

Vec3 PartKinematics::rotate(const Vec3& d, double angle) const { return rotate(d, std::cos(angle), std::sin(angle)); }

}  // namespace sinter::granular
