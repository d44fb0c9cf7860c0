#pragma once
// The half Verlet list of a DEM system: CSR rows, row i listing its partners j > i in increasing order, every
// pair within the sum of radii plus the skin at the build. Beside the slots, contiguous, the contact history
// (tangential spring and rolling torque, 3 each), which a rebuild and a renumbering of the storage carry to the
// pairs still listed; and the positions of the build, from which a sphere's drift is measured.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "sinter/granular/particle_store.hpp"
#include "sinter/granular/periodic_box.hpp"

namespace sinter::granular {

// The cell grid of a build: origin, cell edge and cell count per axis. Cells are at least 2 r_max + skin, grown
// for sparse systems until there are at most 4 n + 64; along a periodic axis a whole number (>= 3) tiles the box.
struct CellGrid {
  double lo[3] = {0.0, 0.0, 0.0};
  double h[3] = {0.0, 0.0, 0.0};
  long dims[3] = {1, 1, 1};
  double length[3] = {0.0, 0.0, 0.0};  // the box along a periodic axis, else 0
  bool periodic[3] = {false, false, false};
  // The cell holding a position (clamped into the grid).
  void cell_of(const double pos[3], long c[3]) const {
    for (int a = 0; a < 3; ++a) c[a] = std::min(dims[a] - 1, static_cast<long>((pos[a] - lo[a]) / h[a]));
  }
};

// A per-particle array put in a new storage order: new index k holds old index order[k] (scratch: reused).
template <class T>
void permute(std::vector<T>& v, const std::vector<std::int32_t>& order, std::vector<T>& scratch) {
  const std::size_t n = order.size();
  scratch.resize(n);
  for (std::size_t k = 0; k < n; ++k) scratch[k] = v[static_cast<std::size_t>(order[k])];
  std::copy(scratch.begin(), scratch.end(), v.begin());
}

// Runs f(0) .. f(parts - 1) in any order, on any thread (the callers join their parts' results in part order).
using PartRunner = std::function<void(const std::function<void(std::size_t)>& f, std::size_t parts)>;

class NeighbourList {
public:
  // The grid for the particles' current positions (finite; wrapped into a periodic box). `cell_too_small`:
  // set when a periodic axis cannot hold 3 cells of 2 r_max + skin (the system refuses such a box).
  static CellGrid grid(const ParticleStore& p, const PeriodicBox& box, double skin, bool& cell_too_small);
  // The list of the current positions on `g`, each pair listed in the last list keeping its history; the
  // positions become the build positions. In `parts` particle ranges run by `run`, joined in order: the list
  // is that of the serial loop. `rigid` (per particle, or null): pairs of two rigid particles (parts of one
  // driven body, whose mutual forces act on nothing) are not listed.
  void build(const ParticleStore& p, const CellGrid& g, double skin, std::size_t parts, const PartRunner& run,
             const std::uint8_t* rigid = nullptr);
  // After the storage was permuted (new index k holds old index order[k]; rank is the inverse): the list and
  // its history in the new numbering, rows sorted, and the build positions permuted alike.
  void renumber(const std::vector<std::int32_t>& order, const std::vector<std::int32_t>& rank);
  // live from the history: a slot whose spring or torque is non-zero.
  void derive_live(std::size_t parts, const PartRunner& run);
  // The nearest image of each slot's partner from the build positions (periodic axes; cleared without): within
  // the list's cut-off, under a third of the box, only one image is, so it is the one the build found.
  void derive_images(const PeriodicBox& box);
  bool empty() const { return offset.empty(); }
  void clear() { offset.clear(); }  // the next step builds a new list

  std::vector<std::int64_t> offset;   // n + 1 row starts; empty before the first build
  std::vector<std::int32_t> partner;  // per slot
  std::vector<double> shear, roll;    // 3 per slot
  std::vector<std::uint8_t> live;     // per slot: its history may be non-zero (derived, not state)
  // With periodic axes, 3 per slot: the shift of the partner's image, added to x_i - x_j (0 or -+ the box's
  // length). Fixed from one build to the next: no sphere moves half a skin in between. Empty without.
  std::vector<double> image;
  std::vector<double> x0, y0, z0;     // positions at the last build

private:
  // The cell list of a build (work arrays, reused): particles sorted by cell (in increasing index within a
  // cell), with their x, y, z, r packed in that order; and each particle range's rows.
  std::vector<std::int64_t> cell_start_;
  std::vector<std::int32_t> cell_members_, cell_id_;
  std::vector<double> cell_xyzr_;
  std::vector<std::vector<std::int32_t>> rows_;
};

}  // namespace sinter::granular
