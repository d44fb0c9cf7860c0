#pragma once
// Triangle-mesh walls: geometry and topology. Vertices are welded so that
// triangles sharing an edge or a vertex share its id; every contact feature
// (face, edge, vertex) then has one id in the whole mesh, which is what lets
// a sphere touching several triangles at a shared edge or vertex be counted
// once (mesh_contact.hpp).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace sinter::granular {

using Vec3 = std::array<double, 3>;

struct MeshTransform {
  double scale = 1.0;                     // applied first (STL in mm: 1e-3)
  Vec3 rotation_axis = {0, 0, 1};         // then a rotation about this axis (through the origin)
  double rotation_angle = 0.0;            // rad
  Vec3 offset = {0, 0, 0};                // then a translation, m
};

class TriangleMesh {
public:
  TriangleMesh() = default;
  // Welds vertices closer than `weld_tolerance` (relative to the bounding-box diagonal), drops
  // degenerate (zero-area) triangles and builds the edge and vertex topology.
  TriangleMesh(const std::vector<Vec3>& vertices, const std::vector<std::array<std::int32_t, 3>>& triangles,
               double weld_tolerance = 1e-9);

  std::size_t triangle_count() const { return tri_.size(); }
  std::size_t vertex_count() const { return v_.size(); }
  std::size_t edge_count() const { return edge_v_.size(); }
  // Feature ids: faces 0..T-1, edges T..T+E-1, vertices T+E..T+E+V-1.
  std::size_t feature_count() const { return tri_.size() + edge_v_.size() + v_.size(); }

  const Vec3& vertex(std::size_t i) const { return v_[i]; }
  const std::array<std::int32_t, 3>& triangle(std::size_t t) const { return tri_[t]; }
  // Edges of triangle t: edge k joins corners k and (k+1)%3.
  const std::array<std::int32_t, 3>& triangle_edges(std::size_t t) const { return tri_edge_[t]; }
  const Vec3& normal(std::size_t t) const { return normal_[t]; }  // unit, right-handed from the corner order
  double area(std::size_t t) const { return area_[t]; }
  const std::array<std::int32_t, 2>& edge_vertices(std::size_t e) const { return edge_v_[e]; }
  // Triangles of edge e (CSR: one on a boundary edge, two on a manifold edge, more where
  // parts meet), and for each the unit vector in that triangle's plane, perpendicular to the
  // edge, pointing into the triangle.
  std::size_t edge_triangle_begin(std::size_t e) const { return static_cast<std::size_t>(etri_off_[e]); }
  std::size_t edge_triangle_end(std::size_t e) const { return static_cast<std::size_t>(etri_off_[e + 1]); }
  std::int32_t edge_triangle(std::size_t k) const { return etri_[k]; }
  const Vec3& edge_inward(std::size_t k) const { return etri_in_[k]; }
  // Edges incident to vertex v (CSR).
  std::size_t vertex_edge_begin(std::size_t v) const { return static_cast<std::size_t>(vedge_off_[v]); }
  std::size_t vertex_edge_end(std::size_t v) const { return static_cast<std::size_t>(vedge_off_[v + 1]); }
  std::int32_t vertex_edge(std::size_t k) const { return vedge_[k]; }

  Vec3 lo() const { return lo_; }
  Vec3 hi() const { return hi_; }
  double total_area() const;
  void transform(const MeshTransform& t);  // rebuilds normals and bounds

private:
  void build_topology();
  void update_geometry();
  std::vector<Vec3> v_;
  std::vector<std::array<std::int32_t, 3>> tri_, tri_edge_;
  std::vector<Vec3> normal_;
  std::vector<double> area_;
  std::vector<std::array<std::int32_t, 2>> edge_v_;
  std::vector<std::int32_t> etri_off_, etri_;
  std::vector<Vec3> etri_in_;
  std::vector<std::int32_t> vedge_off_, vedge_;
  Vec3 lo_{0, 0, 0}, hi_{0, 0, 0};
};

// STL, ASCII or binary (detected from the content, not the name). Throws
// std::runtime_error naming the file (and line for ASCII) on malformed input.
TriangleMesh read_stl(const std::string& path, const MeshTransform& t = {});
void write_stl_ascii(const std::string& path, const TriangleMesh& m, const std::string& name = "sinter");
void write_stl_binary(const std::string& path, const TriangleMesh& m);

}  // namespace sinter::granular
