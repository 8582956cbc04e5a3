// Makes a depth camera's scan of a limb from a fine one: facets of EDGE mm, NOISE mm of jitter, a flap
// pinched on the vertex nearest a point (the defects of real low-cost scans; issue "real scans in").
// Usage: depth_camera_scan IN.stl OUT.stl EDGE_MM NOISE_MM PX PY PZ
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "geometry/mesh_io.hpp"
#include "geometry/scan_import.hpp"
#include "test_meshes.hpp"

int main(int argc, char** argv) {
  if (argc != 8) {
    std::fprintf(stderr, "usage: %s IN.stl OUT.stl EDGE_MM NOISE_MM PX PY PZ (mm)\n", argv[0]);
    return 1;
  }
  using namespace orthocast;
  try {
    geometry::ImportParams as_is;
    as_is.smoothing.steps = 0;
    const geometry::SurfaceMesh limb = geometry::import_scan(argv[1], as_is).mesh;
    const geometry::Vec3 pinch(std::atof(argv[5]), std::atof(argv[6]), std::atof(argv[7]));
    const geometry::SurfaceMesh scan =
        test::depth_camera_scan(limb, std::atof(argv[3]), std::atof(argv[4]), pinch);
    geometry::write_stl(argv[2], scan);
    std::printf("%s: %zu triangles, mean edge %.2f mm (input %zu triangles, %.2f mm)\n", argv[2],
                scan.triangles.size(), geometry::mean_edge_length(scan), limb.triangles.size(),
                geometry::mean_edge_length(limb));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "depth_camera_scan: %s\n", e.what());
    return 2;
  }
  return 0;
}
