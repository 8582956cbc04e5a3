add_executable(orthocast orthocast_main.cpp)
target_link_libraries(orthocast PRIVATE orthocast_optimize CLI11::CLI11)
