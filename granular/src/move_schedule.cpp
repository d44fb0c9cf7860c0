#include "sinter/granular/move_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

namespace sinter::granular {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
std::string fmt3(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}
}  // namespace

double bottom_coverage(const ParticleStore& p, const CoverageView& v) {
  if (!(v.radius > 0.0) || v.pixels < 1) throw std::invalid_argument("coverage: radius and pixels must be > 0");
  const auto n = static_cast<std::size_t>(v.pixels);
  const double px = 2.0 * v.radius / static_cast<double>(n);
  std::vector<std::uint8_t> covered(n * n, 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    if (p.z[i] - r > v.z_bottom + v.tolerance * r) continue;  // not touching the bottom
    const double x0 = p.x[i] - v.cx + v.radius, y0 = p.y[i] - v.cy + v.radius;
    const auto lo = [&](double c) { return static_cast<long>(std::floor((c - r) / px)); };
    const auto hi = [&](double c) { return static_cast<long>(std::floor((c + r) / px)); };
    for (long a = std::max(0L, lo(x0)); a <= std::min(static_cast<long>(n) - 1, hi(x0)); ++a)
      for (long b = std::max(0L, lo(y0)); b <= std::min(static_cast<long>(n) - 1, hi(y0)); ++b) {
        const double dx = (static_cast<double>(a) + 0.5) * px - x0, dy = (static_cast<double>(b) + 0.5) * px - y0;
        if (dx * dx + dy * dy <= r * r) covered[static_cast<std::size_t>(a) * n + static_cast<std::size_t>(b)] = 1;
      }
  }
  std::size_t inside = 0, hit = 0;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      const double dx = (static_cast<double>(a) + 0.5) * px - v.radius, dy = (static_cast<double>(b) + 0.5) * px - v.radius;
      if (dx * dx + dy * dy > v.radius * v.radius) continue;
      ++inside;
      hit += covered[a * n + b];
    }
  return inside ? static_cast<double>(hit) / static_cast<double>(inside) : 0.0;
}

MoveSchedule::MoveSchedule(std::vector<MoveSpec> moves, DemSystem& dem) : spec_(std::move(moves)) {
  std::map<std::string, std::size_t> index;
  for (std::size_t k = 0; k < spec_.size(); ++k) {
    const MoveSpec& m = spec_[k];
    if (!index.emplace(m.name, k).second) throw std::invalid_argument("moves: '" + m.name + "' is defined twice");
    if (m.mesh >= dem.mesh_count()) throw std::invalid_argument("moves." + m.name + ": its part is not a mesh wall");
    if ((m.until == MoveEnd::Torque || m.until == MoveEnd::Force) && m.torque_mesh >= dem.mesh_count())
      throw std::invalid_argument("moves." + m.name + ": its torque part is not a mesh wall");
    if (!(m.duration > 0.0)) throw std::invalid_argument("moves." + m.name + ": duration must be > 0");
    if (m.until != MoveEnd::Duration && !std::isfinite(m.duration))
      throw std::invalid_argument("moves." + m.name + ": a move that ends on a condition needs a time cap (duration)");
  }
  for (const MoveSpec& m : spec_) {
    if (m.after.empty()) continue;
    if (!index.count(m.after)) throw std::invalid_argument("moves." + m.name + ".after: no move named '" + m.after + "'");
    // Walk the chain: a cycle never reaches a move without `after`.
    std::string at = m.after;
    for (std::size_t hops = 0; !at.empty(); ++hops) {
      if (hops > spec_.size() || at == m.name) throw std::invalid_argument("moves." + m.name + ".after: the moves wait on each other in a cycle");
      at = spec_[index.at(at)].after;
    }
  }
  rec_.resize(spec_.size());
  motion_index_.resize(spec_.size());
  for (std::size_t k = 0; k < spec_.size(); ++k) {
    rec_[k].name = spec_[k].name;
    Motion mo = spec_[k].motion;
    mo.start = kInf;  // inactive until its window is resolved
    mo.end = kInf;
    auto& kin = dem.mesh(spec_[k].mesh).kinematics();
    // add() validates the motion's own parameters on the move's own duration
    Motion probe = spec_[k].motion;
    probe.start = 0.0;
    probe.end = spec_[k].duration;  // may be infinite
    probe.planned_end = spec_[k].duration;
    try {
      PartKinematics check = kin;
      check.add(probe);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("moves." + spec_[k].name + ": " + e.what());
    }
    kin.motions().push_back(mo);
    motion_index_[k] = kin.motions().size() - 1;
  }
  update(dem);
}

void MoveSchedule::set_window(std::size_t k, double start, double end, DemSystem& dem) {
  rec_[k].start = start;
  rec_[k].end = end;
  Motion& mo = dem.mesh(spec_[k].mesh).kinematics().motions()[motion_index_[k]];
  mo.start = start;
  mo.end = end;
  mo.planned_end = start + spec_[k].duration;  // a conditional stop moves end, not the ramp-down
}

void MoveSchedule::update(DemSystem& dem) {
  resolve_windows(dem.time(), dem);
  judge_conditions(dem);
}

void MoveSchedule::resolve_windows(double t, DemSystem& dem) {
  // Resolve windows until nothing changes (chains of `after`).
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t k = 0; k < spec_.size(); ++k) {
      if (std::isfinite(rec_[k].start)) continue;
      double s = kInf;
      if (spec_[k].after.empty()) s = spec_[k].start;
      else
        for (std::size_t j = 0; j < spec_.size(); ++j)
          // A duration-limited move's end is known as soon as its start is; a conditional one's only once
          // it has ended (then at the present time, so the waiting move starts without a jump).
          if (spec_[j].name == spec_[k].after && std::isfinite(rec_[j].end) &&
              (spec_[j].until == MoveEnd::Duration || !rec_[j].reason.empty()))
            s = rec_[j].end + spec_[k].delay;
      if (std::isfinite(s)) {
        set_window(k, s, s + spec_[k].duration, dem);
        changed = true;
      }
    }
    // Duration-limited windows whose end has passed are finished.
    for (std::size_t k = 0; k < spec_.size(); ++k)
      if (rec_[k].reason.empty() && std::isfinite(rec_[k].end) && rec_[k].end <= t + 1e-12) {
        rec_[k].reason = spec_[k].until == MoveEnd::Duration ? "duration"
                                                             : "cap (" + fmt3(rec_[k].measured) + " < " + fmt3(spec_[k].threshold) + ")";
        changed = true;
      }
  }
}

void MoveSchedule::judge_conditions(DemSystem& dem) {
  const double t = dem.time();
  // Conditions of running moves.
  for (std::size_t k = 0; k < spec_.size(); ++k) {
    const MoveSpec& m = spec_[k];
    MoveRecord& r = rec_[k];
    if (m.until == MoveEnd::Duration || !r.reason.empty() || !(r.start <= t) || !(t < r.end)) continue;
    bool met = false;
    std::string what;
    if (m.until == MoveEnd::Coverage) {
      r.measured = bottom_coverage(dem.particles(), m.coverage);
      met = r.measured >= m.threshold;
      what = "coverage ";
    } else if (m.until == MoveEnd::Force) {
      const auto& part = dem.mesh(m.torque_mesh);
      const auto& f = part.load();
      const Vec3& a = part.kinematics().axis();
      r.measured = std::abs(f[0] * a[0] + f[1] * a[1] + f[2] * a[2]);
      met = r.measured >= m.threshold;
      what = "force ";
    } else {
      r.measured = std::abs(dem.mesh(m.torque_mesh).axial_torque());
      met = r.measured >= m.threshold;
      what = "torque ";
    }
    if (met) {
      set_window(k, r.start, t, dem);
      r.reason = what + fmt3(r.measured) + " >= " + fmt3(m.threshold);
      resolve_windows(t, dem);  // moves waiting on this one can start now
      judge_conditions(dem);
      return;
    }
  }
}

std::vector<double> MoveSchedule::state() const {
  std::vector<double> s;
  for (const auto& r : rec_) s.insert(s.end(), {r.start, r.end, r.measured});
  return s;
}

std::vector<std::string> MoveSchedule::reasons() const {
  std::vector<std::string> v;
  for (const auto& r : rec_) v.push_back(r.reason);
  return v;
}

void MoveSchedule::restore(const std::vector<double>& s, const std::vector<std::string>& reasons, DemSystem& dem) {
  if (s.size() != 3 * rec_.size() || reasons.size() != rec_.size())
    throw std::invalid_argument("move schedule: the saved state does not match the scene's moves");
  for (std::size_t k = 0; k < rec_.size(); ++k) {
    set_window(k, s[3 * k], s[3 * k + 1], dem);
    rec_[k].measured = s[3 * k + 2];
    rec_[k].reason = reasons[k];
  }
}

void MoveSchedule::adopt(const std::vector<MoveRecord>& parent, double t0, DemSystem& dem) {
  std::vector<bool> adopted(spec_.size(), false);
  for (std::size_t k = 0; k < spec_.size(); ++k) {
    set_window(k, kInf, kInf, dem);
    rec_[k].reason.clear();
    rec_[k].measured = 0.0;
  }
  for (const auto& p : parent) {
    if (!(p.start <= t0 + 1e-12)) continue;  // not started: the branch's own from t0
    std::size_t k = 0;
    while (k < spec_.size() && spec_[k].name != p.name) ++k;
    if (k == spec_.size())
      throw std::invalid_argument("moves." + p.name + ": the run branched from had started this move by t = " + fmt3(t0) +
                                  " s; the branch must have it too, unchanged");
    set_window(k, p.start, p.end, dem);
    rec_[k].measured = p.measured;
    rec_[k].reason = p.reason;
    adopted[k] = true;
  }
  resolve_windows(t0, dem);  // conditions are judged at the outputs, as in a run straight through
  for (std::size_t k = 0; k < spec_.size(); ++k)
    if (!adopted[k] && rec_[k].start < t0 - 1e-12)
      throw std::invalid_argument("moves." + spec_[k].name + ": the branch would start this move at t = " +
                                  fmt3(rec_[k].start) + " s, before the time it starts from (" + fmt3(t0) +
                                  " s), and the run branched from had not started it by then");
}

}  // namespace sinter::granular
