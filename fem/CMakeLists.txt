# orthocast_fem: linear-elastic finite elements on plain arrays. No CGAL, no geometry/ headers.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)

# The iterative solver (PETSc, MPI): on by default, as CI and the large analyses need it.
option(ORTHOCAST_PETSC "build the iterative solver on PETSc (libpetsc-real3.18-dev)" ON)
if(ORTHOCAST_PETSC)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET GLOBAL PETSc)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only (PETSc's)
  find_package(MPI REQUIRED COMPONENTS CXX GLOBAL)
  set(ORTHOCAST_ITERATIVE_SOLVER petsc_solver.cpp petsc_rows.cpp petsc_session.cpp)
else()
  set(ORTHOCAST_ITERATIVE_SOLVER petsc_absent.cpp)
endif()

add_library(orthocast_fem
  material.cpp
  tet_mesh.cpp
  tet_element.cpp
  linear_solver.cpp
  cholmod_solver.cpp
  ${ORTHOCAST_ITERATIVE_SOLVER}
  elasticity.cpp
  boundary_loads.cpp
  unknown_geometry.cpp
  support_groups.cpp
  shell.cpp
  selectors.cpp
  stress_measures.cpp
  tetgen_mesher.cpp
  round_holes.cpp
  analysis.cpp
  layer_strength.cpp
  size_estimate.cpp
  hot_spot.cpp
  results_io.cpp
)
target_include_directories(orthocast_fem PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(orthocast_fem PUBLIC Eigen3::Eigen PRIVATE ${CHOLMOD_LIBRARY} tet OpenMP::OpenMP_CXX)
if(ORTHOCAST_PETSC)
  target_link_libraries(orthocast_fem PRIVATE PkgConfig::PETSC MPI::MPI_CXX)
endif()
