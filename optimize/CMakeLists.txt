# orthocast_optimize: everything above geometry/ and fem/, one room per responsibility:
#   config/     the design config, one schema table per section (parse, range checks, echo)
#   pipeline/   the design pipeline (stages + clock) and the analysis of a solid file, with their outputs
#   load_case/  the load-case kinds (one file each, registered in load_case_kinds.cpp), the paper's case on the
#               fea model, the search models, and the load-case file format of `orthocast analyze`
#   search/     the design-variable table, the evaluator and the optimizer (NLopt)
#   report/     optimum.json, history, the Markdown/HTML report and its stress pictures
find_package(PkgConfig REQUIRED)
pkg_check_modules(MD4C_HTML REQUIRED IMPORTED_TARGET md4c-html)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of the design record's inputs

# The commit this build is made from (the design record's software.commit), written at every build.
set(ORTHOCAST_BUILD_COMMIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/build_commit.cpp)
add_custom_target(orthocast_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${ORTHOCAST_BUILD_COMMIT_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/config/build_commit.cmake
  BYPRODUCTS ${ORTHOCAST_BUILD_COMMIT_CPP}
  COMMENT "" VERBATIM)

add_library(orthocast_optimize
  config/json_schema.cpp
  config/materials.cpp
  config/config.cpp
  config/config_reference.cpp
  pipeline/design.cpp
  pipeline/design_outputs.cpp
  pipeline/solid_analysis.cpp
  pipeline/slicer.cpp
  pipeline/output_folder.cpp
  pipeline/subprocess.cpp
  load_case/paper_load_case.cpp
  load_case/analysis_spec.cpp
  load_case/search_patch.cpp
  load_case/shell_model.cpp
  load_case/load_case_kinds.cpp
  load_case/hole_pressure.cpp
  load_case/rim_case_kind.cpp
  load_case/rim_force.cpp
  load_case/rim_torque.cpp
  search/design_variables.cpp
  search/evaluator.cpp
  search/optimizer.cpp
  search/response_surface.cpp
  report/optimization_files.cpp
  report/markdown_html.cpp
  report/stress_pictures.cpp
  report/report.cpp
  report/design_record.cpp
  ${ORTHOCAST_BUILD_COMMIT_CPP}
)
add_dependencies(orthocast_optimize orthocast_build_commit)
target_include_directories(orthocast_optimize PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(orthocast_optimize PRIVATE ORTHOCAST_VERSION="${PROJECT_VERSION}")
target_link_libraries(orthocast_optimize PUBLIC orthocast_geometry orthocast_fem
                      PRIVATE nlohmann_json::nlohmann_json NLopt::nlopt fmt::fmt PkgConfig::MD4C_HTML OpenMP::OpenMP_CXX
                      OpenSSL::Crypto)
