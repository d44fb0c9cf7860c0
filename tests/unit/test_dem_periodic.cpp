// Periodic boundaries of the DEM engine (issue 29): a sphere crossing a face keeps its momentum, a pair in
// contact across a face gets the force of the same pair inside the box (history included, over wrap-arounds and
// neighbour rebuilds), insertion sees the images, the same thread count gives bitwise the same run, a restored
// state continues bitwise, and boxes and walls the engine cannot honour are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "sinter/granular/dem_system.hpp"
#include "sinter/granular/insertion.hpp"

using namespace sinter::granular;

namespace {
constexpr double kR = 1e-3, kRho = 1050.0, kY = 5e7, kNu = 0.3;
constexpr double kL = 10e-3;  // box length along x and y: 5 diameters, above the minimum 3 (2 r + skin)

PairParameters frictional() {
  PairParameters p;
  p.normal = NormalModel::HertzMaterial;
  p.restitution = 0.5;
  p.friction = 0.4;
  p.rolling = RollingModel::EPSD2;
  p.rolling_friction = 0.1;
  p.cohesion_energy_density = 2e3;
  return p;
}

DemSettings periodic_settings(bool x = true, bool y = true) {
  DemSettings s;
  s.dt = 1e-6;
  s.check_interval = 0;
  s.periodic.axis[0] = x;
  s.periodic.axis[1] = y;
  s.periodic.lo[0] = s.periodic.lo[1] = 0.0;
  s.periodic.hi[0] = s.periodic.hi[1] = kL;
  return s;
}

// The distance of a to b along an axis of length L, folded into [-L/2, L/2).
double folded(double a, double b, double L) { return a - b - L * std::round((a - b) / L); }
}  // namespace

TEST(DemPeriodic, ASphereCrossingTheFacesKeepsItsMomentumAndReentersOpposite) {
  ParticleStore s;
  s.push_back(kL - 0.2e-3, kL - 0.1e-3, 5e-3, kR, 1);
  s.vx[0] = 0.3;
  s.vy[0] = 0.17;
  s.wz[0] = 5.0;
  DemSystem dem(s, {MaterialType{kRho, kY, kNu}}, periodic_settings());
  dem.set_pair(1, 1, frictional());
  const long steps = 200000;  // 0.2 s: 6 crossings in x, 3 in y
  dem.run(steps);
  const auto& p = dem.particles();
  EXPECT_EQ(p.vx[0], 0.3);
  EXPECT_EQ(p.vy[0], 0.17);
  EXPECT_EQ(p.wz[0], 5.0);
  const double t = steps * 1e-6;
  EXPECT_NEAR(folded(p.x[0], kL - 0.2e-3 + 0.3 * t, kL), 0.0, 1e-12);
  EXPECT_NEAR(folded(p.y[0], kL - 0.1e-3 + 0.17 * t, kL), 0.0, 1e-12);
  // Wrapped at every neighbour build: inside the box but for the drift since the last one (under half a skin).
  EXPECT_GT(p.x[0], -0.1 * kR);
  EXPECT_LT(p.x[0], kL + 0.1 * kR);
  EXPECT_GT(dem.neighbour_builds(), 5);
}

namespace {
// An oblique, spinning collision: sphere 0 at `a`, sphere 1 at a + (2.2 r, 0.5 r, 0.1 r), closing at 0.1 m/s
// along x, both drifting at 0.11 m/s along y. Started at the x face, the pair touches across it; started near
// the corner, it also crosses the y face while in contact. Returns the force on sphere 0 at every step.
struct Collision {
  std::vector<double> fx, fy, fz;
  std::unique_ptr<DemSystem> dem;
};
Collision collide(const std::array<double, 3>& a, bool periodic) {
  ParticleStore s;
  s.push_back(a[0], a[1], a[2], kR, 1);
  s.push_back(a[0] + 2.2 * kR, a[1] + 0.5 * kR, a[2] + 0.1 * kR, kR, 1);
  s.vx[0] = 0.05;
  s.vx[1] = -0.05;
  s.vy[0] = s.vy[1] = 0.11;
  s.wz[0] = 20.0;
  s.wx[1] = -10.0;
  DemSettings set = periodic ? periodic_settings() : DemSettings{};
  set.dt = 1e-6;
  set.check_interval = 0;
  set.skin = 0.05 * kR;      // a thin skin: the lists are rebuilt every few hundred steps
  set.reorder_interval = 1;  // and reordered each time, which carries the history by another path
  Collision c;
  c.dem = std::make_unique<DemSystem>(s, std::vector<MaterialType>{MaterialType{kRho, kY, kNu}}, set);
  c.dem->set_pair(1, 1, frictional());
  for (long k = 0; k < 6000; ++k) {
    c.dem->step();
    c.fx.push_back(c.dem->force_x()[0]);
    c.fy.push_back(c.dem->force_y()[0]);
    c.fz.push_back(c.dem->force_z()[0]);
  }
  return c;
}
}  // namespace

TEST(DemPeriodic, APairAcrossTheFacesFeelsTheForceOfTheSamePairInside) {
  // The same collision inside a large open box, and in the periodic box astride the x face, then astride the
  // corner. The force on sphere 0 agrees at every step, and the spheres leave with the same velocities, spins
  // and separation (through the faces).
  const Collision ref = collide({2e-3, 2e-3, 5e-3}, true);  // inside the box until it has left it
  double peak = 0.0;
  for (std::size_t k = 0; k < ref.fx.size(); ++k) peak = std::max(peak, std::hypot(ref.fx[k], ref.fy[k], ref.fz[k]));
  ASSERT_GT(peak, 1e-4);  // they collided (N)
  for (const auto& start : {std::array<double, 3>{kL - 1.0 * kR, 4e-3, 5e-3},
                            std::array<double, 3>{kL - 1.0 * kR, kL - 0.6 * kR, 5e-3}}) {
    const Collision per = collide(start, true);
    double worst = 0.0;
    for (std::size_t k = 0; k < ref.fx.size(); ++k)
      worst = std::max(worst, std::hypot(per.fx[k] - ref.fx[k], per.fy[k] - ref.fy[k], per.fz[k] - ref.fz[k]));
    std::printf("across the faces at x %g, y %g: largest force difference %.3g of the peak\n", start[0], start[1],
                worst / peak);
    // Round-off: positions near the faces and inside differ in magnitude, and the contact's onset amplifies it.
    EXPECT_LT(worst, 1e-6 * peak) << "start x " << start[0] << " y " << start[1];
    EXPECT_GT(per.dem->neighbour_builds(), 3);
    const auto &p = per.dem->particles(), &q = ref.dem->particles();
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_NEAR(p.vx[i], q.vx[i], 1e-9);  // m/s, of 0.02 to 0.11
      EXPECT_NEAR(p.vy[i], q.vy[i], 1e-9);
      EXPECT_NEAR(p.vz[i], q.vz[i], 1e-9);
      EXPECT_NEAR(p.wx[i], q.wx[i], 1e-9);
      EXPECT_NEAR(p.wz[i], q.wz[i], 1e-9);
    }
    EXPECT_NEAR(folded(p.x[1], p.x[0], kL), q.x[1] - q.x[0], 1e-12);
    EXPECT_NEAR(folded(p.y[1], p.y[0], kL), q.y[1] - q.y[0], 1e-12);
    EXPECT_NEAR(p.z[1] - p.z[0], q.z[1] - q.z[0], 1e-12);
  }
}

namespace {
std::unique_ptr<DemSystem> periodic_settle(int threads, long steps) {
  InsertionRequest r;
  r.region = BoxRegion{{0, 0, 0}, {kL, kL, 12e-3}};
  r.radius = 0.8e-3;
  r.radius_spread = 0.1;
  r.count = 150;
  r.seed = 3;
  r.periodic[0] = r.periodic[1] = true;
  DemSettings set = periodic_settings();
  set.dt = 2e-6;
  set.threads = threads;
  set.reorder_interval = 3;
  auto d = std::make_unique<DemSystem>(insert_random(r), std::vector<MaterialType>{MaterialType{kRho, 5e6, kNu}}, set);
  d->set_pair(1, 1, frictional());
  PlaneWall floor;  // z = 0, normal +z
  d->add_plane(floor);
  d->set_gravity(0, 0, -9.81);
  d->run(steps);
  return d;
}
}  // namespace

TEST(DemPeriodic, InsertionSeesTheImagesAcrossTheFaces) {
  InsertionRequest r;
  r.region = BoxRegion{{0, 0, 0}, {kL, kL, 10e-3}};
  r.radius = 0.8e-3;
  r.packing_fraction = 0.3;
  r.seed = 9;
  r.periodic[0] = r.periodic[1] = true;
  const ParticleStore p = insert_random(r);
  ASSERT_GT(p.size(), 100u);
  long near_face = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_GE(p.x[i], 0.0);
    EXPECT_LT(p.x[i], kL);
    if (p.x[i] < p.radius[i] || p.x[i] > kL - p.radius[i]) ++near_face;  // astride a face: allowed now
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double dx = folded(p.x[i], p.x[j], kL), dy = folded(p.y[i], p.y[j], kL), dz = p.z[i] - p.z[j];
      EXPECT_GE(std::sqrt(dx * dx + dy * dy + dz * dz), p.radius[i] + p.radius[j] - 1e-15) << i << " " << j;
    }
  }
  EXPECT_GT(near_face, 5);
}

TEST(DemPeriodic, SameThreadCountBitwiseAndRestoredBitwise) {
  const long steps = 15000;  // 30 ms: falling and piling onto the floor, through the faces
  const auto a = periodic_settle(2, steps), b = periodic_settle(2, steps), c = periodic_settle(3, steps);
  EXPECT_EQ(a->particles().x, b->particles().x);
  EXPECT_EQ(a->particles().wz, b->particles().wz);
  EXPECT_EQ(a->particles().x, c->particles().x);  // 2 to 8 threads: one block split, one result
  EXPECT_GT(a->contact_count(), 40);  // landing: pair and floor contacts
  EXPECT_GT(a->reorders(), 0);
  // A state saved mid-way continues bitwise.
  const auto first = periodic_settle(2, 6000);
  const DemState saved = first->state();
  auto second = periodic_settle(2, 0);
  second->restore(saved);
  second->run(steps - 6000);
  EXPECT_EQ(a->particles().x, second->particles().x);
  EXPECT_EQ(a->particles().vy, second->particles().vy);
  EXPECT_EQ(a->particles().wx, second->particles().wx);
}

TEST(DemPeriodic, BoxesAndWallsItCannotHonourAreRefused) {
  ParticleStore s;
  s.push_back(1e-3, 1e-3, 1e-3, kR, 1);
  DemSettings narrow = periodic_settings();
  narrow.periodic.hi[1] = 6e-3;  // 3 (2 r + 0.2 r) = 6.6 mm
  try {
    DemSystem dem(s, {MaterialType{kRho, kY, kNu}}, narrow);
    FAIL() << "a 6 mm periodic box of 1 mm spheres was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("along y"), std::string::npos) << what;
    EXPECT_NE(what.find("0.0066"), std::string::npos) << what;
  }
  DemSystem dem(s, {MaterialType{kRho, kY, kNu}}, periodic_settings());
  PlaneWall side;
  side.normal[0] = 1.0;
  side.normal[2] = 0.0;
  EXPECT_THROW(dem.add_plane(side), std::invalid_argument);
  CylinderWall tube;
  tube.radius = 4e-3;
  EXPECT_THROW(dem.add_cylinder(tube), std::invalid_argument);
  PlaneWall floor;
  EXPECT_NO_THROW(dem.add_plane(floor));
}

namespace {
// The bulk solid fraction of a settled bed as bench/periodic_settle/packing.py measures it: the slab from 5 d
// above the floor to 5 d below the surface (the mean centre height of the highest 10 % plus a radius), each
// sphere's exact part in it, over the column [x0, x1) x [y0, y1) (spheres counted by their centres).
double bulk_packing(const ParticleStore& p, double x0, double x1, double y0, double y1) {
  std::vector<double> z(p.z);
  std::sort(z.begin(), z.end());
  const std::size_t top = (z.size() + 9) / 10;
  double mean_top = 0.0, r = p.radius[0];
  for (std::size_t k = z.size() - top; k < z.size(); ++k) mean_top += z[k] / static_cast<double>(top);
  const double lo = 10.0 * r, hi = mean_top + r - 10.0 * r;
  double solid = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.x[i] < x0 || p.x[i] >= x1 || p.y[i] < y0 || p.y[i] >= y1) continue;
    const double R = p.radius[i];
    const double u0 = std::clamp(lo - p.z[i], -R, R), u1 = std::clamp(hi - p.z[i], -R, R);
    const auto F = [&](double u) { return std::numbers::pi * (R * R * u - u * u * u / 3.0); };
    solid += F(u1) - F(u0);
  }
  return solid / ((x1 - x0) * (y1 - y0) * (hi - lo));
}

// 0.5 s of settling (bench/periodic_settle/sinter_settle.toml and sinter_walled.toml): r = 1 mm, Hertz-Mindlin,
// e = 0.5, mu = 0.4, dropped from up to 9 cm onto a floor; a box of side `side`, periodic or walled.
ParticleStore settled(double side, std::int64_t count, bool periodic, std::uint64_t seed) {
  InsertionRequest r;
  r.region = BoxRegion{{0, 0, 1e-3}, {side, side, 91e-3}};
  r.radius = 1e-3;
  r.count = count;
  r.seed = seed;
  r.periodic[0] = r.periodic[1] = periodic;
  DemSettings set;
  set.dt = 2e-6;
  set.threads = 2;
  set.max_impact_speed = 1.4;
  if (periodic) {
    set.periodic.axis[0] = set.periodic.axis[1] = true;
    set.periodic.hi[0] = set.periodic.hi[1] = side;
  }
  DemSystem dem(insert_random(r), {MaterialType{kRho, 5e6, kNu}}, set);
  PairParameters p;
  p.normal = NormalModel::HertzMaterial;
  p.restitution = 0.5;
  p.friction = 0.4;
  dem.set_pair(1, 1, p);
  dem.add_plane(PlaneWall{});
  if (!periodic) {
    for (int a = 0; a < 2; ++a)
      for (double at : {0.0, side}) {
        PlaneWall w;
        w.point[a] = at;
        w.normal[2] = 0.0;
        w.normal[a] = at == 0.0 ? 1.0 : -1.0;
        dem.add_plane(w);
      }
  }
  dem.set_gravity(0, 0, -9.81);
  dem.check_time_step();
  dem.run(250000);
  return dem.particles();
}
}  // namespace

// A periodic bed has no walls to order it: its bulk is the centre of a wide walled box, 4 diameters from every
// side wall (labelled long: about 80 s of settling).
TEST(DemPeriodic, SettledBulkPackingEqualsAWalledBoxCentre) {
  const double periodic = bulk_packing(settled(16e-3, 1500, true, 1), 0.0, 16e-3, 0.0, 16e-3);
  const double walled = bulk_packing(settled(32e-3, 6000, false, 7), 8e-3, 24e-3, 8e-3, 24e-3);
  std::printf("bulk packing: periodic 16 x 16 mm %.4f, walled 32 x 32 mm centre %.4f\n", periodic, walled);
  EXPECT_NEAR(periodic, walled, 0.005);
  // The peer: LIGGGHTS 3.8.0 on the same scene with boundary p p f (bench/periodic_settle/run.sh, 2026-12-23:
  // 0.5944; its own insertion), within the 0.01.
  EXPECT_NEAR(periodic, 0.5944, 0.01);
}
