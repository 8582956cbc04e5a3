add_executable(design_benchmark design_benchmark.cpp)
target_link_libraries(design_benchmark PRIVATE orthocast_optimize)
add_executable(config_sweep config_sweep.cpp)
target_link_libraries(config_sweep PRIVATE orthocast_optimize fmt::fmt)
add_executable(scan_matrix scan_matrix.cpp)
target_link_libraries(scan_matrix PRIVATE orthocast_optimize fmt::fmt)
# Plate-with-a-hole benchmark (fem/ alone; the plate comes from the tests' mesh helpers).
add_executable(kt_benchmark kt_benchmark.cpp)
target_include_directories(kt_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(kt_benchmark PRIVATE orthocast_fem)
# The optimizer's evaluation: evaluations per minute, stage shares, patch vs whole cast.
add_executable(search_benchmark search_benchmark.cpp)
target_link_libraries(search_benchmark PRIVATE orthocast_optimize fmt::fmt)
# The search strategy against an exhaustive grid on the same search model (the tests' tiny case, or a scan).
add_executable(search_vs_grid search_vs_grid.cpp)
target_include_directories(search_vs_grid PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(search_vs_grid PRIVATE orthocast_optimize fmt::fmt)
# A depth camera's scan (coarse facets, noise, a pinch) made from a fine one, for the scan-repair study.
add_executable(depth_camera_scan depth_camera_scan.cpp)
target_include_directories(depth_camera_scan PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(depth_camera_scan PRIVATE orthocast_geometry)
# The search models (patch, shell) against the whole solid cast, case by case over a list of designs.
add_executable(search_model_agreement search_model_agreement.cpp)
target_link_libraries(search_model_agreement PRIVATE orthocast_optimize fmt::fmt)
# Each case's hot-spot check on a submodel against the same check on the whole solid.
add_executable(submodel_agreement submodel_agreement.cpp)
target_link_libraries(submodel_agreement PRIVATE orthocast_optimize fmt::fmt)
