include(GoogleTest)

# Test data: the shared limb meshes beside the checkout (CI lays them there); tests that need them
# skip when they are missing.
set(ORTHOCAST_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "folder of the shared limb meshes")

function(orthocast_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE orthocast_optimize GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ORTHOCAST_SHARED_DATA="${ORTHOCAST_SHARED_DATA}"
                                             ORTHOCAST_CLI="$<TARGET_FILE:orthocast>"
                                             ORTHOCAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

orthocast_test(geometry_tests
  geometry/mesh_test.cpp
  geometry/mesh_io_test.cpp
  geometry/mesh_checks_test.cpp
  geometry/polyline_test.cpp
  geometry/scan_import_test.cpp
  geometry/clip_test.cpp
  geometry/centerline_test.cpp
  geometry/fine_clip_test.cpp
  geometry/flare_test.cpp
  geometry/remesh_test.cpp
  geometry/solid_test.cpp
  geometry/self_union_test.cpp
  geometry/surface_pattern_test.cpp
  geometry/level_set_cut_test.cpp
  geometry/cut_feature_test.cpp
  geometry/print_pose_test.cpp
  geometry/box_cut_test.cpp
  geometry/cgal_types_test.cpp
  geometry/round_rims_test.cpp
)
orthocast_test(optimize_tests
  optimize/config/json_schema_test.cpp
  optimize/config/config_test.cpp
  optimize/config/materials_test.cpp
  optimize/config/config_reference_test.cpp
  optimize/pipeline/design_test.cpp
  optimize/pipeline/design_outputs_test.cpp
  optimize/pipeline/solid_analysis_test.cpp
  optimize/pipeline/bundled_design_test.cpp
  optimize/pipeline/shared_scans_test.cpp
  optimize/pipeline/scan_defects_test.cpp
  optimize/pipeline/print_ready_test.cpp
  optimize/pipeline/output_folder_test.cpp
  optimize/pipeline/subprocess_test.cpp
  optimize/pipeline/slicer_test.cpp
  optimize/load_case/paper_load_case_test.cpp
  optimize/load_case/analysis_spec_test.cpp
  optimize/load_case/search_patch_test.cpp
  optimize/load_case/shell_model_test.cpp
  optimize/load_case/load_case_kinds_test.cpp
  optimize/load_case/hole_pressure_test.cpp
  optimize/load_case/rim_force_test.cpp
  optimize/load_case/rim_torque_test.cpp
  optimize/search/design_variables_test.cpp
  optimize/search/evaluator_test.cpp
  optimize/search/optimizer_test.cpp
  optimize/search/response_surface_test.cpp
  optimize/report/optimization_files_test.cpp
  optimize/report/report_test.cpp
  optimize/report/design_record_test.cpp
  optimize/report/markdown_html_test.cpp
  optimize/report/stress_pictures_test.cpp
  fuzz/corpus_replay_test.cpp
)
orthocast_test(tools_tests tools/orthocast_main_test.cpp)
target_link_libraries(tools_tests PRIVATE nlohmann_json::nlohmann_json)
if(ORTHOCAST_PETSC)  # `mpirun -n 2 orthocast analyze` in the CLI tests
  target_compile_definitions(tools_tests PRIVATE ORTHOCAST_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
add_dependencies(tools_tests orthocast)

# fem/ is tested alone: no geometry, no CGAL.
add_executable(fem_tests
  fem/material_test.cpp
  fem/tet_mesh_test.cpp
  fem/tet_element_test.cpp
  fem/linear_solver_test.cpp
  fem/cholmod_solver_test.cpp
  fem/petsc_solver_test.cpp
  fem/elasticity_test.cpp
  fem/boundary_loads_test.cpp
  fem/unknown_geometry_test.cpp
  fem/support_groups_test.cpp
  fem/layer_strength_test.cpp
  fem/shell_test.cpp
  fem/selectors_test.cpp
  fem/stress_measures_test.cpp
  fem/tetgen_mesher_test.cpp
  fem/analysis_test.cpp
  fem/size_estimate_test.cpp
  fem/hot_spot_test.cpp
  fem/round_holes_test.cpp
  fem/results_io_test.cpp
)
target_include_directories(fem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fem_tests PRIVATE orthocast_fem GTest::gtest_main)
if(ORTHOCAST_PETSC)  # the row distribution's own test includes PETSc's headers
  target_sources(fem_tests PRIVATE fem/petsc_rows_test.cpp fem/petsc_session_test.cpp)
  target_link_libraries(fem_tests PRIVATE PkgConfig::PETSC MPI::MPI_CXX)
endif()
gtest_discover_tests(fem_tests DISCOVERY_TIMEOUT 60)

# The iterative solver on two MPI ranks (root may run them only with OpenMPI's two consent variables).
if(ORTHOCAST_PETSC)
  add_executable(fem_parallel_tests fem/petsc_solver_test.cpp fem/parallel_test_main.cpp)
  target_include_directories(fem_parallel_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fem_parallel_tests PRIVATE orthocast_fem GTest::gtest)
  add_test(NAME IterativeSolver.OnTwoMpiRanks
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe $<TARGET_FILE:fem_parallel_tests>)
  set_tests_properties(IterativeSolver.OnTwoMpiRanks PROPERTIES
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1" PROCESSORS 2)
endif()

# libFuzzer targets (-DORTHOCAST_FUZZ=ON with clang; validation/fuzz.sh runs them): one per reader / parser.
if(ORTHOCAST_FUZZ)
  foreach(target scan_reader design_config load_cases)
    add_executable(fuzz_${target} fuzz/fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE orthocast_optimize)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
