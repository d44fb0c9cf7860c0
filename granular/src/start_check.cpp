#include "sinter/granular/start_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <unordered_map>

namespace sinter::granular {
namespace {
struct CellHash {
  std::size_t operator()(const std::array<double, 3>& c) const noexcept {
    std::size_t h = 1469598103934665603ULL;
    for (const double v : c) h = (h ^ std::hash<double>{}(v)) * 1099511628211ULL;
    return h;
  }
};

std::string num(double v) {
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}
}  // namespace

std::vector<StartProblem> check_start_positions(const ParticleStore& p, const std::vector<PlaneWall>& planes,
                                                const std::vector<std::string>& plane_names,
                                                const std::vector<CylinderWall>& cylinders,
                                                const std::vector<std::string>& cylinder_names,
                                                double f, std::size_t max_reported, std::size_t& total,
                                                const PeriodicBox& periodic) {
  std::vector<StartProblem> out;
  total = 0;
  const auto report = [&](std::size_t i, std::string what) {
    ++total;
    if (out.size() < max_reported) out.push_back({i, std::move(what)});
  };
  const std::size_t n = p.size();
  if (n == 0) return out;
  double rmax = 0.0, lo[3] = {p.x[0], p.y[0], p.z[0]};
  for (std::size_t i = 0; i < n; ++i) {
    rmax = std::max(rmax, p.radius[i]);
    lo[0] = std::min(lo[0], p.x[i]);
    lo[1] = std::min(lo[1], p.y[i]);
    lo[2] = std::min(lo[2], p.z[i]);
  }
  // Pairs: a hash grid of cells of the largest diameter. Cell coordinates stay doubles, so a far-flung sphere
  // cannot overflow them (beyond 2^53 cells neighbours share a cell: more candidates, none missed that matter).
  // Along a periodic axis: centres folded into the box, cells tiling it (at least 3, each at least h), the
  // cells either side of the faces neighbours, and distances to the nearest image.
  const double h = 2.0 * rmax;
  double hc[3] = {h, h, h}, ncell[3] = {0.0, 0.0, 0.0}, len[3] = {0.0, 0.0, 0.0};
  for (int a = 0; a < 3; ++a) {
    if (!periodic.axis[a]) continue;
    len[a] = periodic.length(a);
    lo[a] = periodic.lo[a];
    ncell[a] = std::max(3.0, std::floor(len[a] / h));
    hc[a] = len[a] / ncell[a];
  }
  const auto folded = [&](std::size_t i, int a) {
    const double v = a == 0 ? p.x[i] : a == 1 ? p.y[i] : p.z[i];
    if (!periodic.axis[a]) return v;
    return v - len[a] * std::floor((v - lo[a]) / len[a]);
  };
  std::unordered_map<std::array<double, 3>, std::vector<std::uint32_t>, CellHash> grid;
  grid.reserve(n);
  const auto cell = [&](std::size_t i) {
    std::array<double, 3> c{};
    for (int a = 0; a < 3; ++a) {
      c[a] = std::floor((folded(i, a) - lo[a]) / hc[a]);
      if (periodic.axis[a]) c[a] = std::min(c[a], ncell[a] - 1.0);
    }
    return c;
  };
  const auto wrap_cell = [&](std::array<double, 3> c) {
    for (int a = 0; a < 3; ++a)
      if (periodic.axis[a]) c[a] = c[a] < 0.0 ? c[a] + ncell[a] : c[a] >= ncell[a] ? c[a] - ncell[a] : c[a];
    return c;
  };
  const auto nearest = [&](double d, int a) { return periodic.axis[a] ? d - len[a] * std::round(d / len[a]) : d; };
  for (std::size_t i = 0; i < n; ++i) grid[cell(i)].push_back(static_cast<std::uint32_t>(i));
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = cell(i);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(wrap_cell({c[0] + dx, c[1] + dy, c[2] + dz}));
          if (it == grid.end()) continue;
          for (const std::uint32_t j : it->second) {
            if (j >= i) continue;  // each pair once, reported at the later particle
            const double ex = nearest(p.x[i] - p.x[j], 0), ey = nearest(p.y[i] - p.y[j], 1),
                         ez = nearest(p.z[i] - p.z[j], 2);
            const double d = std::sqrt(ex * ex + ey * ey + ez * ez);
            const double overlap = p.radius[i] + p.radius[j] - d;
            if (overlap > f * std::min(p.radius[i], p.radius[j]))
              report(i, "overlaps particle " + std::to_string(j) + " by " + num(overlap) + " m" +
                            (d <= 1e-9 * rmax ? " (coincident centres)" : ""));
          }
        }
  }
  // Walls: the signed distance from the wall's surface into the domain, as the contact law takes it.
  for (std::size_t i = 0; i < n; ++i) {
    const double r = p.radius[i];
    for (std::size_t w = 0; w < planes.size(); ++w) {
      const double s = planes[w].contact(p.x[i], p.y[i], p.z[i]).distance;
      if (s >= 1e300) continue;  // off a finite disc
      if (r - s > f * r)
        report(i, (s < 0.0 ? "is " + num(-s) + " m behind wall '" : "overlaps wall '") + plane_names.at(w) +
                      "' (" + (s < 0.0 ? "outside the domain" : "by " + num(r - s) + " m") + ")");
    }
    for (std::size_t w = 0; w < cylinders.size(); ++w) {
      const CylinderWall& cw = cylinders[w];
      if (p.z[i] < cw.z_min || p.z[i] > cw.z_max) continue;
      // cw.contact()'s distance by hypot: a far-flung centre (1e300 m, a bad input) gets a finite one to report.
      const double rho = std::hypot(p.x[i] - cw.centre[0], p.y[i] - cw.centre[1]);
      const double s = cw.inside ? cw.radius - rho : rho - cw.radius;
      if (r - s > f * r)
        report(i, (s < 0.0 ? "is " + num(-s) + " m " + (cw.inside ? "outside" : "inside") + " cylinder wall '"
                           : "overlaps cylinder wall '") + cylinder_names.at(w) + "'" +
                      (s < 0.0 ? "" : " by " + num(r - s) + " m"));
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const StartProblem& a, const StartProblem& b) { return a.particle < b.particle; });
  return out;
}

}  // namespace sinter::granular
