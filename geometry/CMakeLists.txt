# orthocast_geometry: the design pipeline's geometry stages. CGAL is used only inside the .cpp files.
add_library(orthocast_geometry
  mesh.cpp
  mesh_io.cpp
  versions.cpp
  cgal_types.cpp
  scan_import.cpp
  clip.cpp
  fine_clip.cpp
  centerline.cpp
  flare.cpp
  remesh.cpp
  polyline.cpp
  cut_feature.cpp
  solid.cpp
  round_rims.cpp
  self_union.cpp
  mesh_checks.cpp
  level_set_cut.cpp
  surface_pattern.cpp
  print_pose.cpp
  box_cut.cpp
)
target_include_directories(orthocast_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(orthocast_geometry PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL OpenMP::OpenMP_CXX fmt::fmt)
