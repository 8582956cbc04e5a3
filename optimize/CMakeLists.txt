# orthocast_optimize: the config, the design pipeline that chains the geometry stages, and (later) the
# FEA-driven optimizer. Sits above geometry/ and fem/.
add_library(orthocast_optimize
  config.cpp
  config_json.cpp
  design.cpp
  analysis.cpp
  optimizer.cpp
  report.cpp
)
target_include_directories(orthocast_optimize PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(orthocast_optimize PUBLIC orthocast_geometry orthocast_fem PRIVATE nlohmann_json::nlohmann_json NLopt::nlopt)
