#pragma once
// Starting positions a run cannot start from: two spheres overlapping by more than max_overlap_fraction of
// the smaller radius (coincident centres among them), or a sphere overlapping an analytic wall by as much
// (on its wrong side, outside the container). The engine would stop on them at its first health check with a
// time-step diagnosis; they are input errors, reported before anything runs, with the particles named.
// Mesh walls are not checked here (the insertion keeps clear of them; a listed particle inside a mesh part
// stops at the first check).
#include <cstddef>
#include <string>
#include <vector>

#include "sinter/granular/particle_store.hpp"
#include "sinter/granular/periodic_box.hpp"
#include "sinter/granular/walls.hpp"

namespace sinter::granular {

struct StartProblem {
  std::size_t particle = 0;  // index in the store (the order particles were given)
  std::string what;          // "overlaps particle 3 by 2e-3 m (coincident centres)", "is 5e-3 m behind wall ..."
};

// Every problem (at most `max_reported`, and their total count in `total`), in particle order. With a periodic
// box, pairs are checked through its faces as well (nearest image).
std::vector<StartProblem> check_start_positions(const ParticleStore& p, const std::vector<PlaneWall>& planes,
                                                const std::vector<std::string>& plane_names,
                                                const std::vector<CylinderWall>& cylinders,
                                                const std::vector<std::string>& cylinder_names,
                                                double max_overlap_fraction, std::size_t max_reported,
                                                std::size_t& total, const PeriodicBox& periodic = {});

}  // namespace sinter::granular
