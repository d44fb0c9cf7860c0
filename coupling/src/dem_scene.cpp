#include "sinter/coupling/dem_scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "sinter/coupling/choices.hpp"
#include "sinter/coupling/xct/threshold.hpp"
#include "sinter/granular/apparatus_meshes.hpp"
#include "sinter/granular/insertion.hpp"
#include "sinter/granular/mesh_contact.hpp"
#include "sinter/granular/particle_csv.hpp"
#include "sinter/granular/start_check.hpp"

namespace sinter::coupling {

namespace {
// The scene's model tables: each choice's name with what it selects, read by make_dem_scene and listed by
// the schema (an unknown name is refused, never a default).
const Choices<granular::RollingModel>& rolling_models() {
  static const Choices<granular::RollingModel> c{{"none", granular::RollingModel::None},
                                                 {"cdt", granular::RollingModel::CDT},
                                                 {"epsd2", granular::RollingModel::EPSD2}};
  return c;
}

std::vector<ParameterSpec> pair_common() {
  return {text("a", std::nullopt, "first material type ([granular.types.*] name)"),
          text("b", std::nullopt, "second material type; the pair applies to both orders"),
          number("friction", 0.5, "", "sliding friction coefficient mu").at_least(0.0),
          text("rolling", "none", "rolling friction model").one_of(rolling_models().names()),
          number("rolling_friction", 0.0, "", "rolling friction coefficient mu_r").at_least(0.0),
          number("cohesion_energy_density", 0.0, "J/m^3", "SJKR cohesion kappa: F = -kappa A n").range(0.0, 1e9),
          boolean("tangential_reduce", false,
                  "true: the friction and rolling caps use |F_n| with the SJKR pull added (LIGGGHTS' "
                  "tangential_reduce on); false (LIGGGHTS 3.8.0's default): the contact's elastic + viscous force only"),
          boolean("tangential", true, "tangential (Mindlin) force with history; false: frictionless")};
}
std::vector<ParameterSpec> stiffness_form(const char* kn_unit, const char* gn_unit) {
  auto v = pair_common();
  v.push_back(number("kn", std::nullopt, kn_unit, "normal stiffness constant").above(0.0));
  v.push_back(number("kt", std::nullopt, kn_unit, "tangential stiffness constant").at_least(0.0));
  v.push_back(number("gn", std::nullopt, gn_unit, "normal damping constant").at_least(0.0));
  v.push_back(number("gt", std::nullopt, gn_unit, "tangential damping constant").at_least(0.0));
  return v;
}

// The contact registry: a normal model's law (contact_law.hpp), its parameters and how they are read.
struct NormalModelEntry {
  granular::NormalModel model;
  const char* description;
  std::vector<ParameterSpec> (*parameters)();
  void (*read)(const ParameterView& p, granular::PairParameters& q);
};
void read_stiffness_form(const ParameterView& p, granular::PairParameters& q) {
  q.kn = p.number("kn"); q.kt = p.number("kt"); q.gn = p.number("gn"); q.gt = p.number("gt");
}
const Choices<NormalModelEntry>& normal_models() {
  static const Choices<NormalModelEntry> c{
      {"hertz",
       {granular::NormalModel::HertzMaterial,
        "Hertz-Mindlin from material properties (Y, nu of the types, e), as LIGGGHTS' hertz.",
        [] {
          auto v = pair_common();
          v.push_back(number("restitution", 0.5, "", "coefficient of restitution e").range(0.0, 1.0).above(0.0));
          return v;
        },
        [](const ParameterView& p, granular::PairParameters& q) { q.restitution = p.number("restitution"); }}},
      {"hertz/stiffness",
       {granular::NormalModel::HertzStiffness, "LIGGGHTS' hertz/stiffness: k = kn sqrt(R* d), g = gn m* sqrt(R* d).",
        [] { return stiffness_form("N/m^2", "1/(m s)"); }, read_stiffness_form}},
      {"hertz/paper",
       {granular::NormalModel::HertzPaper, "The paper's printed form: F = kn d^1.5 - gn v d^0.25 (and t).",
        [] { return stiffness_form("N/m^1.5", "kg/(m^0.25 s)"); }, read_stiffness_form}},
  };
  return c;
}

const Choices<granular::TriangleMesh (*)(const granular::ApparatusGeometry&)>& apparatus_parts() {
  static const Choices<granular::TriangleMesh (*)(const granular::ApparatusGeometry&)> c{
      {"inner_cylinder", granular::make_inner_cylinder}, {"closing_disc", granular::make_closing_disc},
      {"outer_tube", granular::make_outer_tube}, {"bottom_disc", granular::make_bottom_disc}};
  return c;
}

const Choices<bool>& screw_handedness() {  // true: left-handed
  static const Choices<bool> c{{"right", false}, {"left", true}};
  return c;
}

std::vector<ParameterSpec> wall_common() { return {text("type", std::nullopt, "material type of the wall")}; }
std::vector<ParameterSpec> plane_parameters() {
  auto plane = wall_common();
  for (const char* k : {"point_x", "point_y", "point_z"}) plane.push_back(number(k, 0.0, "m", "a point of the plane"));
  plane.push_back(number("normal_x", 0.0, "", "normal (into the granular domain), x"));
  plane.push_back(number("normal_y", 0.0, "", "normal, y"));
  plane.push_back(number("normal_z", 1.0, "", "normal, z"));
  for (const char* k : {"velocity_x", "velocity_y", "velocity_z"}) plane.push_back(number(k, 0.0, "m/s", "translation velocity"));
  plane.push_back(number("extent", 0.0, "m", "radius of a finite disc about the point; 0 = infinite plane").at_least(0.0));
  return plane;
}
std::vector<ParameterSpec> cylinder_parameters() {
  auto cyl = wall_common();
  cyl.push_back(number("centre_x", 0.0, "m", "axis position x (axis along z)"));
  cyl.push_back(number("centre_y", 0.0, "m", "axis position y"));
  cyl.push_back(number("radius", std::nullopt, "m", "cylinder radius").above(0.0));
  cyl.push_back(boolean("inside", true, "particles inside the cylinder"));
  cyl.push_back(number("omega_z", 0.0, "rad/s", "rotation about +z"));
  cyl.push_back(number("z_min", -1e30, "m", "lower end"));
  cyl.push_back(number("z_max", 1e30, "m", "upper end"));
  return cyl;
}
std::vector<ParameterSpec> apparatus_parameters() {
  const granular::ApparatusGeometry g;
  auto part = wall_common();
  part.push_back(text("part", std::nullopt, "which part of the printer").one_of(apparatus_parts().names()));
  part.push_back(number("inner_radius", g.inner_radius, "m", "(A) inner cylinder radius (paper: 65 mm diameter)")
                     .above(0.0).at_most(1.0));
  part.push_back(number("outer_radius", g.outer_radius, "m", "(C) outer tube radius (paper: 120 mm diameter)")
                     .above(0.0).at_most(1.0));
  part.push_back(number("height", g.height, "m", "container height (at most 1 m: the printer's is 50 mm)")
                     .above(0.0).at_most(1.0));
  part.push_back(integer("segments", g.segments, "facets around a circle").range(8, 4096));
  part.push_back(integer("inner_blades", g.inner_blades, "(A) radial blades at the platform").range(0, 64));
  part.push_back(number("inner_blade_width", g.inner_blade_width, "m", "(A) radial extent of the blades").above(0.0));
  part.push_back(number("inner_blade_height", g.inner_blade_height, "m", "(A) blade height above the platform").above(0.0));
  part.push_back(number("platform_height", g.platform_height, "m", "(A) initial platform height above the bottom").at_least(0.0));
  part.push_back(number("closing_disc_height", g.closing_disc_height, "m", "(B) initial height of the closing disc").above(0.0));
  part.push_back(integer("closing_vanes", g.closing_vanes, "(B) vanes below the disc").range(0, 64));
  part.push_back(number("closing_vane_depth", g.closing_vane_depth, "m", "(B) vane depth").above(0.0));
  part.push_back(number("closing_vane_span", g.closing_vane_span, "", "(B) fraction of the gap between the cylinders "
                        "the vanes cover (centred)").range(0.0, 1.0).above(0.0));
  part.push_back(integer("screw_starts", g.screw_starts, "(C) helical blades").range(0, 16));
  part.push_back(number("screw_width", g.screw_width, "m", "(C) radial extent of the screw blades").above(0.0));
  part.push_back(number("screw_pitch", g.screw_pitch, "m", "(C) rise per turn").above(0.0));
  part.push_back(number("screw_bottom", g.screw_bottom, "m", "(C) lowest point of the blades").at_least(0.0));
  part.push_back(number("screw_top", g.screw_top, "m", "(C) highest point of the blades").above(0.0));
  part.push_back(text("screw_handedness", "right", "(C) right: the blades rise counter-clockwise seen from above, so a "
                      "clockwise-turning tube lifts the powder on them; left: they rise clockwise, so it conveys powder down")
                     .one_of(screw_handedness().names()));
  return part;
}
std::vector<ParameterSpec> stl_parameters() {
  auto stl = wall_common();
  stl.push_back(text("file", std::nullopt, "ASCII or binary STL, relative to the scene"));
  stl.push_back(number("scale", 1.0, "", "applied first (1e-3 for a CAD file in mm)").above(0.0));
  for (const char* k : {"rotation_axis_x", "rotation_axis_y"}) stl.push_back(number(k, 0.0, "", "rotation axis"));
  stl.push_back(number("rotation_axis_z", 1.0, "", "rotation axis, z"));
  stl.push_back(number("rotation_angle", 0.0, "rad", "then a rotation about that axis"));
  for (const char* k : {"offset_x", "offset_y", "offset_z"}) stl.push_back(number(k, 0.0, "m", "then a translation"));
  for (const char* k : {"axis_point_x", "axis_point_y", "axis_point_z"})
    stl.push_back(number(k, 0.0, "m", "a point of the axis the part's rotations turn about"));
  for (const char* k : {"axis_x", "axis_y"}) stl.push_back(number(k, 0.0, "", "the part's rotation axis"));
  stl.push_back(number("axis_z", 1.0, "", "the part's rotation axis, z"));
  return stl;
}

// The wall registry: a wall model's kind in the engine, its description and its parameters.
struct WallModelEntry {
  DemWallInfo::Kind kind;
  const char* description;
  std::vector<ParameterSpec> (*parameters)();
};
const Choices<WallModelEntry>& wall_models() {
  static const Choices<WallModelEntry> c{
      {"plane", {DemWallInfo::Kind::Plane, "An infinite plane, static or translating.", plane_parameters}},
      {"cylinder", {DemWallInfo::Kind::Cylinder, "A z-aligned cylinder, static or rotating about its axis.",
                    cylinder_parameters}},
      {"apparatus", {DemWallInfo::Kind::Mesh,
                     "A part of the printer as a procedural triangle mesh (docs/printer.md); moves in [granular.moves.*].",
                     apparatus_parameters}},
      {"stl", {DemWallInfo::Kind::Mesh, "A triangle-mesh wall from an STL file; moves in [granular.moves.*].",
               stl_parameters}},
  };
  return c;
}

const Choices<granular::MotionKind>& motions() {
  static const Choices<granular::MotionKind> c{{"translate", granular::MotionKind::Translation},
                                               {"rotate", granular::MotionKind::Rotation},
                                               {"oscillate", granular::MotionKind::OscillatingRotation},
                                               {"shake", granular::MotionKind::Shaking}};
  return c;
}

const Choices<granular::MoveEnd>& move_ends() {
  static const Choices<granular::MoveEnd> c{{"time", granular::MoveEnd::Duration},
                                            {"coverage", granular::MoveEnd::Coverage},
                                            {"torque", granular::MoveEnd::Torque},
                                            {"force", granular::MoveEnd::Force}};
  return c;
}

template <class T>
std::vector<ModelDescription> describe(const Choices<T>& table) {
  std::vector<ModelDescription> out;
  for (const auto& name : table.names()) {
    const auto& e = table.at(name, name);
    out.push_back({name, e.description, e.parameters()});
  }
  return out;
}
}  // namespace

std::vector<ModelDescription> dem_registry_models(const std::string& registry) {
  if (registry == "contact") return describe(normal_models());
  if (registry == "wall") return describe(wall_models());
  throw std::invalid_argument("unknown registry '" + registry + "'");
}

const FileSchema& dem_schema() {
  static const FileSchema s = [] {
    FileSchema f;
    f.name = "dem";
    f.tables = {
        {"scene", "What the scene is.", {text("name", "", "free-form name"), text("description", "", "free-form")}},
        {"granular", "A DEM run.",
         {number("dt", std::nullopt, "s", "time step").above(0.0),
          number("time", std::nullopt, "s", "simulated time").above(0.0),
          number("skin", 0.0, "m", "Verlet skin; 0 = 0.2 x largest radius").at_least(0.0),
          integer("threads", 1, "threads of the step (a persistent team); the result depends only on the count and is the same for 2 to 8; 2 threads measured 1.3-1.5x on 20,736 spheres, 1.03x on 1,272 (docs/dem.md)").range(1, 1024),
          integer("reorder_interval", 10,
                  "sort the particle storage along a Morton curve every this many neighbour builds (0 = never); "
                  "outputs stay in input order").range(0, 1000000),
          boolean("mesh_lists_alone", true,
                  "a moving mesh wall that drifted half a skin rebuilds only its own particle list; false: every "
                  "such drift forces a full neighbour build (the forces are the same, docs/dem.md)"),
          number("frictionless_until", 0.0, "s",
                 "every pair slides and rolls without friction before this time, with its own after: a denser fill "
                 "(frictionless spheres pour towards random close packing; docs/deposition.md); 0 = never").at_least(0.0),
          number("max_impact_speed", 1.0, "m/s", "largest expected impact speed, for the stability check").above(0.0),
          boolean("check_time_step", true, "refuse a dt above the safe step"),
          number("max_overlap_fraction", 0.2, "", "stop with a diagnosis above this overlap / radius").above(0.0),
          number("runaway_speed_factor", 10.0, "",
                 "stop with a diagnosis when a sphere moves faster than this many times the fastest speed the scene "
                 "accounts for (max_impact_speed, walls, free fall, initial speeds); 0 = off").at_least(0.0),
          integer("check_interval", 100,
                  "steps between the blow-up checks (non-finite values, overlap, runaway speed, kinetic-energy jump "
                  "since the last of these); every output, snapshot and checkpoint is checked as well; 0 = only "
                  "those, without the kinetic-energy jump")
              .range(0, 100000000),
          number("output_interval", 1e-3, "s", "timeseries interval").above(0.0),
          number("snapshot_interval", 0.0, "s", "HDF5 particle snapshot interval, 0 = final only").at_least(0.0),
          number("checkpoint_interval", 0.0, "s", "checkpoint interval, 0 = none").at_least(0.0),
          text("particles_file", "", "CSV x,y,z,vx,vy,vz,wx,wy,wz,radius,type in SI units, the header with or without [m], [m/s], [rad/s] (as sinter writes it); relative to the scene"),
          rows("particles", 11, "SI", "particles listed in the scene: [x, y, z, vx, vy, vz, wx, wy, wz, radius, type]")}},
        {"granular.gravity", "Gravity; its z component may change at given times (+1 g, 0 g, -1 g).",
         {number("x", 0.0, "m/s^2", "x component"), number("y", 0.0, "m/s^2", "y component"),
          number("z", -9.81, "m/s^2", "z component at the start"),
          curve("z_changes", Table2{}, "s, m/s^2", "[[time, g_z], ...]: from each time on, g_z takes the value")}},
        {"granular.periodic",
         "Periodic boundaries along x and/or y (docs/dem.md): the box repeats, spheres leave through one face and "
         "enter through the other, pairs interact across the faces. Along a periodic axis the box is at least 3 "
         "(2 r_max + skin) long; cylinder and mesh walls, finite discs, planes with a normal component along a "
         "periodic axis and [granular.analysis] (its Voronoi cells do not see the images) cannot be used with it; "
         "[granular.insert] then fills the box along that axis.",
         {boolean("x", true, "periodic along x"), boolean("y", true, "periodic along y"),
          number("x_min", 0.0, "m", "box along x"), number("x_max", 0.0, "m", "box along x"),
          number("y_min", 0.0, "m", "box along y"), number("y_max", 0.0, "m", "box along y")},
         "", "", true},
        {"granular.insert", "Sequential random insertion into a box (the paper's sequential generation).",
         {number("x_min", std::nullopt, "m", "box"), number("x_max", std::nullopt, "m", "box"),
          number("y_min", std::nullopt, "m", "box"), number("y_max", std::nullopt, "m", "box"),
          number("z_min", std::nullopt, "m", "box"), number("z_max", std::nullopt, "m", "box"),
          number("radius", std::nullopt, "m", "mean radius").above(0.0),
          number("radius_spread", 0.0, "", "relative half-width of a uniform radius distribution").range(0.0, 0.9),
          integer("count", 0, "number of spheres (0: use packing_fraction)").at_least(0),
          number("packing_fraction", 0.0, "", "target solid fraction of the box").range(0.0, 0.5),
          integer("seed", 1, "random seed").at_least(0),
          text("type", std::nullopt, "material type of the inserted spheres"),
          number("velocity_z", 0.0, "m/s", "initial vertical velocity"),
          number("r_min", 0.0, "m", "annulus: centres at least this far (+ radius) from the axis").at_least(0.0),
          number("r_max", 0.0, "m", "annulus: centres at most this far (- radius) from the axis; 0 = the whole box").at_least(0.0),
          number("axis_x", 0.0, "m", "annulus: axis position"), number("axis_y", 0.0, "m", "annulus: axis position")},
         "", "", true},
        {"granular.analysis",
         "The paper's packing analysis (docs/deposition.md) at the end of every move and every `interval`: Voronoi "
         "local packing fraction, <phi> in the printing region, per ring of the bottom layer.",
         {boolean("enabled", true, "run the analysis (the table's presence asks for it)"),
          number("interval", 0.0, "s", "also analyse at this interval (rings over time); 0 = at move ends only").at_least(0.0),
          number("container_radius", 0.06, "m", "cylinder given to voro++ as the container wall (the outer tube)").above(0.0),
          number("center_x", 0.0, "m", "axis of the container and the region"),
          number("center_y", 0.0, "m", "axis of the container and the region"),
          number("bottom", 0.0, "m", "height of the container bottom (the window), the region's base"),
          number("region_radius", 0.030, "m", "printing region: disc radius (paper: 15 d)").above(0.0),
          number("region_height", 0.010, "m", "printing region: height (paper: 5 d, the layer after compression)").above(0.0),
          number("ring_width", 0.004, "m", "width of the concentric rings (paper: 2 d)").above(0.0),
          number("ring_max", 0.040, "m", "rings out to this radius (paper: 20 d)").above(0.0),
          number("max_reach", 3.0, "radii", "discard cells reaching farther than this from their centre (open cells at "
                 "a free surface or under a raised part); 0 = keep").at_least(0.0),
          boolean("keep_wall_cells", false, "keep cells cut by the container (the paper discards them)"),
          boolean("keep_layer_boundary_cells", true, "keep cells bounded only by the window and the platform (the layer's "
                  "own faces); cells on the tube, the inner cylinder's side or the free surface are still discarded"),
          text("platform_part", "", "the apparatus inner_cylinder wall whose platform bounds the region (voro++ wall); "
               "empty: none")},
         "", "", true},
        {"granular.xct",
         "The virtual XCT of the final particles (docs/xct.md): written to DIR/xct/ as `sinter xct` writes it, its "
         "headline numbers in summary.json's \"xct\".",
         {boolean("enabled", true, "image the final state (the table's presence asks for it)"),
          number("voxel", 8e-6, "m", "voxel edge (the paper's XCT: 8 um; about 1/10 of the diameter resolves spheres)")
              .above(0.0),
          number("psf", 0.8, "voxels", "Gaussian point-spread sigma (an assumption: the paper gives none)").at_least(0.0),
          number("noise", 15.0, "grey levels", "Gaussian noise sigma on a contrast of 100 (an assumption)").at_least(0.0),
          text("threshold", "otsu", "threshold method (intermodes finds no two modes on dense beds at the default blur)")
              .one_of(xct::threshold_method_names()),
          integer("seed", 1, "noise seed").range(0, 1000000000),
          number_list("box", Numbers{}, "m", "imaged region xmin, xmax, ymin, ymax, zmin, zmax; empty: the particles' extent")},
         "", "", true},
        {"granular.types.*", "A particle material type.",
         {integer("id", std::nullopt, "type id used in particle files (1, 2, ...)").range(1, 64),
          number("density", std::nullopt, "kg/m^3", "solid density").above(0.0),
          number("youngs_modulus", 5e6, "Pa", "Young's modulus (hertz model)").above(0.0),
          number("poisson", 0.3, "", "Poisson ratio (-1 < nu <= 0.5: at -1 the shear modulus is infinite)").range(-1.0, 0.5).above(-1.0)},
         "", "", true},
        {"granular.pairs.*", "Contact model and parameters of a pair of types.", {}, "contact", "hertz", true},
        {"granular.walls.*", "A wall.", {}, "wall", "", true},
        {"granular.moves.*", "A move of a mesh part in the process schedule (docs/printer.md).",
         {text("part", std::nullopt, "the [granular.walls.*] mesh wall that moves"),
          text("motion", std::nullopt, "what it does").one_of(motions().names()),
          number("velocity_x", 0.0, "m/s", "translate: velocity"), number("velocity_y", 0.0, "m/s", "translate: velocity"),
          number("velocity_z", 0.0, "m/s", "translate: velocity"),
          number("period", 0.0, "s", "rotate: period about the part's axis (negative: clockwise)"),
          number("ramp_up", 0.0, "s", "translate, rotate: the speed rises linearly from 0 over this time (a motor's start)").at_least(0.0),
          number("ramp_down", 0.0, "s", "translate, rotate: the speed falls linearly to 0 over this time before the duration "
                 "ends (a condition that ends the move earlier stops it where it is)").at_least(0.0),
          number("amplitude", 0.0, "rad or m", "oscillate: angle amplitude; shake: displacement amplitude").at_least(0.0),
          number("frequency", 0.0, "Hz", "oscillate, shake: frequency").at_least(0.0),
          number("direction_x", 1.0, "", "shake: direction"), number("direction_y", 0.0, "", "shake: direction"),
          number("direction_z", 0.0, "", "shake: direction"),
          number("start", 0.0, "s", "start time (when `after` is empty)").at_least(0.0),
          text("after", "", "start when this move ends (plus delay)"),
          number("delay", 0.0, "s", "after `after` ends").at_least(0.0),
          number("duration", 1e30, "s", "how long it runs; with until = coverage or torque, its cap").above(0.0),
          text("until", "time", "end after the duration, or earlier on a condition").one_of(move_ends().names()),
          number("threshold", 0.0, "1, N m or N", "coverage fraction, |torque| about the watched part's axis, or |force| along it").at_least(0.0),
          text("torque_part", "", "part whose torque or force is watched (default: the moving part)"),
          number("coverage_radius", 0.0325, "m", "printing disc seen by the camera").above(0.0),
          number("coverage_x", 0.0, "m", "its centre"), number("coverage_y", 0.0, "m", "its centre"),
          number("coverage_bottom", 0.0, "m", "height of the bottom (window)"),
          integer("coverage_pixels", 256, "raster of the camera image").range(8, 8192),
          number("coverage_tolerance", 0.1, "", "a particle touches the bottom within this fraction of its radius").at_least(0.0)},
         "", "", true},
    };
    return f;
  }();
  return s;
}

namespace {
std::string short_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
}  // namespace

DemScene make_dem_scene(const ParameterValues& values, const std::filesystem::path& scene_dir) {
  const ParameterView g(values, "granular");
  DemScene scene;
  // Types, ordered by id.
  std::map<std::string, std::int32_t> ids;
  std::vector<granular::MaterialType> types;
  auto type_names = values.children("granular.types");
  std::map<std::int64_t, std::string> by_id;
  for (const auto& name : type_names) {
    const auto id = ParameterView(values, "granular.types." + name).integer("id");
    if (by_id.count(id)) throw std::invalid_argument("granular.types." + name + ".id: id " + std::to_string(id) + " is also used by " + by_id[id]);
    by_id[id] = name;
  }
  std::int64_t expect = 1;
  for (const auto& [id, name] : by_id) {
    if (id != expect) throw std::invalid_argument("granular.types: ids must be 1, 2, ... without gaps (missing " + std::to_string(expect) + ")");
    ++expect;
    const ParameterView t(values, "granular.types." + name);
    types.push_back({t.number("density"), t.number("youngs_modulus"), t.number("poisson")});
    ids[name] = static_cast<std::int32_t>(id);
    scene.type_names.push_back(name);
  }
  if (types.empty()) throw std::invalid_argument("granular.types: define at least one material type");
  auto type_id = [&](const std::string& key, const std::string& name) {
    auto it = ids.find(name);
    if (it == ids.end()) throw std::invalid_argument(key + ": '" + name + "' is not a [granular.types.*] entry");
    return it->second;
  };

  // Mesh walls are built first: insertion must not place spheres inside a part (the screw blades).
  std::map<std::string, std::pair<granular::TriangleMesh, granular::PartKinematics>> meshes;
  for (const auto& name : values.children("granular.walls")) {
    const ParameterView w(values, "granular.walls." + name);
    if (wall_models().at(w.prefix() + ".model", w.text("model")).kind != DemWallInfo::Kind::Mesh) continue;
    granular::TriangleMesh mesh;
    granular::PartKinematics kin({0, 0, 0}, {0, 0, 1});
    try {
      if (w.text("model") == "apparatus") {
        granular::ApparatusGeometry ag;
        ag.inner_radius = w.number("inner_radius"); ag.outer_radius = w.number("outer_radius");
        ag.height = w.number("height"); ag.segments = static_cast<int>(w.integer("segments"));
        ag.inner_blades = static_cast<int>(w.integer("inner_blades"));
        ag.inner_blade_width = w.number("inner_blade_width"); ag.inner_blade_height = w.number("inner_blade_height");
        ag.platform_height = w.number("platform_height"); ag.closing_disc_height = w.number("closing_disc_height");
        ag.closing_vanes = static_cast<int>(w.integer("closing_vanes"));
        ag.closing_vane_depth = w.number("closing_vane_depth");
        ag.closing_vane_span = w.number("closing_vane_span");
        ag.screw_starts = static_cast<int>(w.integer("screw_starts"));
        ag.screw_width = w.number("screw_width"); ag.screw_pitch = w.number("screw_pitch");
        ag.screw_bottom = w.number("screw_bottom"); ag.screw_top = w.number("screw_top");
        ag.screw_left_handed = screw_handedness().at(w.prefix() + ".screw_handedness", w.text("screw_handedness"));
        mesh = apparatus_parts().at(w.prefix() + ".part", w.text("part"))(ag);
      } else {  // "stl", the other mesh wall of wall_models()
        const std::string f = w.text("file");
        const auto path = std::filesystem::path(f).is_absolute() ? std::filesystem::path(f) : scene_dir / f;
        granular::MeshTransform tr;
        tr.scale = w.number("scale");
        tr.rotation_axis = {w.number("rotation_axis_x"), w.number("rotation_axis_y"), w.number("rotation_axis_z")};
        tr.rotation_angle = w.number("rotation_angle");
        tr.offset = {w.number("offset_x"), w.number("offset_y"), w.number("offset_z")};
        mesh = granular::read_stl(path.string(), tr);
        kin = granular::PartKinematics({w.number("axis_point_x"), w.number("axis_point_y"), w.number("axis_point_z")},
                                       {w.number("axis_x"), w.number("axis_y"), w.number("axis_z")});
      }
    } catch (const std::exception& e) {
      throw std::invalid_argument(w.prefix() + ": " + e.what());
    }
    meshes.emplace(name, std::make_pair(std::move(mesh), std::move(kin)));
  }

  // Particles: file, then insertion (both may be given).
  granular::ParticleStore particles;
  const std::string file = g.text("particles_file");
  std::filesystem::path particles_path;
  if (!file.empty()) {
    particles_path = std::filesystem::path(file).is_absolute() ? std::filesystem::path(file) : scene_dir / file;
    particles = granular::read_particles_csv(particles_path.string());
  }
  const std::size_t from_file = particles.size();
  for (const auto& row : g.rows("particles")) {
    const auto t = static_cast<std::int32_t>(row[10]);
    if (t < 1 || static_cast<double>(t) != row[10] || !(row[9] > 0.0))
      throw std::invalid_argument("granular.particles: each row needs a radius > 0 and an integer type >= 1");
    particles.push_back(row[0], row[1], row[2], row[9], t);
    particles.vx.back() = row[3]; particles.vy.back() = row[4]; particles.vz.back() = row[5];
    particles.wx.back() = row[6]; particles.wy.back() = row[7]; particles.wz.back() = row[8];
  }
  granular::PeriodicBox periodic;
  if (g.has("periodic.x")) {
    const ParameterView pb(values, "granular.periodic");
    for (int a = 0; a < 2; ++a) {
      const std::string ax = a == 0 ? "x" : "y";
      if (!pb.boolean(ax)) continue;
      periodic.axis[a] = true;
      periodic.lo[a] = pb.number(ax + "_min");
      periodic.hi[a] = pb.number(ax + "_max");
      if (!(periodic.hi[a] > periodic.lo[a]))
        throw std::invalid_argument(fmt::format("granular.periodic.{0}_max: must exceed {0}_min (got {1} and {2} m)", ax,
                                                periodic.hi[a], periodic.lo[a]));
    }
  }
  const std::size_t listed = particles.size();
  if (g.has("insert.radius")) {
    const ParameterView in = g.sub("insert");
    granular::InsertionRequest r;
    r.region = {{in.number("x_min"), in.number("y_min"), in.number("z_min")},
                {in.number("x_max"), in.number("y_max"), in.number("z_max")}};
    r.radius = in.number("radius");
    r.radius_spread = in.number("radius_spread");
    r.count = in.integer("count");
    r.packing_fraction = in.number("packing_fraction");
    r.seed = static_cast<std::uint64_t>(in.integer("seed"));
    r.type = type_id("granular.insert.type", in.text("type"));
    for (int a = 0; a < 2; ++a) {
      if (!periodic.axis[a]) continue;
      const std::string ax = a == 0 ? "x" : "y";
      if (r.region.lo[a] != periodic.lo[a] || r.region.hi[a] != periodic.hi[a])
        throw std::invalid_argument(fmt::format(
            "granular.insert.{0}_min, {0}_max: with periodic {0} the insertion box along {0} is the periodic box "
            "[{1}, {2}] m (got [{3}, {4}] m)", ax, periodic.lo[a], periodic.hi[a], r.region.lo[a], r.region.hi[a]));
      r.periodic[a] = true;
    }
    if (r.count == 0 && r.packing_fraction == 0.0)
      throw std::invalid_argument("granular.insert: give count or packing_fraction");
    if (in.number("r_max") > 0.0)
      r.annulus = granular::AnnulusRegion{in.number("axis_x"), in.number("axis_y"), in.number("r_min"), in.number("r_max")};
    else if (in.number("r_min") > 0.0)
      throw std::invalid_argument("granular.insert.r_min: an annulus also needs r_max");
    std::vector<granular::MeshContactFinder> finders;
    for (const auto& [name, m] : meshes) finders.emplace_back(m.first, 4.0 * r.radius * (1.0 + r.radius_spread));
    std::vector<std::int32_t> near;
    r.blocked = [&](double x, double y, double z, double rad) {
      for (const auto& f : finders) {
        f.triangles_within({x, y, z}, rad, near);
        if (!near.empty()) return true;
      }
      return false;
    };
    granular::ParticleStore inserted;
    try {
      inserted = granular::insert_random(r);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("granular.insert: ") + e.what());
    }
    for (std::size_t i = 0; i < inserted.size(); ++i) {
      particles.push_back(inserted.x[i], inserted.y[i], inserted.z[i], inserted.radius[i], inserted.type[i]);
      particles.vz.back() = in.number("velocity_z");
    }
  }
  if (particles.size() == 0)
    throw std::invalid_argument("granular: no particles (give particles, particles_file or [granular.insert])");

  granular::DemSettings set;
  set.periodic = periodic;
  set.dt = g.number("dt");
  set.skin = g.number("skin");
  set.threads = static_cast<int>(g.integer("threads"));
  set.reorder_interval = static_cast<int>(g.integer("reorder_interval"));
  set.mesh_lists_alone = g.boolean("mesh_lists_alone");
  set.max_impact_speed = g.number("max_impact_speed");
  set.frictionless_until = g.number("frictionless_until");
  set.max_overlap_fraction = g.number("max_overlap_fraction");
  set.runaway_speed_factor = g.number("runaway_speed_factor");
  set.check_interval = static_cast<int>(g.integer("check_interval"));
  try {
    scene.system = std::make_unique<granular::DemSystem>(std::move(particles), types, set);
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).find("periodic box") == std::string::npos) throw;
    throw std::invalid_argument(std::string("granular.periodic: ") + e.what());
  }
  auto& dem = *scene.system;

  std::set<std::pair<int, int>> covered;
  for (const auto& name : values.children("granular.pairs")) {
    const ParameterView p(values, "granular.pairs." + name);
    granular::PairParameters q;
    const NormalModelEntry& normal = normal_models().at(p.prefix() + ".model", p.text("model"));
    q.normal = normal.model;
    normal.read(p, q);
    q.friction = p.number("friction");
    q.rolling = rolling_models().at(p.prefix() + ".rolling", p.text("rolling"));
    q.rolling_friction = p.number("rolling_friction");
    q.cohesion_energy_density = p.number("cohesion_energy_density");
    q.tangential = p.boolean("tangential");
    q.tangential_reduce = p.boolean("tangential_reduce");
    const int a = type_id(p.prefix() + ".a", p.text("a")), b = type_id(p.prefix() + ".b", p.text("b"));
    dem.set_pair(a, b, q);
    covered.insert({std::min(a, b), std::max(a, b)});
  }

  std::set<int> wall_types;
  std::vector<granular::PlaneWall> planes;  // for the check of the starting positions below
  std::vector<granular::CylinderWall> cylinders;
  std::vector<std::string> plane_names, cylinder_names;
  for (const auto& name : values.children("granular.walls")) {
    const ParameterView w(values, "granular.walls." + name);
    const int t = type_id(w.prefix() + ".type", w.text("type"));
    wall_types.insert(t);
    const DemWallInfo::Kind kind = wall_models().at(w.prefix() + ".model", w.text("model")).kind;
    if (kind == DemWallInfo::Kind::Plane) {
      granular::PlaneWall pw;
      pw.point[0] = w.number("point_x"); pw.point[1] = w.number("point_y"); pw.point[2] = w.number("point_z");
      pw.normal[0] = w.number("normal_x"); pw.normal[1] = w.number("normal_y"); pw.normal[2] = w.number("normal_z");
      pw.velocity[0] = w.number("velocity_x"); pw.velocity[1] = w.number("velocity_y"); pw.velocity[2] = w.number("velocity_z");
      pw.type = t;
      pw.extent = w.number("extent");
      try {
        dem.add_plane(pw);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(w.prefix() + ": " + e.what());
      }
      planes.push_back(dem.plane(planes.size()));  // as the engine holds it (normal made unit)
      plane_names.push_back(name);
    } else if (kind == DemWallInfo::Kind::Mesh) {
      auto& [mesh, kin] = meshes.at(name);
      double rmax = 0.0;
      for (double r : dem.particles().radius) rmax = std::max(rmax, r);
      try {
        dem.add_mesh(granular::MeshWall(name, std::move(mesh), std::move(kin), t, 4.0 * rmax));
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(w.prefix() + ": " + e.what());
      }
    } else {
      granular::CylinderWall cw;
      cw.centre[0] = w.number("centre_x"); cw.centre[1] = w.number("centre_y");
      cw.radius = w.number("radius"); cw.inside = w.boolean("inside"); cw.omega_z = w.number("omega_z");
      cw.z_min = w.number("z_min"); cw.z_max = w.number("z_max"); cw.type = t;
      try {
        dem.add_cylinder(cw);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(w.prefix() + ": " + e.what());
      }
      cylinders.push_back(cw);
      cylinder_names.push_back(name);
    }
  }
  // Starting positions the run could not start from are input errors, named here, not a blow-up at the
  // first health check.
  {
    std::size_t total = 0;
    const auto problems = granular::check_start_positions(dem.particles(), planes, plane_names, cylinders,
                                                          cylinder_names, set.max_overlap_fraction, 5, total,
                                                          set.periodic);
    if (!problems.empty()) {
      const auto origin = [&](std::size_t i) {
        if (i < from_file) return fmt::format("particle {} ({} row {})", i, particles_path.string(), i + 1);
        if (i < listed) return fmt::format("particle {} (granular.particles row {})", i, i - from_file + 1);
        return fmt::format("particle {} (inserted)", i);
      };
      std::string list;
      for (const auto& pr : problems) list += "; " + origin(pr.particle) + " " + pr.what;
      const std::size_t first = problems.front().particle;
      const char* key = first < from_file ? "granular.particles_file" : first < listed ? "granular.particles"
                                                                                       : "granular.insert";
      throw std::invalid_argument(fmt::format(
          "{}: {} starting position{} the run cannot start from (an overlap above max_overlap_fraction = {} of the "
          "radius, with another particle or a wall){}{}",
          key, total, total == 1 ? "" : "s", set.max_overlap_fraction, list,
          total > problems.size() ? fmt::format("; and {} more", total - problems.size()) : std::string()));
    }
  }

  // The engine's wall order: planes, cylinders, meshes, each in scene order.
  std::size_t np = 0, nc = 0, nm = 0;
  std::map<std::string, std::size_t> mesh_of;
  auto kind_of = [&](const std::string& name) {
    return wall_models().at("granular.walls." + name + ".model",
                            ParameterView(values, "granular.walls." + name).text("model")).kind;
  };
  for (const auto& name : values.children("granular.walls"))
    if (kind_of(name) == DemWallInfo::Kind::Plane) scene.walls.push_back({name, DemWallInfo::Kind::Plane, np++});
  for (const auto& name : values.children("granular.walls"))
    if (kind_of(name) == DemWallInfo::Kind::Cylinder) scene.walls.push_back({name, DemWallInfo::Kind::Cylinder, nc++});
  for (const auto& name : values.children("granular.walls")) {
    if (kind_of(name) == DemWallInfo::Kind::Mesh) {
      mesh_of[name] = nm;
      scene.walls.push_back({name, DemWallInfo::Kind::Mesh, nm++});
    }
  }
  // The process schedule.
  std::vector<granular::MoveSpec> moves;
  for (const auto& name : values.children("granular.moves")) {
    const ParameterView m(values, "granular.moves." + name);
    granular::MoveSpec s;
    s.name = name;
    const auto part = mesh_of.find(m.text("part"));
    if (part == mesh_of.end())
      throw std::invalid_argument(m.prefix() + ".part: '" + m.text("part") + "' is not a mesh wall (apparatus or stl)");
    s.mesh = part->second;
    const std::string motion = m.text("motion");
    s.motion.kind = motions().at(m.prefix() + ".motion", motion);
    s.motion.velocity = {m.number("velocity_x"), m.number("velocity_y"), m.number("velocity_z")};
    s.motion.period = m.number("period");
    s.motion.ramp_up = m.number("ramp_up");
    s.motion.ramp_down = m.number("ramp_down");
    if ((s.motion.ramp_up > 0.0 || s.motion.ramp_down > 0.0) && motion != "translate" && motion != "rotate")
      throw std::invalid_argument(m.prefix() + (s.motion.ramp_up > 0.0 ? ".ramp_up" : ".ramp_down") +
                                  ": only a translate or rotate move ramps its speed; this one is '" + motion + "'");
    s.motion.amplitude = m.number("amplitude");
    s.motion.frequency = m.number("frequency");
    s.motion.direction = {m.number("direction_x"), m.number("direction_y"), m.number("direction_z")};
    s.start = m.number("start");
    s.after = m.text("after");
    s.delay = m.number("delay");
    s.duration = m.number("duration") >= 1e29 ? std::numeric_limits<double>::infinity() : m.number("duration");
    if (s.motion.ramp_down > 0.0 && !std::isfinite(s.duration))
      throw std::invalid_argument(m.prefix() + ".ramp_down: a ramp-down ends with the move: give its duration");
    if (s.motion.ramp_up + s.motion.ramp_down > s.duration)
      throw std::invalid_argument(m.prefix() + ".ramp_up: ramp_up + ramp_down (" + short_number(s.motion.ramp_up + s.motion.ramp_down) +
                                  " s) exceed the duration (" + short_number(s.duration) + " s)");
    s.until = move_ends().at(m.prefix() + ".until", m.text("until"));
    s.threshold = m.number("threshold");
    s.torque_mesh = s.mesh;
    if (!m.text("torque_part").empty()) {
      const auto tp = mesh_of.find(m.text("torque_part"));
      if (tp == mesh_of.end()) throw std::invalid_argument(m.prefix() + ".torque_part: not a mesh wall");
      s.torque_mesh = tp->second;
    }
    s.coverage = {m.number("coverage_x"), m.number("coverage_y"), m.number("coverage_radius"), m.number("coverage_bottom"),
                  static_cast<int>(m.integer("coverage_pixels")), m.number("coverage_tolerance")};
    moves.push_back(s);
  }
  if (!moves.empty()) scene.schedule = granular::MoveSchedule(std::move(moves), dem);

  // Every pair of types that can touch needs a contact model.
  std::set<int> ptypes;
  for (auto t : dem.particles().type) ptypes.insert(t);
  for (int a : ptypes) {
    for (int b : ptypes)
      if (a <= b && !covered.count({a, b}))
        throw std::invalid_argument("granular.pairs: no contact model for types " + scene.type_names[static_cast<std::size_t>(a - 1)] +
                                    " and " + scene.type_names[static_cast<std::size_t>(b - 1)]);
    for (int b : wall_types)
      if (!covered.count({std::min(a, b), std::max(a, b)}))
        throw std::invalid_argument("granular.pairs: no contact model for types " + scene.type_names[static_cast<std::size_t>(a - 1)] +
                                    " and wall type " + scene.type_names[static_cast<std::size_t>(b - 1)]);
  }

  const ParameterView grav = g.sub("gravity");
  dem.set_gravity(grav.number("x"), grav.number("y"), grav.number("z"));
  for (const auto& [t, gz] : grav.curve("z_changes")) dem.schedule_gravity({t, {grav.number("x"), grav.number("y"), gz}});

  if (g.boolean("check_time_step")) dem.check_time_step();
  scene.end_time = g.number("time");
  scene.output_interval = g.number("output_interval");
  scene.snapshot_interval = g.number("snapshot_interval");
  scene.checkpoint_interval = g.number("checkpoint_interval");
  // The step count, checked where it is derived: time / dt beyond what a run can take (or a long's range)
  // is refused, not rounded into 0 steps or an overflow.
  {
    const double steps = scene.end_time / set.dt;
    if (!(steps <= kMaxDemSteps))
      throw std::invalid_argument(fmt::format(
          "granular.time: {:.6g} s at granular.dt = {:.6g} s is {:.3g} steps, more than the {:.0e} a run may take "
          "(at 1e7 particle-steps/s that is 1e4 s per particle)", scene.end_time, set.dt, steps, kMaxDemSteps));
    if (steps < 0.5)
      throw std::invalid_argument(fmt::format("granular.time: {:.6g} s is shorter than half a step (granular.dt = {:.6g} s)",
                                              scene.end_time, set.dt));
  }
  if (g.has("analysis.enabled") && ParameterView(values, "granular.analysis").boolean("enabled")) {
    if (set.periodic.any())
      throw std::invalid_argument("granular.analysis: the Voronoi packing analysis does not see periodic images (its "
                                  "cells would be cut at the faces): it cannot be used with [granular.periodic]");
    const ParameterView a(values, "granular.analysis");
    DemAnalysis an;
    an.interval = a.number("interval");
    auto& c = an.spec.container;
    const double cx = a.number("center_x"), cy = a.number("center_y"), R = a.number("container_radius");
    c.cylinder = granular::VoronoiContainer::Cylinder{cx, cy, R};
    c.lo[0] = cx - R; c.hi[0] = cx + R; c.lo[1] = cy - R; c.hi[1] = cy + R;
    c.lo[2] = a.number("bottom"); c.hi[2] = c.lo[2];  // top: from the particles at each analysis
    c.max_reach = a.number("max_reach");
    c.keep_wall_cells = a.boolean("keep_wall_cells");
    c.keep_layer_boundary_cells = a.boolean("keep_layer_boundary_cells");
    if (const std::string part = a.text("platform_part"); !part.empty()) {
      const auto m = mesh_of.find(part);
      const ParameterView w(values, "granular.walls." + part);
      if (m == mesh_of.end() || w.text("model") != "apparatus" || w.text("part") != "inner_cylinder")
        throw std::invalid_argument("granular.analysis.platform_part: '" + part + "' is not an apparatus inner_cylinder wall");
      an.platform_mesh = m->second;
      c.platform = granular::VoronoiContainer::Platform{cx, cy, w.number("inner_radius"), w.number("platform_height")};
    }
    an.spec.region = {cx, cy, a.number("bottom"), a.number("region_radius"), a.number("region_height")};
    an.spec.ring_width = a.number("ring_width");
    an.spec.ring_max = a.number("ring_max");
    if (an.spec.ring_width > an.spec.ring_max)
      throw std::invalid_argument("granular.analysis.ring_width: wider than ring_max");
    scene.analysis = an;
  }
  if (g.has("xct.enabled") && ParameterView(values, "granular.xct").boolean("enabled")) {
    const ParameterView x(values, "granular.xct");
    xct::XctOptions o;
    o.voxel = x.number("voxel");
    o.imaging.psf_sigma = x.number("psf");
    o.imaging.noise_sigma = x.number("noise");
    o.imaging.seed = static_cast<std::uint64_t>(x.integer("seed"));
    o.threshold = x.text("threshold");
    const auto& box = x.number_list("box");
    if (!box.empty()) {
      if (box.size() != 6) throw std::invalid_argument("granular.xct.box: give 6 numbers (xmin, xmax, ymin, ymax, zmin, zmax)");
      o.box = std::array<double, 6>{box[0], box[1], box[2], box[3], box[4], box[5]};
    }
    scene.xct = o;
  }
  return scene;
}

DemStepping dem_stepping(const DemScene& scene) {
  const double dt = scene.system->dt();
  // An interval longer than the run is one that never comes before its end (an output, snapshot or checkpoint
  // at the end only): clamped before rounding, so 1e308 s cannot overflow into "every step".
  const double end = static_cast<double>(std::llround(scene.end_time / dt));
  auto steps_until = [&](double t) { return static_cast<long>(std::llround(std::min(t / dt, end + 1.0))); };
  DemStepping st;
  st.end_step = static_cast<long>(end);
  st.out_every = std::max(1L, steps_until(scene.output_interval));
  st.snap_every = scene.snapshot_interval > 0 ? std::max(1L, steps_until(scene.snapshot_interval)) : 0;
  st.cp_every = scene.checkpoint_interval > 0 ? std::max(1L, steps_until(scene.checkpoint_interval)) : 0;
  return st;
}

void step_dem_scene(DemScene& scene, const DemStepping& st, const std::function<void(long step)>& at_event) {
  granular::DemSystem& dem = *scene.system;
  while (dem.steps_done() < st.end_step) {
    const long s0 = dem.steps_done();
    long next = s0 + 1 < st.end_step ? st.end_step - 1 : st.end_step;
    for (const long every : {st.out_every, st.snap_every, st.cp_every})
      if (every > 0) next = std::min(next, (s0 / every + 1) * every);
    if (next == st.end_step) dem.record_contact_forces(true);
    dem.run(next - s0);
    const long s = dem.steps_done();
    // Every state kept (an output, a snapshot, a checkpoint, the end) passes the blow-up checks first: the
    // last check in step() may be up to check_interval - 1 steps back, and a runaway grows in a few steps.
    dem.require_healthy();
    if ((s % st.out_every == 0 || s == st.end_step) && !scene.schedule.empty()) scene.schedule.update(dem);
    if (at_event) at_event(s);
  }
}

}  // namespace sinter::coupling
