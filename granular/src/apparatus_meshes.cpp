#include "sinter/granular/apparatus_meshes.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace sinter::granular {
namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

struct Builder {
  std::vector<Vec3> v;
  std::vector<std::array<std::int32_t, 3>> t;
  std::int32_t add(const Vec3& p) {
    v.push_back(p);
    return static_cast<std::int32_t>(v.size() - 1);
  }
  void quad(std::int32_t a, std::int32_t b, std::int32_t c, std::int32_t d) {  // a b c d counter-clockwise
    t.push_back({a, b, c});
    t.push_back({a, c, d});
  }
  // A flat rectangle spanned from corner o by u and w, split nu x nw.
  void plate(const Vec3& o, const Vec3& u, const Vec3& w, int nu, int nw) {
    const auto base = static_cast<std::int32_t>(v.size());
    for (int j = 0; j <= nw; ++j)
      for (int i = 0; i <= nu; ++i) {
        const double a = static_cast<double>(i) / nu, b = static_cast<double>(j) / nw;
        add({o[0] + a * u[0] + b * w[0], o[1] + a * u[1] + b * w[1], o[2] + a * u[2] + b * w[2]});
      }
    for (int j = 0; j < nw; ++j)
      for (int i = 0; i < nu; ++i) {
        const std::int32_t p = base + j * (nu + 1) + i;
        quad(p, p + 1, p + nu + 2, p + nu + 1);
      }
  }
  // A z-cylinder wall of radius r from z0 to z1, n around, m along.
  void cylinder(double r, double z0, double z1, int n, int m) {
    const auto base = static_cast<std::int32_t>(v.size());
    for (int j = 0; j <= m; ++j)
      for (int i = 0; i < n; ++i) {
        const double a = kTwoPi * i / n;
        add({r * std::cos(a), r * std::sin(a), z0 + (z1 - z0) * j / m});
      }
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < n; ++i) {
        const std::int32_t p = base + j * n + i, q = base + j * n + (i + 1) % n;
        quad(p, q, q + n, p + n);
      }
  }
  // An annulus (r0 may be 0: a disc) at height z, n around, k rings.
  void annulus(double r0, double r1, double z, int n, int k) {
    const auto base = static_cast<std::int32_t>(v.size());
    const bool disc = r0 <= 0.0;
    if (disc) add({0.0, 0.0, z});
    const int first = disc ? 1 : 0;
    for (int j = first; j <= k; ++j)
      for (int i = 0; i < n; ++i) {
        const double a = kTwoPi * i / n, r = r0 + (r1 - r0) * j / k;
        add({r * std::cos(a), r * std::sin(a), z});
      }
    const std::int32_t ring0 = disc ? base + 1 : base;
    if (disc)
      for (int i = 0; i < n; ++i) t.push_back({base, ring0 + i, ring0 + (i + 1) % n});
    for (int j = 0; j < k - first; ++j)
      for (int i = 0; i < n; ++i) {
        const std::int32_t p = ring0 + j * n + i, q = ring0 + j * n + (i + 1) % n;
        quad(p, q, q + n, p + n);
      }
  }
  TriangleMesh mesh() const { return TriangleMesh(v, t); }
};

void check(const ApparatusGeometry& g) {
  if (!(g.inner_radius > 0.0 && g.outer_radius > g.inner_radius && g.height > 0.0 && g.segments >= 8))
    throw std::invalid_argument("apparatus geometry: need 0 < inner_radius < outer_radius, height > 0, segments >= 8");
  if (g.inner_radius + g.inner_blade_width >= g.outer_radius - g.screw_width)
    throw std::invalid_argument("apparatus geometry: the inner blades reach the screw blades");
}
int cells(double length, double size) { return std::max(1, static_cast<int>(std::ceil(length / size))); }
}  // namespace

TriangleMesh make_inner_cylinder(const ApparatusGeometry& g) {
  check(g);
  Builder b;
  const double seg = kTwoPi * g.inner_radius / g.segments;
  const double z0 = g.platform_height;
  b.cylinder(g.inner_radius, z0, g.height, g.segments, cells(g.height - z0, 4 * seg));
  b.annulus(0.0, g.inner_radius, z0, g.segments, cells(g.inner_radius, 2 * seg));
  for (int k = 0; k < g.inner_blades; ++k) {
    const double a = kTwoPi * k / g.inner_blades;
    const Vec3 o{g.inner_radius * std::cos(a), g.inner_radius * std::sin(a), z0};
    const Vec3 u{g.inner_blade_width * std::cos(a), g.inner_blade_width * std::sin(a), 0.0};
    b.plate(o, u, {0, 0, g.inner_blade_height}, cells(g.inner_blade_width, seg), cells(g.inner_blade_height, seg));
  }
  return b.mesh();
}

TriangleMesh make_closing_disc(const ApparatusGeometry& g) {
  check(g);
  Builder b;
  const double seg = kTwoPi * g.inner_radius / g.segments;
  const double z = g.closing_disc_height, w = g.outer_radius - g.inner_radius;
  b.annulus(g.inner_radius, g.outer_radius, z, g.segments, cells(w, 2 * seg));
  for (int k = 0; k < g.closing_vanes; ++k) {
    const double a = kTwoPi * (k + 0.5) / g.closing_vanes;
    const double gap = 0.5 * (1.0 - g.closing_vane_span) * w;  // clearance to each cylinder
    const double r0 = g.inner_radius + gap, r1 = g.outer_radius - gap;
    const Vec3 o{r0 * std::cos(a), r0 * std::sin(a), z - g.closing_vane_depth};
    const Vec3 u{(r1 - r0) * std::cos(a), (r1 - r0) * std::sin(a), 0.0};
    b.plate(o, u, {0, 0, g.closing_vane_depth}, cells(r1 - r0, seg), cells(g.closing_vane_depth, seg));
  }
  return b.mesh();
}

TriangleMesh make_outer_tube(const ApparatusGeometry& g) {
  check(g);
  Builder b;
  const double seg = kTwoPi * g.outer_radius / g.segments;
  b.cylinder(g.outer_radius, 0.0, g.height, g.segments, cells(g.height, 4 * seg));
  // Helical ribbons: r from R - w to R (a hair inside the wall, so they do not share its edges),
  // z rising by one pitch per turn.
  const double turns = (g.screw_top - g.screw_bottom) / g.screw_pitch;
  const int n = std::max(8, static_cast<int>(std::ceil(turns * g.segments)));
  const double r1 = g.outer_radius * (1.0 - 1e-6), r0 = g.outer_radius - g.screw_width;
  const double hand = g.screw_left_handed ? -1.0 : 1.0;  // the sense in which z rises with the angle
  for (int s = 0; s < g.screw_starts; ++s) {
    const auto base = static_cast<std::int32_t>(b.v.size());
    for (int i = 0; i <= n; ++i) {
      const double f = static_cast<double>(i) / n, a = hand * kTwoPi * (turns * f + static_cast<double>(s) / g.screw_starts);
      const double z = g.screw_bottom + (g.screw_top - g.screw_bottom) * f;
      b.add({r0 * std::cos(a), r0 * std::sin(a), z});
      b.add({r1 * std::cos(a), r1 * std::sin(a), z});
    }
    for (int i = 0; i < n; ++i) {
      const std::int32_t p = base + 2 * i;
      b.quad(p, p + 2, p + 3, p + 1);
    }
  }
  return b.mesh();
}

TriangleMesh make_bottom_disc(const ApparatusGeometry& g) {
  check(g);
  Builder b;
  const double seg = kTwoPi * g.outer_radius / g.segments;
  b.annulus(0.0, g.outer_radius, 0.0, g.segments, cells(g.outer_radius, 2 * seg));
  return b.mesh();
}

}  // namespace sinter::granular
