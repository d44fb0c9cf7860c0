add_library(sinter_granular STATIC
  src/particle_store.cpp
  src/particle_csv.cpp
  src/contact_law.cpp
  src/dem_system.cpp
  src/insertion.cpp
  src/voronoi_packing.cpp
  src/triangle_mesh.cpp
  src/mesh_contact.cpp
  src/wall_motion.cpp
  src/apparatus_meshes.cpp
  src/mesh_wall.cpp
  src/move_schedule.cpp)
add_library(sinter::granular ALIAS sinter_granular)
target_include_directories(sinter_granular PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sinter_granular PUBLIC OpenMP::OpenMP_CXX PRIVATE voro::voro sinter_warnings)
