#pragma once
#include <array>
// Sphere-triangle-mesh contact detection: the closest point of every nearby
// triangle, classified as a face, edge or vertex contact, each mesh feature
// counted once. An edge or vertex contact is kept only where that feature is
// the mesh's closest (the direction to the centre lies in its normal cone)
// and no adjacent face already holds the contact, so a sphere on a flat mesh
// of many triangles feels one contact, as on a plane, wherever it sits.
// Seen from its concave side, a faceted smooth surface (a polygonal cylinder
// from inside) would give two face contacts near a facet edge: face contacts
// whose normals are within 20 degrees are one contact, the deepest.
// Triangles are binned on a uniform grid, so the cost scales with the
// triangles near a particle, not with the mesh.
#include <cstdint>
#include <vector>

#include "sinter/granular/triangle_mesh.hpp"

namespace sinter::granular {

enum class MeshFeature : std::uint8_t { Face, Edge, Vertex };

struct MeshContact {
  std::int32_t feature = 0;   // unique in the mesh: face t, edge T + e, vertex T + E + v
  std::int32_t triangle = 0;  // a triangle holding the feature
  MeshFeature kind = MeshFeature::Face;
  Vec3 point{};               // closest point on the mesh
  Vec3 normal{};              // unit, from the point towards the centre
  double distance = 0.0;      // centre to point
};

// Closest point of triangle (a, b, c) to p; region: 0 face, 1-3 vertices a, b, c,
// 4-6 edges ab, bc, ca.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, int& region);

// A caller's scratch for the finder's bin queries, so that several threads can query one finder at once.
// `seen` marks the triangles already gathered by the current query (its `epoch`): a triangle spanning several
// of the query's bins is taken once, without sorting the candidates. Marks never exceed the epoch (only
// gather writes them); when it wraps they are cleared.
struct MeshQueryScratch {
  std::vector<std::int32_t> candidates;
  std::vector<std::uint32_t> seen;
  std::uint32_t epoch = 0;
};

class MeshContactFinder {
public:
  // bin_size: edge of the binning cells (about the particle diameter + skin).
  MeshContactFinder(const TriangleMesh& mesh, double bin_size);
  // Contacts of a sphere of centre c with every feature closer than `reach` (its radius).
  void find(const Vec3& c, double reach, std::vector<MeshContact>& out) const;
  // The same among given triangles only (sorted ids, e.g. a particle's list kept between neighbour builds).
  void find_among(const Vec3& c, double reach, const std::int32_t* triangles, std::size_t count,
                  std::vector<MeshContact>& out) const { find_among(c, reach, triangles, count, out, raw_); }
  // The same with the caller's scratch: safe from several threads at once.
  void find_among(const Vec3& c, double reach, const std::int32_t* triangles, std::size_t count,
                  std::vector<MeshContact>& out, std::vector<MeshContact>& raw) const;
  // Triangles closer than `reach` to c (sorted ids).
  void triangles_within(const Vec3& c, double reach, std::vector<std::int32_t>& out) const {
    triangles_within(c, reach, out, scratch_);
  }
  // The same with the caller's scratch: safe from several threads at once.
  void triangles_within(const Vec3& c, double reach, std::vector<std::int32_t>& out,
                        MeshQueryScratch& scratch) const;
  const TriangleMesh& mesh() const { return mesh_; }

private:
  const TriangleMesh& mesh_;
  Vec3 lo_{};
  double h_ = 1.0;
  std::int64_t n_[3] = {1, 1, 1};
  std::vector<std::int64_t> bin_off_;
  std::vector<std::int32_t> bin_tri_;
  // Each triangle's plane (unit normal, offset; zero for a degenerate triangle): a centre farther from the
  // plane than the reach is farther from the triangle, found with one dot product instead of its Voronoi regions.
  std::vector<std::array<double, 4>> plane_;
  bool beyond_plane(std::int32_t t, const Vec3& c, double reach) const;
  mutable MeshQueryScratch scratch_;  // not thread-safe: one finder per thread
  mutable std::vector<MeshContact> raw_;
  // The triangles of the bins the box of half-width `reach` around c covers, each once, in bin order.
  void gather(const Vec3& c, double reach, MeshQueryScratch& scratch) const;
};

}  // namespace sinter::granular
