#pragma once
// What a DEM run writes (`sinter dem`, docs/dem.md "Outputs"): the timeseries
// (energies, contacts, wall loads and part poses, one row per output step),
// HDF5 particle snapshots with an XDMF time series, the packing analyses'
// records and tables, the contact-force statistics, and the mesh walls as STL.
// Every file is written atomically (atomic_file.hpp).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "sinter/coupling/dem_scene.hpp"

namespace sinter::coupling {

// timeseries.csv's columns (with units) and one row of the scene's current state.
std::vector<std::string> dem_timeseries_header(const DemScene& scene);
std::vector<double> dem_timeseries_row(const DemScene& scene);
void write_dem_timeseries(const std::filesystem::path& path, const DemScene& scene,
                          const std::vector<std::vector<double>>& rows);

// One HDF5 snapshot of the particles (positions, velocities, spins, radii, types, forces, contacts; units as
// attributes), and the XDMF series over the snapshots so far (time, file relative to the run directory).
void write_dem_snapshot(const std::filesystem::path& path, const granular::DemSystem& dem);
std::string dem_xdmf_series(const std::vector<std::pair<double, std::string>>& snapshots, std::size_t particles);
std::string dem_snapshot_name(std::size_t k);  // snapshots/particles_000000.h5, relative to the run

// One packing analysis of the current configuration as a JSON record ("after": the moves it follows, or
// "end" or "" for an interval), kept in the checkpoint so a resumed run carries the records on.
nlohmann::ordered_json dem_packing_record(const DemAnalysis& analysis, const granular::DemSystem& dem,
                                          const std::string& after, double wall_seconds);
// packing.csv (one row per record) and rings.csv (one row per record and ring) in `dir`.
void write_dem_packing_tables(const std::filesystem::path& dir, const nlohmann::ordered_json& records);

// The distribution of the particle-particle normal forces at the end, normalised by their mean
// (count, mean, std, max/mean, fraction above twice the mean, a histogram of f/<f> in bins of 0.25 to 5).
nlohmann::ordered_json dem_contact_force_summary(const granular::DemSystem& dem);

// Every mesh wall as DIR/<wall>.stl (binary STL, world frame) at its pose at the system's time. Returns one
// line per file saying what was written. Throws std::invalid_argument when the scene has no mesh wall.
std::vector<std::string> export_dem_mesh_walls(const std::filesystem::path& dir, const DemScene& scene);

}  // namespace sinter::coupling
