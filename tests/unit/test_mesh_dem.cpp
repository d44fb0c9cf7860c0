// Mesh walls in the DEM engine (issue 4): a sphere on a triangulated plane moves exactly as on the
// analytic plane, edge and vertex impacts rebound as from the equivalent plane, a particle on a turning
// disc is carried at the disc's velocity, torque sensing, and checkpoint/resume with mesh history.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <random>

#include "sinter/granular/apparatus_meshes.hpp"
#include "sinter/granular/dem_system.hpp"
#include "sinter/granular/move_schedule.hpp"

using namespace sinter::granular;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kR = 1e-3;

TriangleMesh grid(int n, double h, double z) {
  std::vector<Vec3> v;
  std::vector<std::array<std::int32_t, 3>> t;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) v.push_back({i * h, j * h, z});
  const auto id = [n](int i, int j) { return static_cast<std::int32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      t.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return TriangleMesh(v, t);
}
TriangleMesh cube(double L) {
  std::vector<Vec3> v;
  for (int i = 0; i < 8; ++i) v.push_back({(i & 1) * L, ((i >> 1) & 1) * L, ((i >> 2) & 1) * L});
  return TriangleMesh(v, {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                          {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}});
}
PairParameters pair(double mu = 0.3, double mu_r = 0.0) {
  PairParameters p;
  p.restitution = 0.6;
  p.friction = mu;
  if (mu_r > 0.0) {
    p.rolling = RollingModel::EPSD2;
    p.rolling_friction = mu_r;
  }
  return p;
}
DemSystem system(ParticleStore s, double dt, const PairParameters& p, int threads = 1, bool mesh_lists_alone = true,
                 int reorder_interval = 10) {
  DemSettings set;
  set.threads = threads;
  set.mesh_lists_alone = mesh_lists_alone;
  set.reorder_interval = reorder_interval;
  set.dt = dt;
  set.check_interval = 0;
  set.skin = 2e-4;
  DemSystem d(std::move(s), {MaterialType{1050, 5e6, 0.3}, MaterialType{2700, 7e10, 0.33}}, set);
  d.set_pair(1, 1, p);
  d.set_pair(1, 2, p);
  d.set_pair(2, 2, p);
  return d;
}
PartKinematics still() { return PartKinematics({0, 0, 0}, {0, 0, 1}); }
}  // namespace

TEST(MeshDem, SphereBouncingAndSlidingOnAMeshPlaneMovesAsOnTheAnalyticPlane) {
  // Dropped over a vertex of a 10 x 10 triangulated plate with a sideways velocity and spin, under gravity:
  // after 20,000 steps (bounces, sliding across edges, rolling) it is where the analytic plane puts it.
  for (const Vec3 start : {Vec3{5e-3, 5e-3, 1.2e-3}, Vec3{4.3e-3, 6.1e-3, 1.05e-3}}) {
    ParticleStore s;
    s.push_back(start[0], start[1], start[2], kR, 1);
    s.vx[0] = 0.05;
    s.vy[0] = -0.03;
    s.wz[0] = 20.0;
    DemSystem plane = system(s, 2e-6, pair()), mesh = system(s, 2e-6, pair());
    PlaneWall floor;
    floor.type = 2;
    plane.add_plane(floor);
    mesh.add_mesh(MeshWall("plate", grid(10, 1e-3, 0.0), still(), 2, 2e-3));
    plane.set_gravity(0, 0, -9.81);
    mesh.set_gravity(0, 0, -9.81);
    plane.run(20000);
    mesh.run(20000);
    const auto& a = plane.particles();
    const auto& b = mesh.particles();
    EXPECT_NEAR(b.x[0], a.x[0], 1e-12);
    EXPECT_NEAR(b.y[0], a.y[0], 1e-12);
    EXPECT_NEAR(b.z[0], a.z[0], 1e-12);
    EXPECT_NEAR(b.vx[0], a.vx[0], 1e-9 * std::abs(a.vx[0]) + 1e-12);
    EXPECT_NEAR(b.wz[0], a.wz[0], 1e-9 * std::abs(a.wz[0]) + 1e-12);
    EXPECT_NEAR(mesh.force_z()[0], plane.force_z()[0], 1e-9 * std::abs(plane.force_z()[0]));
    EXPECT_LT(a.z[0], kR);  // it did come to rest on the plate
  }
}

TEST(MeshDem, EdgeAndVertexImpactsReboundAsFromTheEquivalentPlane) {
  // A sphere flying at a cube's edge (or corner) along the feature's bisector meets it as it would meet the
  // plane through the feature perpendicular to that direction: same rebound speed and contact duration.
  const double L = 0.01, v = 0.3;
  const Vec3 dirs[2] = {{1 / std::numbers::sqrt2, 0, 1 / std::numbers::sqrt2},
                        {1 / std::numbers::sqrt3, 1 / std::numbers::sqrt3, 1 / std::numbers::sqrt3}};
  const Vec3 feature[2] = {{L, 0.5 * L, L}, {L, L, L}};
  for (int f = 0; f < 2; ++f) {
    const Vec3& n = dirs[f];
    const double gap = 1e-5;
    ParticleStore s;
    s.push_back(feature[f][0] + (kR + gap) * n[0], feature[f][1] + (kR + gap) * n[1], feature[f][2] + (kR + gap) * n[2],
                kR, 1);
    s.vx[0] = -v * n[0];
    s.vy[0] = -v * n[1];
    s.vz[0] = -v * n[2];
    DemSystem mesh = system(s, 1e-7, pair()), plane = system(s, 1e-7, pair());
    mesh.add_mesh(MeshWall("cube", cube(L), still(), 2, 2e-3));
    PlaneWall w;
    for (int a = 0; a < 3; ++a) {
      w.point[a] = feature[f][static_cast<std::size_t>(a)];
      w.normal[a] = n[static_cast<std::size_t>(a)];
    }
    w.type = 2;
    plane.add_plane(w);
    long tm = 0, tp = 0;
    for (int k = 0; k < 40000; ++k) {
      mesh.step();
      plane.step();
      tm += mesh.contacts_per_particle()[0] > 0;
      tp += plane.contacts_per_particle()[0] > 0;
    }
    const auto& a = mesh.particles();
    const auto& b = plane.particles();
    ASSERT_GT(tp, 100);
    EXPECT_EQ(tm, tp) << "feature " << f;
    const double vm = a.vx[0] * n[0] + a.vy[0] * n[1] + a.vz[0] * n[2];
    const double vp = b.vx[0] * n[0] + b.vy[0] * n[1] + b.vz[0] * n[2];
    EXPECT_NEAR(vm / vp, 1.0, 1e-9) << "feature " << f;
    EXPECT_NEAR(vp / v, 0.6, 0.03);  // the restitution, roughly (LIGGGHTS' mapping)
  }
}

TEST(MeshDem, ParticleOnATurningDiscIsCarriedAtTheDiscsVelocity) {
  // 1 rev/s, particle 30 mm from the axis, friction 0.5 and strong rolling resistance (it cannot roll away):
  // after 0.3 s it moves with the disc, v = omega x r, within 1 %.
  ApparatusGeometry g;
  PartKinematics k({0, 0, 0}, {0, 0, 1});
  k.add({MotionKind::Rotation, {0, 0, 0}, 1.0, 0, 0, {1, 0, 0}, 0.0, 1e9});
  ParticleStore s;
  s.push_back(0.03, 0.0, kR - 1e-6, kR, 1);
  DemSystem d = system(s, 2e-6, pair(0.5, 1.0));
  d.add_mesh(MeshWall("bottom", make_bottom_disc(g), k, 2, 4e-3));
  d.set_gravity(0, 0, -9.81);
  d.run(150000);
  const auto& p = d.particles();
  const double omega = 2 * kPi;
  EXPECT_NEAR(p.vx[0], -omega * p.y[0], 0.01 * omega * 0.03);
  EXPECT_NEAR(p.vy[0], omega * p.x[0], 0.01 * omega * 0.03);
  EXPECT_NEAR(std::hypot(p.x[0], p.y[0]), 0.03, 1e-3);  // friction holds it against the centrifugal pull
}

namespace {
// n spheres against the tube's wall, among its blades, none overlapping the mesh or each other.
ParticleStore spheres_in_tube(const TriangleMesh& tube, std::size_t n) {
  ParticleStore s;
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0), z(1.5e-3, 0.02);
  const MeshContactFinder clear(tube, 4e-3);
  std::vector<MeshContact> touching;
  while (s.size() < n) {
    const double x = 0.059 * u(rng), y = 0.059 * u(rng), zz = z(rng);
    if (std::hypot(x, y) > 0.0589 || std::hypot(x, y) < 0.045) continue;  // against the wall, among the blades
    clear.find({x, y, zz}, 1.05 * kR, touching);  // not inside the blades or the wall
    bool free = touching.empty();
    for (std::size_t i = 0; i < s.size() && free; ++i)
      free = std::hypot(s.x[i] - x, s.y[i] - y, s.z[i] - zz) > 2.05 * kR;
    if (free) s.push_back(x, y, zz, kR, 1);
  }
  return s;
}

// 300 spheres in the outer tube (with its screw blades) turning at 4 rev/s over a static floor, gravity
// sideways so they press on the wall.
std::unique_ptr<DemSystem> turning_tube(int threads, bool mesh_lists_alone = true, int reorder_interval = 10) {
  ApparatusGeometry g;
  g.height = 0.03;
  g.screw_bottom = 0.004;
  g.screw_top = 0.025;
  PartKinematics k({0, 0, 0}, {0, 0, 1});
  k.add({MotionKind::Rotation, {0, 0, 0}, 0.25, 0, 0, {1, 0, 0}, 0.0, 1e9});
  const TriangleMesh tube = make_outer_tube(g);
  auto d = std::make_unique<DemSystem>(
      system(spheres_in_tube(tube, 300), 2e-6, pair(0.5), threads, mesh_lists_alone, reorder_interval));
  d->add_mesh(MeshWall("tube", tube, k, 2, 4e-3));
  PlaneWall floor;
  floor.type = 2;
  d->add_plane(floor);
  d->set_gravity(9.81, 0, -9.81);
  return d;
}
}  // namespace

TEST(MeshDem, TorqueOnATurningTubeIsTheSumOfTangentialForcesTimesLeverArms) {
  // The turning tube: the torque it reports about its axis equals sum(rho f_theta) over its contacts, and
  // its load the sum of the contact forces.
  const auto owner = turning_tube(1);
  DemSystem& d = *owner;
  const std::size_t n = d.particles().size();
  d.run(50000);
  for (std::size_t i = 0; i < n; ++i) ASSERT_LT(std::hypot(d.particles().x[i], d.particles().y[i]), 0.06) << i;
  d.mesh(0).record_contacts(true);
  d.step();
  const auto& rec = d.mesh(0).recorded_contacts();
  ASSERT_GT(rec.size(), 10u);
  double torque = 0.0, fsum[3] = {0, 0, 0}, scale = 0.0;
  for (const auto& c : rec) {
    const double rho = std::hypot(c.point[0], c.point[1]);
    const double et[2] = {-c.point[1] / rho, c.point[0] / rho};  // azimuthal unit vector
    torque += rho * (c.force_on_wall[0] * et[0] + c.force_on_wall[1] * et[1]);
    for (int a = 0; a < 3; ++a) fsum[a] += c.force_on_wall[static_cast<std::size_t>(a)];
    scale += rho * std::hypot(c.force_on_wall[0], c.force_on_wall[1]);
  }
  EXPECT_NEAR(d.mesh(0).axial_torque(), torque, 1e-12 * scale);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(d.mesh(0).load()[static_cast<std::size_t>(a)], fsum[a], 1e-12 * scale / 0.05);
  EXPECT_LT(d.mesh(0).axial_torque(), 0.0);  // the powder brakes the turning tube
}

TEST(MeshDem, AClockwiseTubeLiftsPowderWithRightHandedBladesAndConveysItDownWithLeftHanded) {
  // Frictionless spheres at 0 g among the blades of a tube turning clockwise at f = 4 rev/s: the blades cannot
  // drag them round, only push them along the blade normal. At a fixed angle a right-handed blade surface
  // rises at pitch * f = 0.12 m/s and a left-handed one falls, so the spheres' mean height must rise or fall.
  // A loose sanity bound as well: the mean moves less than twice the blades' own axial travel, 2 pitch f t.
  const double t = 0.05;
  double dz[2] = {0.0, 0.0};
  for (const bool left : {false, true}) {
    ApparatusGeometry g;
    g.height = 0.03;
    g.screw_bottom = 0.004;
    g.screw_top = 0.025;
    g.screw_left_handed = left;
    PartKinematics k({0, 0, 0}, {0, 0, 1});
    k.add({MotionKind::Rotation, {0, 0, 0}, -0.25, 0, 0, {1, 0, 0}, 0.0, 1e9});
    const TriangleMesh tube = make_outer_tube(g);
    DemSystem d = system(spheres_in_tube(tube, 300), 2e-6, pair(0.0));
    d.add_mesh(MeshWall("tube", tube, k, 2, 4e-3));
    PlaneWall floor;
    floor.type = 2;
    d.add_plane(floor);
    const std::size_t n = d.particles().size();
    double z0 = 0.0;
    for (std::size_t i = 0; i < n; ++i) z0 += d.particles().z[i];
    d.run(static_cast<long>(t / 2e-6));
    double z1 = 0.0;
    for (std::size_t i = 0; i < n; ++i) z1 += d.particles().z[i];
    dz[left] = (z1 - z0) / static_cast<double>(n);
    EXPECT_LT(std::abs(dz[left]), 2.0 * g.screw_pitch * 4.0 * t) << left;
  }
  EXPECT_GT(dz[0], 1e-4);   // right-handed: lifted
  EXPECT_LT(dz[1], -1e-4);  // left-handed: conveyed down
}

TEST(MeshDem, AMeshRebuildingItsListAloneGivesBitwiseTheSameRun) {
  // The turning tube rebuilds its own list every half skin of drift; the particles' lists stay. A list is
  // a superset of the contacts either way, and the rows are sorted, so the forces are the same sums in
  // the same order: without reordering (whose schedule counts full builds) the runs agree bit for bit,
  // with fewer full builds.
  const auto alone = turning_tube(1, true, 0), full = turning_tube(1, false, 0);
  alone->run(20000);
  full->run(20000);
  const auto& a = alone->particles();
  const auto& b = full->particles();
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.x[i], b.x[i]) << i;
    ASSERT_EQ(a.vy[i], b.vy[i]) << i;
    ASSERT_EQ(a.wz[i], b.wz[i]) << i;
  }
  EXPECT_EQ(alone->mesh(0).axial_torque(), full->mesh(0).axial_torque());
  EXPECT_GT(alone->mesh_list_builds(), 0);
  EXPECT_EQ(full->mesh_list_builds(), 0);
  EXPECT_LT(2 * alone->neighbour_builds(), full->neighbour_builds())
      << alone->neighbour_builds() << " full builds (and " << alone->mesh_list_builds() << " of the tube alone) against "
      << full->neighbour_builds();
}

TEST(MeshDem, CheckpointWithMeshHistoryResumesBitwise) {
  ApparatusGeometry g;
  PartKinematics k({0, 0, 0}, {0, 0, 1});
  k.add({MotionKind::Rotation, {0, 0, 0}, 0.5, 0, 0, {1, 0, 0}, 0.0, 1e9});
  k.add({MotionKind::Shaking, {0, 0, 0}, 0, 5e-4, 20.0, {1, 0, 0}, 0.0, 1e9});
  ParticleStore s;
  for (int i = 0; i < 20; ++i) s.push_back(0.01 + 0.0025 * i, 0.002 * (i % 3), kR + 1e-5, kR, 1);
  const auto make = [&] {
    DemSystem d = system(s, 2e-6, pair(0.4, 0.2));
    d.add_mesh(MeshWall("bottom", make_bottom_disc(g), k, 2, 4e-3));
    d.set_gravity(0, 0, -9.81);
    return d;
  };
  DemSystem a = make(), b = make();
  a.run(6000);
  b.run(3000);
  const DemState st = b.state();
  DemSystem c = make();
  c.restore(st);
  c.run(3000);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(a.particles().x[i], c.particles().x[i]);
    EXPECT_EQ(a.particles().wz[i], c.particles().wz[i]);
  }
}

// ---- The schedule and closed-loop moves -------------------------------------------------------------


TEST(MoveSchedule, CoverageOfAHexagonalMonolayerIsTheAreaFraction) {
  // A hexagonal monolayer of touching spheres on the bottom covers pi/(2 sqrt 3) = 0.9069 of the disc; one
  // lifted by more than the tolerance is not seen.
  ParticleStore p;
  const double r = 1e-3;
  for (int j = -30; j <= 30; ++j)
    for (int i = -30; i <= 30; ++i) p.push_back((i + 0.5 * (j % 2)) * 2 * r, j * std::sqrt(3.0) * r, r, r, 1);
  CoverageView v;
  v.radius = 0.02;
  v.pixels = 800;
  EXPECT_NEAR(bottom_coverage(p, v), kPi / (2 * std::sqrt(3.0)), 0.005);
  for (double& z : p.z) z = r * 1.2;
  EXPECT_EQ(bottom_coverage(p, v), 0.0);
}

TEST(MoveSchedule, MovesChainOverlapAndAClosedLoopShakeEndsOnCoverageBeforeItsCap) {
  // 200 particles poured as a column (14 mm wide) onto a bottom disc that shakes, inside a 15 mm fence: the shake is capped at
  // 0.5 s but must stop earlier, when the camera sees 35 % of the printing disc (radius 15 mm) covered; the move after it starts right then,
  // and a move that overlaps the shake runs on its own clock.
  ApparatusGeometry g;
  ParticleStore s;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  while (s.size() < 200) {
    const double x = 0.007 * u(rng), y = 0.007 * u(rng), z = 0.002 + 0.028 * (0.5 * u(rng) + 0.5);
    bool free = true;
    for (std::size_t i = 0; i < s.size() && free; ++i) free = std::hypot(s.x[i] - x, s.y[i] - y, s.z[i] - z) > 2.05 * kR;
    if (free) s.push_back(x, y, z, kR, 1);
  }
  DemSystem d = system(s, 1e-5, pair(0.3));
  d.add_mesh(MeshWall("bottom", make_bottom_disc(g), still(), 2, 4e-3));
  g.platform_height = 0.02;
  d.add_mesh(MeshWall("inner", make_inner_cylinder(g), still(), 2, 4e-3));
  CylinderWall fence;  // keeps the powder over the printing disc while it spreads
  fence.radius = 0.015;
  fence.type = 2;
  d.add_cylinder(fence);
  d.set_gravity(0, 0, -9.81);
  MoveSpec shake;
  shake.name = "6";
  shake.mesh = 0;
  shake.motion.kind = MotionKind::Shaking;
  shake.motion.amplitude = 2e-3;
  shake.motion.frequency = 20.0;
  shake.start = 0.02;
  shake.duration = 0.5;
  shake.until = MoveEnd::Coverage;
  shake.threshold = 0.35;
  shake.coverage.radius = 0.015;
  shake.coverage.pixels = 200;
  MoveSpec press;
  press.name = "8";
  press.mesh = 1;
  press.motion.kind = MotionKind::Translation;
  press.motion.velocity = {0, 0, -0.01};
  press.after = "6";
  press.duration = 0.05;
  MoveSpec turn;  // overlaps the shake
  turn.name = "2a";
  turn.mesh = 1;
  turn.motion.kind = MotionKind::Rotation;
  turn.motion.period = 0.1;
  turn.start = 0.0;
  turn.duration = 0.1;
  MoveSchedule sched({shake, press, turn}, d);
  const double covered0 = bottom_coverage(d.particles(), shake.coverage);
  for (int k = 0; k < 60000 && sched.records()[1].reason.empty(); ++k) {
    d.step();
    if (d.steps_done() % 100 == 0) sched.update(d);
  }
  const auto& r = sched.records();
  EXPECT_LT(covered0, 0.35);
  EXPECT_EQ(r[0].reason.rfind("coverage", 0), 0u) << r[0].reason;
  EXPECT_GE(r[0].measured, 0.35);
  EXPECT_LT(r[0].end, 0.52);                        // before its cap
  EXPECT_DOUBLE_EQ(r[1].start, r[0].end);           // the next move starts when it ends
  EXPECT_EQ(r[1].reason, "duration");
  EXPECT_DOUBLE_EQ(r[2].end, 0.1);                  // the overlapping move kept its own window
  // The platform moved down by exactly 0.01 m/s x 0.05 s.
  EXPECT_NEAR(d.mesh(1).kinematics().pose(d.time()).offset[2], -5e-4, 1e-15);
  // Saved and restored, the schedule is the same.
  MoveSchedule again({shake, press, turn}, d);
  again.restore(sched.state(), sched.reasons(), d);
  EXPECT_EQ(again.records()[0].end, r[0].end);
}

namespace {
// 16 spheres resting on the floor (tops at 2 mm); a plate 2 mm above them descends at 0.05 m/s (with
// the given ramps) until the bed pushes back with 7e-3 N along its axis, or its 0.2 s cap.
struct PlateDescent {
  MoveRecord record;
  double load = 0.0, z_end = 0.0, z_later = 0.0;  // N; m, at the stop and 1,000 steps later
};
PlateDescent descend_until_force(double ramp_up, double ramp_down) {
  ParticleStore s;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) s.push_back(0.002 + 0.003 * i, 0.002 + 0.003 * j, kR, kR, 1);
  DemSystem d = system(s, 1e-6, pair(0.3));
  PlaneWall floor;
  floor.type = 2;
  d.add_plane(floor);
  d.add_mesh(MeshWall("plate", grid(4, 0.004, 0.004), still(), 2, 4e-3));
  d.set_gravity(0, 0, -9.81);
  MoveSpec down;
  down.name = "0";
  down.mesh = 0;
  down.motion.kind = MotionKind::Translation;
  down.motion.velocity = {0, 0, -0.05};
  down.motion.ramp_up = ramp_up;
  down.motion.ramp_down = ramp_down;
  down.duration = 0.2;
  down.until = MoveEnd::Force;
  down.threshold = 7e-3;
  MoveSchedule sched({down}, d);
  for (int k = 0; k < 200000 && sched.records()[0].reason.empty(); ++k) {
    d.step();
    if (d.steps_done() % 100 == 0) sched.update(d);
  }
  PlateDescent out{sched.records()[0], std::abs(d.mesh(0).load()[2]), d.mesh(0).kinematics().pose(d.time()).offset[2]};
  for (int k = 0; k < 1000; ++k) d.step();
  out.z_later = d.mesh(0).kinematics().pose(d.time()).offset[2];
  return out;
}
}  // namespace

TEST(MoveSchedule, ADescendingPlateEndsOnTheBedsForceOnceItTouches) {
  // Contact needs 2 mm of travel: after 0.04 s, and before the cap.
  const PlateDescent p = descend_until_force(0.0, 0.0);
  EXPECT_EQ(p.record.reason.rfind("force", 0), 0u) << p.record.reason;
  EXPECT_GT(p.record.end, 0.04);
  EXPECT_LT(p.record.end, 0.045);
  EXPECT_GE(p.load, 7e-3);
  EXPECT_DOUBLE_EQ(p.record.measured, p.load);
  // It stopped: the plate stays where the move ended.
  EXPECT_DOUBLE_EQ(p.z_later, p.z_end);
}

TEST(MoveSchedule, ARampedPlateStoppedByTheForceStopsWhereItIs) {
  // Ramping up over 10 ms delays the plate by 5 ms; the ramp-down (the last 50 ms of the 0.2 s cap) is
  // never reached, so at the stop the plate has moved v (t - 5 ms) and stays there: the early end does
  // not pull the ramp-down forward (which would jump it back by v 25 ms = 1.25 mm).
  const PlateDescent p = descend_until_force(0.01, 0.05);
  EXPECT_EQ(p.record.reason.rfind("force", 0), 0u) << p.record.reason;
  EXPECT_GT(p.record.end, 0.045);
  EXPECT_LT(p.record.end, 0.05);
  EXPECT_NEAR(p.z_end, -0.05 * (p.record.end - p.record.start - 0.005), 1e-12);
  EXPECT_DOUBLE_EQ(p.z_later, p.z_end);
}

// With threads the mesh contacts run per block of particles (each block its own
// particles' contacts, the load summed in block order). 2 and 4 threads share
// the blocks: bitwise the same over 50,000 steps, the load included. One thread
// sums in another order, and this flow (spheres thrown about by the blades) is
// chaotic, so the 1-thread run is compared over one step from the same state:
// round-off only, 1e-12 of the load's magnitude and 1e-15 m.
TEST(MeshDem, ThreadedMeshPassIsBitwiseForTwoToFourThreadsAndRoundOffFromOne) {
  const auto two = turning_tube(2), four = turning_tube(4);
  two->run(50000);
  four->run(50000);
  ASSERT_GT(two->mesh(0).load()[0], 0.0);  // the powder presses on the tube (gravity along +x)
  EXPECT_EQ(two->particles().x, four->particles().x);
  EXPECT_EQ(two->particles().vy, four->particles().vy);
  EXPECT_EQ(two->particles().wz, four->particles().wz);
  EXPECT_EQ(two->mesh(0).load(), four->mesh(0).load());
  EXPECT_EQ(two->mesh(0).axial_torque(), four->mesh(0).axial_torque());
  const auto one = turning_tube(1);
  one->restore(two->state());
  one->step();
  two->step();
  double dmax = 0.0, fscale = 0.0;
  for (std::size_t i = 0; i < one->particles().size(); ++i)
    dmax = std::max({dmax, std::abs(one->particles().x[i] - two->particles().x[i]),
                     std::abs(one->particles().y[i] - two->particles().y[i])});
  for (std::size_t a = 0; a < 3; ++a) fscale = std::max(fscale, std::abs(two->mesh(0).load()[a]));
  std::printf("1 vs 2 threads, one step from the same state: %ld contacts, max |dx| %.3g m, load %.6g N\n",
              two->contact_count(), dmax, fscale);
  EXPECT_LT(dmax, 1e-15);
  for (std::size_t a = 0; a < 6; ++a) EXPECT_NEAR(one->mesh(0).load()[a], two->mesh(0).load()[a], 1e-12 * fscale);
  EXPECT_NEAR(one->mesh(0).axial_torque(), two->mesh(0).axial_torque(), 1e-12 * fscale * 0.06);
  EXPECT_EQ(one->contact_count(), two->contact_count());
}
