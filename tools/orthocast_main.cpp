// orthocast command line: parses arguments, calls the pipeline, reports. No algorithm lives here.
//
// Exit codes: 0 success, 1 usage error, 2 bad input (file, config, geometry), 3 the pipeline could not
// produce a valid result, 4 internal error, 5 optimize found no feasible design, 6 --time-limit reached.
// Every command writes into a staging folder and swaps it in at the end (OutputFolder): a run that fails,
// times out or is killed leaves the output folder as it was.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "fem/parallel.hpp"
#include "optimize/config/config.hpp"
#include "optimize/load_case/analysis_spec.hpp"
#include "optimize/load_case/load_case_kind.hpp"
#include "optimize/pipeline/design.hpp"
#include "optimize/pipeline/design_outputs.hpp"
#include "optimize/pipeline/output_folder.hpp"
#include "optimize/pipeline/solid_analysis.hpp"
#include "optimize/report/design_record.hpp"
#include "optimize/report/report.hpp"
#include "optimize/search/optimizer.hpp"
#include "optimize/version.hpp"

namespace {

using orthocast::optimize::DesignObserver;
using orthocast::optimize::OutputFolder;

// --time-limit: a run still going after its limit stops with exit code 6. The staging folder is removed and
// the output folder is as it was (nothing was swapped in). No stage needs to cooperate, so a stage that
// would spin on a degenerate input is stopped too.
class TimeLimit {
 public:
  TimeLimit(double seconds, const OutputFolder& out) {
    if (!(seconds > 0)) return;
    thread_ = std::thread([this, seconds, staging = out.staging()] {
      std::unique_lock lock(mutex_);
      if (done_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return finished_; })) return;
      std::error_code ec;
      std::filesystem::remove_all(staging, ec);
      std::fprintf(stderr,
                   "\northocast: error: --time-limit of %g s reached; nothing was written (raise the "
                   "limit, or coarsen remesh.target_edge_mm / mesh.max_edge_mm)\n",
                   seconds);
      std::fflush(stderr);
      std::_Exit(6);
    });
  }
  ~TimeLimit() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard lock(mutex_);
      finished_ = true;
    }
    done_.notify_one();
    thread_.join();
  }

 private:
  std::mutex mutex_;
  std::condition_variable done_;
  bool finished_ = false;
  std::thread thread_;
};

// Stage lines on stderr, and a progress bar on long stages when stderr is a terminal.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool quiet) : quiet_(quiet), tty_(isatty(fileno(stderr))) {}
  DesignObserver observer() {
    DesignObserver o;
    if (quiet_) return o;
    o.on_stage = [this](std::string_view stage, int index, int count) {
      finish_line();
      std::fprintf(stderr, "[%d/%d] %.*s", index, count, static_cast<int>(stage.size()), stage.data());
      start_ = std::chrono::steady_clock::now();
      open_ = true;
    };
    o.on_progress = [this](double f) {
      if (!tty_ || !open_) return;
      const int width = 30, filled = static_cast<int>(f * width + 0.5);
      std::fprintf(stderr, "\r\033[K  [%.*s%.*s] %3d%%", filled, "##############################",
                   width - filled, "..............................", static_cast<int>(f * 100 + 0.5));
    };
    return o;
  }
  void finish_line() {
    if (!open_) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (tty_) std::fprintf(stderr, "\r\033[K");
    std::fprintf(stderr, "%s %.2f s\n", tty_ ? "" : "", s);
    open_ = false;
  }

 private:
  bool quiet_, tty_;
  bool open_ = false;
  std::chrono::steady_clock::time_point start_;
};

void analyze_into(const std::string& solid, const std::string& loads, const std::filesystem::path& staging,
                  const std::string& outdir, bool export_ccx, bool quiet,
                  const std::optional<orthocast::optimize::SliceReport>& print = std::nullopt);

// `orthocast design`'s arguments.
struct DesignCommand {
  std::string scan, config, outdir;
  bool keep_stages = false, quiet = false, analyze = false, export_ccx = false, slice = false,
       record_pdf = false;
  double time_limit_s = 0;
};

CLI::App* add_design_command(CLI::App& app, DesignCommand& d) {
  CLI::App* design =
      app.add_subcommand("design", "scan -> closed, flared cast solid (cast.stl, design.json)");
  design->add_option("scan", d.scan, "limb scan: STL (binary/ASCII), OBJ or PLY")->required();
  design->add_option("--config,-c", d.config, "JSON config (see tools/examples/forearm.json)")->required();
  design->add_option("-o,--output", d.outdir, "output folder (created if missing)")->required();
  design->add_flag("--keep-stages", d.keep_stages, "also write every stage's mesh and the centerline (.vtk)");
  design->add_flag("--quiet,-q", d.quiet, "no progress on stderr");
  design->add_flag("--analyze", d.analyze, "then run `orthocast analyze` on fea_model.stl with loads.json");
  design->add_flag("--export-ccx", d.export_ccx, "with --analyze: also write the CalculiX deck model.inp");
  design
      ->add_option("--time-limit", d.time_limit_s,
                   "stop with exit code 6 after this many seconds (wall clock), writing nothing")
      ->check(CLI::NonNegativeNumber);
  design->add_flag(
      "--record-pdf", d.record_pdf,
      "also print the design record to design_record.pdf (needs Chromium: apt-get install chromium)");
  design->add_flag("--slice", d.slice,
                   "slice cast_print.stl with PrusaSlicer (if installed): filament mass and print time into "
                   "design.json");
  return design;
}

// The design's one-paragraph summary on stderr: the cast's checks, the holes and load cases, the print pose.
void print_design_summary(const orthocast::optimize::DesignResult& result,
                          const orthocast::optimize::DesignConfig& config, const std::string& outdir) {
  const auto& s = result.solid.report;
  std::fprintf(stderr,
               "cast: %zu triangles, closed %s, self-intersections %zu, volume %.0f mm3, mass %.1f g (%s), "
               "thickness %.2f mm (measured %.2f-%.2f mm), centerline %.1f mm; %.2f s\nwrote %s/cast.stl, "
               "%s/design.json\n",
               s.triangles, s.closed ? "yes" : "no", s.self_intersections, s.volume_mm3, result.mass_g,
               config.material.name.c_str(), config.solid.thickness_mm, result.solid.thickness_min_mm,
               result.solid.thickness_max_mm, result.fine_clip.centerline.length_mm, result.total_seconds,
               outdir.c_str(), outdir.c_str());
  if (result.solid.overlapping_pairs_resolved > 0)
    std::fprintf(stderr,
                 "note: the outer shell met itself at %zu triangle pairs (a crease sharper than the wall is "
                 "thick); the cast is the union of the overlapping wall\n",
                 result.solid.overlapping_pairs_resolved);
  if (result.pattern) {
    std::string cases;
    for (const auto& c : result.cases) {
      cases += (cases.empty() ? "" : ", ") + c.params.name;
      if (c.params.loads_hole_rings()) {
        char loaded[80];
        std::snprintf(loaded, sizeof loaded, " (%.1f mm2 loaded, %.0f N)", c.holes.loaded_area_mm2,
                      c.holes.total_force_n);
        cases += loaded;
      }
    }
    std::fprintf(stderr, "holes: %zu (%d dropped), gap %.1f mm; load cases: %s -> %s/loads.json\n",
                 result.pattern->holes.size(), result.pattern->holes_dropped, result.pattern->gap.length_mm,
                 cases.c_str(), outdir.c_str());
  } else if (!result.cases.empty()) {
    std::string cases;
    for (const auto& c : result.cases) cases += (cases.empty() ? "" : ", ") + c.params.name;
    std::fprintf(stderr, "no holes or gap; load cases: %s -> %s/loads.json\n", cases.c_str(), outdir.c_str());
  }
  const auto& p = result.print;
  std::fprintf(
      stderr,
      "print pose: standing on the %s rim, %.0f mm tall, %.0f mm2 needs support -> %s/cast_print.stl\n",
      p.rim == 0 ? "first" : "second", p.height_mm, p.support_area_mm2[p.rim], outdir.c_str());
  if (result.slice)
    std::fprintf(stderr, "PrusaSlicer: %.1f g of filament (%.0f mm3, %.3f x the cast), print time %s\n",
                 result.slice->filament_mass_g, result.slice->filament_volume_mm3,
                 result.slice->filament_volume_mm3 / result.solid.report.volume_mm3,
                 result.slice->print_time_text.c_str());
}

int run_design_command(const DesignCommand& d) {
  OutputFolder out(d.outdir);
  const TimeLimit limit(d.time_limit_s, out);
  const orthocast::optimize::DesignConfig config = orthocast::optimize::load_design_config(d.config);
  const auto slicer = orthocast::optimize::find_prusa_slicer();
  if (d.slice && !slicer)
    throw std::invalid_argument(
        "--slice needs PrusaSlicer: install it (apt-get install prusa-slicer) or drop --slice");
  const auto record_printer = orthocast::optimize::find_record_printer();
  if (d.record_pdf && !record_printer)
    throw std::invalid_argument(
        "--record-pdf needs Chromium to print the design record: install it (apt-get install chromium) "
        "or drop --record-pdf (design_record.html prints from any browser)");
  ProgressPrinter printer(d.quiet);
  auto result = orthocast::optimize::run_design(d.scan, config, printer.observer());
  printer.finish_line();
  if (d.slice) {
    if (!d.quiet)
      std::fprintf(stderr, "slicing cast_print.stl with PrusaSlicer (0.2 mm layers, 100 %% infill) ...\n");
    orthocast::optimize::slice_design(result, config, *slicer);
  }
  orthocast::optimize::write_design_outputs(out.staging(), d.scan, config, result, d.keep_stages);
  if (!d.quiet) print_design_summary(result, config, d.outdir);
  if (d.analyze) {
    if (result.cases.empty())
      throw std::invalid_argument(
          "--analyze needs a load case, and this cast has none: without ventilation holes (no \"marker\") "
          "the "
          "paper's case on the holes is empty; name cases on the rims in \"load_cases\" (" +
          orthocast::optimize::load_case_kind_list(orthocast::optimize::LoadedPart::rims) +
          "; directions as [x, y, z]: the preset's named ones need a marker)");
    analyze_into((out.staging() / "fea_model.stl").string(), (out.staging() / "loads.json").string(),
                 out.staging(), d.outdir, d.export_ccx, d.quiet, result.slice);
  }
  orthocast::optimize::write_design_record(out.staging(), d.scan);
  if (d.record_pdf) orthocast::optimize::write_design_record_pdf(out.staging(), *record_printer);
  if (!d.quiet)
    std::fprintf(stderr, "design record: %s/design_record.html, design_record.json%s\n", d.outdir.c_str(),
                 d.record_pdf ? ", design_record.pdf" : "");
  out.commit();
  return 0;
}

int run_analyze_command(const std::string& solid, const std::string& loads, const std::string& outdir,
                        bool export_ccx, bool quiet, double time_limit_s) {
  OutputFolder out(outdir);
  const TimeLimit limit(time_limit_s, out);
  analyze_into(solid, loads, out.staging(), outdir, export_ccx, quiet);
  out.commit();
  return 0;
}

void analyze_into(const std::string& solid, const std::string& loads, const std::filesystem::path& staging,
                  const std::string& outdir, bool export_ccx, bool quiet,
                  const std::optional<orthocast::optimize::SliceReport>& print) {
  const orthocast::fem::AnalysisSpec spec = orthocast::optimize::load_analysis_spec(loads);
  if (!quiet)
    std::fprintf(stderr, "analyze: meshing with TetGen, solving (this takes a while on a full cast)\n");
  const auto a = orthocast::optimize::analyze_solid_file(solid, spec);
  orthocast::optimize::write_analysis_outputs(staging, solid, spec, a, export_ccx);
  orthocast::optimize::write_analysis_report(staging, solid, spec, a, print);
  if (!quiet) {
    const auto& r = a.fea;
    std::fprintf(stderr,
                 "mesh: %zu nodes, %zu elements (%s), %zu dofs; loaded area %.1f mm2, applied force %.1f N\n"
                 "max displacement %.4f mm; max von Mises %.2f MPa (Gauss points), %.2f MPa (nodal), %.2f "
                 "MPa (%.2g mm ball "
                 "average); min safety factor "
                 "%.2f (allowable %.0f MPa); equilibrium error %.1e; %.1f s\nwrote %s/fea.json, %s/fea.vtu, "
                 "report.md, report.html%s\n",
                 r.mesh.nodes.size(), r.mesh.element_count(),
                 r.mesh.nodes_per_element == 10 ? "C3D10" : "C3D4", r.solution().dofs,
                 r.governing().loaded_area_mm2, r.solution().applied_force.norm(), r.max_displacement_mm,
                 r.max_von_mises_gauss_mpa, r.max_von_mises_nodal_mpa, r.max_von_mises_averaged_mpa,
                 spec.stress_average_radius_mm, r.min_safety_factor, spec.material.allowable(),
                 r.solution().equilibrium_error, r.total_s, outdir.c_str(), outdir.c_str(),
                 export_ccx ? (", " + outdir + "/model.inp").c_str() : "");
  }
}

// Ctrl-C during `optimize`: the search stops at its next evaluation and writes the best verified design.
// A signal handler can only reach a flag with static storage; a second Ctrl-C kills as usual.
std::atomic<bool> optimize_interrupted{false};
extern "C" void on_sigint(int) {
  optimize_interrupted.store(true);
  std::signal(SIGINT, SIG_DFL);
}

// Exit code 5: the search found no design that meets the constraints (outputs report the closest one).
int run_optimize_command(const std::string& scan, const std::string& config_path, const std::string& outdir,
                         bool quiet) {
  OutputFolder out(outdir);
  const orthocast::optimize::DesignConfig config = orthocast::optimize::load_design_config(config_path);
  const auto imported =
      orthocast::geometry::import_scan(scan, orthocast::optimize::scan_import_params(config));
  std::signal(SIGINT, on_sigint);
  const auto result = orthocast::optimize::optimize_design(
      imported, config,
      [&](const std::string& line) {
        if (!quiet) std::fprintf(stderr, "%s\n", line.c_str());
      },
      &optimize_interrupted);
  std::signal(SIGINT, SIG_DFL);
  orthocast::optimize::write_optimization_outputs(out.staging(), scan, config, result);
  out.commit();
  const auto& o = result.optimum_full;
  if (!quiet) {
    std::fprintf(stderr,
                 "%s: %s -> %.1f g, SF %.2f, max displacement %.3f mm (full mesh); "
                 "start %.1f g, SF %.2f; %d evaluations, %s, %.0f s\nwrote %s/report.html, optimum.json, "
                 "history.csv, best/\n",
                 result.found_feasible ? "optimum" : "NO FEASIBLE DESIGN; closest",
                 orthocast::optimize::DesignSpace(config.optimize).describe(o.variables).c_str(), o.mass_g,
                 o.min_safety_factor, o.max_displacement_mm, result.start_full.mass_g,
                 result.start_full.min_safety_factor, result.evaluations, result.stop_reason.c_str(),
                 result.wall_s, outdir.c_str());
  }
  if (!result.found_feasible) {
    std::fprintf(stderr, "orthocast: no design in the ranges is feasible (binding: %s); see %s/report.md\n",
                 o.binding.c_str(), outdir.c_str());
    return 5;
  }
  return 0;
}

// The command's exit code; its error, if it throws, as one line with the exit code of its kind: 2 bad input
// (std::invalid_argument), 3 the pipeline could not make it (std::runtime_error), 4 anything else.
int exit_code_of(const std::function<int()>& command) {
  try {
    return command();
  } catch (const std::invalid_argument& e) {
    std::cerr << "\northocast: error: " << e.what() << '\n';
    return 2;
  } catch (const std::runtime_error& e) {
    std::cerr << "\northocast: failed: " << e.what() << '\n';
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "\northocast: internal error: " << e.what() << '\n';
    return 4;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Under `mpirun -n N`, ranks 1..N-1 only serve the iterative solver's distributed solves
  // (fem/parallel.hpp).
  const orthocast::fem::ParallelSession session;
  if (session.rank() > 0) return session.serve_solves();
  CLI::App app{
      "orthocast: patient-specific, ventilated 3D-printed orthopedic casts from limb scans (units: mm, MPa, "
      "N, g)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("orthocast ") + orthocast::optimize::orthocast_version());

  DesignCommand design_command;
  CLI::App* design = add_design_command(app, design_command);
  bool quiet = false;
  double analyze_time_limit = 0;

  std::string solid, loads, analyze_out;
  bool export_ccx = false;
  CLI::App* analyze = app.add_subcommand(
      "analyze", "closed solid + load case -> TetGen mesh, linear-elastic FEA (fea.json, fea.vtu)");
  analyze->add_option("solid", solid, "closed solid: STL, OBJ or PLY (e.g. a cast's fea_model.stl)")
      ->required();
  analyze->add_option("--loads,-l", loads, "load-case JSON (README: selectors, pressure, material, mesh)")
      ->required();
  analyze->add_option("-o,--output", analyze_out, "output folder (created if missing)")->required();
  analyze->add_flag("--export-ccx", export_ccx, "also write model.inp, a CalculiX deck of the same analysis");
  analyze->add_flag("--quiet,-q", quiet, "no progress on stderr");
  analyze
      ->add_option("--time-limit", analyze_time_limit,
                   "stop with exit code 6 after this many seconds (wall clock), writing nothing")
      ->check(CLI::NonNegativeNumber);

  std::string opt_scan, opt_config, opt_out;
  CLI::App* optimize = app.add_subcommand(
      "optimize", "the lightest safe cast: NLopt over hole diameter, holes per row, thickness, with FEA");
  optimize->add_option("scan", opt_scan, "limb scan: STL, OBJ or PLY")->required();
  optimize->add_option("--config,-c", opt_config, "JSON config with a marker and an \"optimize\" section")
      ->required();
  optimize->add_option("-o,--output", opt_out, "output folder (created if missing)")->required();
  optimize->add_flag("--quiet,-q", quiet, "no progress on stderr");

  CLI::App* reference = app.add_subcommand(
      "config", "the design config's reference: every key, its default, what it accepts and what it means");
  bool as_markdown = false;
  reference->add_flag("--reference", as_markdown, "print it as a Markdown table (README.md's)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return exit_code_of([&] {
    if (*design) return run_design_command(design_command);
    if (*analyze)
      return run_analyze_command(solid, loads, analyze_out, export_ccx, quiet, analyze_time_limit);
    if (*optimize) return run_optimize_command(opt_scan, opt_config, opt_out, quiet);
    if (!*reference) return 1;
    std::cout << orthocast::optimize::config_reference_markdown();
    return 0;
  });
}
