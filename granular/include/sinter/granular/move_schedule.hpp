#pragma once
// The printer's process schedule (issue 4): moves, each naming a mesh part, a
// motion and its window. A move starts at a time or after another move ends
// (plus a delay) and ends after its duration, or earlier on a condition
// ("probe and adapt"): the bottom-layer coverage of the printing disc as the
// camera under the window sees it, or a torque on a part; its duration is then
// the cap. Moves may overlap. The schedule is evaluated by update() at the
// caller's interval; its state (resolved windows, why each move ended) is
// saved and restored with the run.
#include <limits>
#include <string>
#include <vector>

#include "sinter/granular/dem_system.hpp"

namespace sinter::granular {

// The camera's view: pixels x pixels over the square around the disc; a pixel
// (inside the disc) is covered when it lies in the silhouette of a particle
// touching the bottom, i.e. whose lowest point is within tolerance x radius of
// z_bottom. A hexagonal monolayer of equal spheres covers pi/(2 sqrt 3) = 0.907.
struct CoverageView {
  double cx = 0.0, cy = 0.0, radius = 0.0325, z_bottom = 0.0;
  int pixels = 256;
  double tolerance = 0.1;
};
double bottom_coverage(const ParticleStore& p, const CoverageView& v);

// Force: the load on the watched part along its axis (a closing disc stopping on the bed's resistance).
enum class MoveEnd { Duration, Coverage, Torque, Force };

struct MoveSpec {
  std::string name;
  std::size_t mesh = 0;          // DemSystem mesh index of the moving part
  Motion motion;                 // its start/end are set by the schedule
  double start = 0.0;            // s, when `after` is empty
  std::string after;             // start when this move ends (+ delay)
  double delay = 0.0;            // s
  double duration = std::numeric_limits<double>::infinity();  // s, or the cap of a conditional move
  MoveEnd until = MoveEnd::Duration;
  double threshold = 0.0;        // coverage fraction, |axial torque| in N m, or |axial force| in N
  std::size_t torque_mesh = 0;   // part whose torque or force is watched
  CoverageView coverage;
};

struct MoveRecord {
  std::string name;
  double start = std::numeric_limits<double>::infinity(), end = std::numeric_limits<double>::infinity();
  std::string reason;            // "duration", "coverage 0.912 >= 0.9", "cap (coverage 0.85 < 0.9)", ...
  double measured = 0.0;         // last coverage or torque seen
};

class MoveSchedule {
public:
  MoveSchedule() = default;
  // Validates the moves (unknown `after`, cycles, parts), adds their motions to the parts.
  MoveSchedule(std::vector<MoveSpec> moves, DemSystem& dem);
  // Resolve starts, end moves whose condition holds or whose window closed, at the system's time.
  void update(DemSystem& dem);
  const std::vector<MoveRecord>& records() const { return rec_; }
  bool empty() const { return spec_.empty(); }
  // Checkpoint: start, end, measured per move, and the reasons.
  std::vector<double> state() const;
  std::vector<std::string> reasons() const;
  void restore(const std::vector<double>& s, const std::vector<std::string>& reasons, DemSystem& dem);
  // A branch, before the system is given another run's state at that run's time t0: the moves that run
  // had started by t0 keep its windows and outcomes (by name; the branch must have each); every other move
  // is resolved again by this schedule, and must not start before t0 (throws std::invalid_argument).
  // Conditions are not judged here: at the next output, as in a run straight through.
  void adopt(const std::vector<MoveRecord>& parent, double t0, DemSystem& dem);

private:
  void set_window(std::size_t k, double start, double end, DemSystem& dem);
  void resolve_windows(double t, DemSystem& dem);  // starts from `after` chains; ended duration windows
  void judge_conditions(DemSystem& dem);           // coverage, torque, force of the running moves
  std::vector<MoveSpec> spec_;
  std::vector<MoveRecord> rec_;
  std::vector<std::size_t> motion_index_;  // in the part's kinematics
};

}  // namespace sinter::granular
