// The fuzzers' entry points: bytes in, and only a clean error (std::exception from the readers and parsers)
// or a result out. libFuzzer drives them (fuzz_*.cpp, ORTHOCAST_FUZZ builds); corpus_replay_test.cpp replays
// the committed corpus through the same functions in every build, sanitized or not.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "geometry/mesh_io.hpp"
#include "geometry/scan_import.hpp"
#include "optimize/config/config.hpp"
#include "optimize/load_case/analysis_spec.hpp"

namespace orthocast::fuzz {

/// A scan file: the first byte picks the format (by the extension the readers dispatch on), the rest is the
/// file. It is read (read_polygon_soup) and, when it reads, imported as a scan (validation and repair).
inline int scan_reader(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".stl", ".obj", ".ply", ".off"};
  // One file per process (libFuzzer runs inputs one after another in a process), in memory where possible.
  const std::filesystem::path dir = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
  const std::filesystem::path file =
      dir / ("orthocast-fuzz-" + std::to_string(::getpid()) + kExtensions[data[0] % 4]);
  {
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    const geometry::PolygonSoup soup = geometry::read_polygon_soup(file);
    geometry::ImportParams params;
    params.min_extent_mm = 0;  // let odd sizes through to the repair: that is what is being fuzzed
    params.max_extent_mm = 1e30;
    params.smoothing.refine_edge_mm = 1e30;  // no remesh: keeps an input fast
    geometry::import_scan(soup, params);
  } catch (const std::exception&) {
  }
  std::error_code ec;
  std::filesystem::remove(file, ec);
  return 0;
}

/// A design config (JSON text).
inline int design_config(const std::uint8_t* data, std::size_t size) {
  try {
    const optimize::DesignConfig c =
        optimize::parse_design_config(std::string(reinterpret_cast<const char*>(data), size));
    optimize::design_config_json(c);  // the echo must work for anything that parsed
  } catch (const std::exception&) {
  }
  return 0;
}

/// A load-case file (loads.json).
inline int load_cases(const std::uint8_t* data, std::size_t size) {
  try {
    const fem::AnalysisSpec s =
        optimize::parse_analysis_spec(std::string(reinterpret_cast<const char*>(data), size));
    optimize::analysis_spec_json(s);
  } catch (const std::exception&) {
  }
  return 0;
}

}  // namespace orthocast::fuzz
