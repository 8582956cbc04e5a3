// Slicing the posed cast with PrusaSlicer (its command line, headless): what the printer will use and how
// long it will take, for design.json and the report.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace orthocast::optimize {

struct SliceSettings {
  double layer_height_mm = 0.2;
  double infill_percent = 100.0;  ///< rectilinear (PrusaSlicer's default gyroid stops at 99 %)
  double filament_density_g_cm3 = 0.90;
};

/// From the G-code PrusaSlicer writes (its "; filament used ..." and "; estimated printing time" lines).
struct SliceReport {
  std::string program;  ///< the slicer and its version line
  double layer_height_mm = 0;
  double infill_percent = 0;
  double filament_volume_mm3 = 0;  ///< extruded (perimeters, infill, skirt)
  double filament_mass_g = 0;
  double print_time_s = 0;      ///< PrusaSlicer's estimate (normal mode)
  std::string print_time_text;  ///< as PrusaSlicer writes it, e.g. "7h 54m 47s"
};

/// prusa-slicer on the PATH, if installed.
std::optional<std::filesystem::path> find_prusa_slicer();

/// Slices `stl` (a closed solid standing on the bed) with `slicer` into a temporary G-code file and reads the
/// figures back; the G-code is deleted.
/// @throws std::runtime_error naming the slicer's own error line when it refuses the part.
SliceReport slice_with_prusa_slicer(const std::filesystem::path& slicer, const std::filesystem::path& stl,
                                    const SliceSettings& settings);

/// "7h 54m 47s" (or "1d 2h 3m 4s", "12m 5s") in seconds; -1 when the text is not of that form.
double parse_print_time(const std::string& text);

}  // namespace orthocast::optimize
