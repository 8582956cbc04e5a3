// Random in-range configs through the design pipeline: how often each outcome occurs, and why.
//   config_sweep SCAN BASE_CONFIG.json [--count N] [--seed S] [--verbose] [--dump DIR]
// Every config is the base config (clip planes, marker) with these keys drawn uniformly inside the ranges
// the README documents: solid.thickness_mm 1.5-4, solid.step_mm 0.5-1.5, flare.band_mm 2-8,
// flare.max_coefficient 1-1.3, remesh.target_edge_mm 0.8-2, margin_mm 8-25 (each end),
// ventilation.hole_diameter_mm 1.5-6, holes_per_row 4-20, row_spacing_mm 5-15, blank_angle_deg 10-60,
// gap.width_mm 1-4. Outcomes: valid (closed, manifold, outward, no self-intersection), refused (bad input:
// std::invalid_argument, the CLI's exit 2), no solid (std::runtime_error, exit 3), crash (anything else).
// Prints one line per config with --verbose, then the tally per outcome and per message (numbers stripped);
// --dump DIR writes the config of every run that did not give a valid cast (DIR/config_<n>.json), to replay
// with design_benchmark.
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <string>

#include "geometry/scan_import.hpp"
#include "optimize/config/config.hpp"
#include "optimize/pipeline/design.hpp"

namespace {

using orthocast::optimize::DesignConfig;

DesignConfig draw(const DesignConfig& base, std::mt19937& rng) {
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  DesignConfig c = base;
  c.solid.thickness_mm = uniform(1.5, 4.0);
  c.solid.step_mm = uniform(0.5, 1.5);
  c.flare.band_mm = uniform(2.0, 8.0);
  c.flare.max_coefficient = uniform(1.0, 1.3);
  c.remesh.target_edge_mm = uniform(0.8, 2.0);
  c.margin_mm = {uniform(8, 25), uniform(8, 25)};
  c.ventilation.hole_diameter_mm = uniform(1.5, 6.0);
  c.ventilation.holes_per_row = std::uniform_int_distribution<int>(4, 20)(rng);
  c.ventilation.row_spacing_mm = uniform(5, 15);
  c.ventilation.blank_angle_deg = uniform(10, 60);
  c.gap.width_mm = uniform(1, 4);
  return c;
}

std::string describe(const DesignConfig& c) {
  return fmt::format(
      "t {:.2f} step {:.2f} band {:.1f} b {:.2f} edge {:.2f} margins {:.0f}/{:.0f} d {:.2f} m {} rows {:.1f} "
      "theta {:.0f} gap {:.2f}",
      c.solid.thickness_mm, c.solid.step_mm, c.flare.band_mm, c.flare.max_coefficient,
      c.remesh.target_edge_mm, c.margin_mm[0], c.margin_mm[1], c.ventilation.hole_diameter_mm,
      c.ventilation.holes_per_row, c.ventilation.row_spacing_mm, c.ventilation.blank_angle_deg,
      c.gap.width_mm);
}

// Where a folded solid's self-intersections are: near a hole's edge, the gap's, a rim, or elsewhere.
std::string fold_sites(const orthocast::optimize::DesignResult& r, const DesignConfig& c) {
  using orthocast::geometry::Vec3;
  std::map<std::string, int> where;
  for (const orthocast::geometry::CastSolid* solid : {&r.solid, &r.fea_model})
    for (const Vec3& x : solid->report.self_intersection_sites) {
      std::string site = "elsewhere";
      const auto& ends = r.fine_clip.ends;
      const double rim =
          std::min(std::abs(ends.first.signed_distance(x)), std::abs(ends.second.signed_distance(x)));
      if (rim < c.flare.band_mm + c.solid.thickness_mm) site = "rim/flare band";
      if (r.pattern) {
        for (const auto& h : r.pattern->holes)
          if ((x - h.centre).norm() < 0.5 * c.ventilation.hole_diameter_mm + c.solid.thickness_mm + 1)
            site = "hole edge";
        for (const Vec3& q : r.pattern->gap.path)
          if ((x - q).norm() < 0.5 * c.gap.width_mm + c.solid.thickness_mm + 1) site = "gap edge";
      }
      ++where[site];
    }
  std::string out;
  for (const auto& [site, n] : where) out += fmt::format("{}{} {}", out.empty() ? "" : ", ", n, site);
  return out;
}

// The message's kind: its text with the numbers replaced, so that counts group by cause.
std::string kind_of(const std::string& message) {
  static const std::regex number(R"(-?[0-9]+(\.[0-9]+)?(e[-+]?[0-9]+)?)");
  return std::regex_replace(message, number, "#");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s SCAN BASE_CONFIG.json [--count N] [--seed S] [--verbose] [--dump DIR]\n",
                 argv[0]);
    return 1;
  }
  int count = 50;
  unsigned seed = 1;
  bool verbose = false;
  std::string dump;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--count" && i + 1 < argc) count = std::max(1, std::atoi(argv[++i]));
    if (a == "--seed" && i + 1 < argc) seed = static_cast<unsigned>(std::atoi(argv[++i]));
    if (a == "--verbose") verbose = true;
    if (a == "--dump" && i + 1 < argc) dump = argv[++i];
  }
  using namespace orthocast;
  try {
    const DesignConfig base = optimize::load_design_config(argv[2]);
    const geometry::ImportedScan scan = geometry::import_scan(argv[1], optimize::scan_import_params(base));
    std::mt19937 rng(seed);
    std::map<std::string, int> outcomes, messages;
    double seconds = 0;
    int resolved = 0;  // valid casts whose shells overlapped and were resolved
    for (int i = 0; i < count; ++i) {
      const DesignConfig c = draw(base, rng);
      std::string outcome, message;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        const optimize::DesignResult r = optimize::run_design(scan, c);
        try {
          optimize::require_valid_solid(r);
        } catch (const std::runtime_error&) {
          if (verbose) message = "[" + fold_sites(r, c) + "] ";
          throw;
        }
        outcome = "valid";
        if (r.solid.overlapping_pairs_resolved > 0 || r.fea_model.overlapping_pairs_resolved > 0) {
          ++resolved;
          if (verbose)
            message = fmt::format("overlaps resolved: {} cast, {} fea model pairs",
                                  r.solid.overlapping_pairs_resolved, r.fea_model.overlapping_pairs_resolved);
        }
      } catch (const std::invalid_argument& e) {
        outcome = "refused (exit 2)", message = e.what();
      } catch (const std::runtime_error& e) {
        outcome = "no solid (exit 3)", message += e.what();
      } catch (const std::exception& e) {
        outcome = "crash", message = e.what();
      }
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      seconds += s;
      ++outcomes[outcome];
      if (!dump.empty() && outcome != "valid") {
        std::filesystem::create_directories(dump);
        std::ofstream(std::filesystem::path(dump) / fmt::format("config_{}.json", i + 1))
            << optimize::design_config_json(c) << '\n';
      }
      if (!message.empty() && outcome != "valid") ++messages[outcome + ": " + kind_of(message)];
      if (verbose)
        std::printf("%3d %-18s %5.1f s  %s%s%s\n", i + 1, outcome.c_str(), s, describe(c).c_str(),
                    message.empty() ? "" : "  | ", message.c_str());
      std::fflush(stdout);
    }
    std::printf("\nconfig sweep: %s, seed %u, %d configs, %.0f s (%.1f s per config)\n", argv[1], seed, count,
                seconds, seconds / count);
    for (const auto& [o, n] : outcomes)
      std::printf("  %-18s %4d  (%.1f %%)\n", o.c_str(), n, 100.0 * n / count);
    std::printf(
        "  of the valid: %d (%.1f %%) with overlapping shells resolved (their union, or a local repair)\n",
        resolved, 100.0 * resolved / count);
    for (const auto& [m, n] : messages) std::printf("  %4d x %s\n", n, m.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "config_sweep: %s\n", e.what());
    return 2;
  }
}
