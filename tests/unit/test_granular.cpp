#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "sinter/granular/particle_csv.hpp"

using namespace sinter::granular;

TEST(ParticleCsv, RoundTripIsExact) {
  ParticleStore p;
  p.push_back(1.0 / 3.0, -2e-3, 5.5e-2, 1e-3, 1);
  p.push_back(0.1, 0.2, 0.3, 1.0000000000000002e-3, 2);
  p.vx[1] = -0.25;
  p.wz[0] = 1e5 / 7.0;
  const auto path = std::filesystem::temp_directory_path() / "sinter_particles_roundtrip.csv";
  write_particles_csv(path.string(), p);
  const ParticleStore q = read_particles_csv(path.string());
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q.x[0], p.x[0]);
  EXPECT_EQ(q.radius[1], p.radius[1]);
  EXPECT_EQ(q.vx[1], -0.25);
  EXPECT_EQ(q.wz[0], p.wz[0]);
  EXPECT_EQ(q.type[1], 2);
  EXPECT_NEAR(q.solid_volume(), 4.0 / 3.0 * std::numbers::pi * (1e-9 + std::pow(p.radius[1], 3)), 1e-24);
  std::filesystem::remove(path);
}

TEST(ParticleCsv, MalformedLineNamesFileAndLine) {
  const auto path = std::filesystem::temp_directory_path() / "sinter_particles_bad.csv";
  {
    std::ofstream out(path);
    out << "x,y,z,vx,vy,vz,wx,wy,wz,radius,type\n0,0,0,0,0,0,0,0,0,1e-3,1\n0,0,zero,0,0,0,0,0,0,1e-3,1\n";
  }
  try {
    read_particles_csv(path.string());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ":3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("column 3"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}
