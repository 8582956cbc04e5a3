# orthocast_fem: linear-elastic finite elements on plain arrays. No CGAL, no geometry/ headers.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)

add_library(orthocast_fem
  material.cpp
  tet_mesh.cpp
  tet_element.cpp
  linear_solver.cpp
  cholmod_solver.cpp
  elasticity.cpp
  selectors.cpp
  stress_measures.cpp
  tetgen_mesher.cpp
  round_holes.cpp
  analysis.cpp
  results_io.cpp
)
target_include_directories(orthocast_fem PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(orthocast_fem PUBLIC Eigen3::Eigen PRIVATE ${CHOLMOD_LIBRARY} tet OpenMP::OpenMP_CXX)
