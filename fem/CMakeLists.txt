# orthocast_fem: linear-elastic finite elements on plain arrays. No CGAL, no geometry/ headers.
add_library(orthocast_fem
  material.cpp
)
target_include_directories(orthocast_fem PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(orthocast_fem PUBLIC Eigen3::Eigen PRIVATE OpenMP::OpenMP_CXX)
