#include "sinter/granular/particle_csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace sinter::granular {
namespace {
// SI units in the header, as every output; a file without them (written by hand, or by an older sinter) is
// read the same.
constexpr std::string_view kHeader =
    "x[m],y[m],z[m],vx[m/s],vy[m/s],vz[m/s],wx[rad/s],wy[rad/s],wz[rad/s],radius[m],type[-]";
constexpr std::string_view kHeaderWithoutUnits = "x,y,z,vx,vy,vz,wx,wy,wz,radius,type";

[[noreturn]] void fail(const std::string& path, std::size_t line, const std::string& what) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
}
}  // namespace

ParticleStore read_particles_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open particle file");
  std::string line;
  std::size_t lineno = 0;
  const std::string expected =
      "header '" + std::string(kHeader) + "' (or without the units: '" + std::string(kHeaderWithoutUnits) + "')";
  if (!std::getline(in, line)) fail(path, 1, "empty file, expected " + expected);
  ++lineno;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != kHeader && line != kHeaderWithoutUnits) fail(path, 1, "expected " + expected + ", got '" + line + "'");
  ParticleStore p;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    double v[10];
    std::size_t pos = 0;
    for (int c = 0; c < 11; ++c) {
      const std::size_t end = line.find(',', pos);
      const std::string_view field = std::string_view(line).substr(pos, end == std::string::npos ? std::string::npos : end - pos);
      if ((c < 10) != (end != std::string::npos))
        fail(path, lineno, "expected 11 comma-separated columns");
      if (c < 10) {
        auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v[c]);
        if (ec != std::errc() || ptr != field.data() + field.size())
          fail(path, lineno, "column " + std::to_string(c + 1) + " ('" + std::string(field) + "') is not a number");
        if (!std::isfinite(v[c]))  // from_chars reads "nan" and "inf"
          fail(path, lineno, "column " + std::to_string(c + 1) + " ('" + std::string(field) + "') is not finite");
      } else {
        std::int32_t t = 0;
        auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), t);
        if (ec != std::errc() || ptr != field.data() + field.size() || t < 1)
          fail(path, lineno, "column 11 (type) must be an integer >= 1, got '" + std::string(field) + "'");
        if (!(v[9] > 0.0)) fail(path, lineno, "radius must be positive");
        p.push_back(v[0], v[1], v[2], v[9], t);
        p.vx.back() = v[3]; p.vy.back() = v[4]; p.vz.back() = v[5];
        p.wx.back() = v[6]; p.wy.back() = v[7]; p.wz.back() = v[8];
      }
      pos = end + 1;
    }
  }
  return p;
}

// Shortest round-trip form (std::to_chars): reading the file back gives the
// same doubles bit for bit, several times faster than printf's %.17g.
void write_particles_csv(const std::string& path, const ParticleStore& p) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write particle file");
  out << kHeader << '\n';
  std::string text;
  text.reserve(64 * 1024 + 512);
  char buf[32];
  auto put = [&](double v) {
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    text.append(buf, r.ptr);
    text.push_back(',');
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (double v : {p.x[i], p.y[i], p.z[i], p.vx[i], p.vy[i], p.vz[i], p.wx[i], p.wy[i], p.wz[i], p.radius[i]}) put(v);
    const auto r = std::to_chars(buf, buf + sizeof buf, p.type[i]);
    text.append(buf, r.ptr);
    text.push_back('\n');
    if (text.size() >= 64 * 1024) {
      out << text;
      text.clear();
    }
  }
  out << text;
  out.close();  // a failed last flush shows here, not in the destructor
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace sinter::granular
