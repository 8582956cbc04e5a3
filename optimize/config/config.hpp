// The design config: one typed parameter struct per stage, loaded from JSON with defaults and range
// checks, and written back (defaults filled in) into every output so each result can be reproduced.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fem/material.hpp"
#include "fem/stress_measures.hpp"
#include "geometry/centerline.hpp"
#include "geometry/fine_clip.hpp"
#include "geometry/flare.hpp"
#include "geometry/mesh.hpp"
#include "geometry/print_pose.hpp"
#include "geometry/remesh.hpp"
#include "geometry/scan_import.hpp"
#include "geometry/solid.hpp"
#include "geometry/surface_pattern.hpp"
#include "optimize/search/design_variables.hpp"

namespace orthocast::optimize {

/// The paper's load case for fea_model.stl (written to loads.json): pressure on the outer surface in a ring
/// around the holes, the two end rims fixed. The paper does not give the loaded area, so it is a choice.
struct LoadParams {
  double pressure_mpa = 3.0;             ///< paper: 3 MPa
  double ring_mm = 1.5;                  ///< width of the loaded ring around each hole's edge, mm
  int holes = -1;                        ///< rings around all holes (-1) or the N holes nearest `center`
  std::optional<geometry::Vec3> center;  ///< for `holes` = N; default: the middle of the centerline
};

class LoadCaseKind;  // optimize/load_case/load_case_kind.hpp
/// The paper's kind (the first registered): a case nobody set the kind of.
const LoadCaseKind& default_load_case_kind();
class JsonReader;  // optimize/config/json_schema.hpp

/// The "load" section's keys (pressure_mpa, ring_mm, holes, center) read from `section` over `defaults`
/// (range-checked, named by their key path), and written back: a case on the holes takes them in its item.
LoadParams read_load_params(const JsonReader& section, LoadParams defaults);
nlohmann::json load_params_json(const LoadParams& load);

/// One named load case of a design (config "load_cases"): its kind (load_case_kind.hpp: what each kind
/// applies and which of these parameters it reads and writes) and the kinds' parameters.
struct LoadCaseParams {
  std::string name;
  const LoadCaseKind* kind = &default_load_case_kind();  ///< one of load_case_kinds(), never null
  LoadParams pressure;  ///< a case on the holes: pressure_mpa, ring_mm, holes, center
  double force_n = 0;   ///< a rim force's magnitude, N
  /// A rim force's direction named in the cast's frame at the distal rim ("toward_marker",
  /// "away_from_marker", "across_positive" = axis x toward_marker, "across_negative"; axis from the proximal
  /// to the distal end), or, when empty, `direction_vector` in scan coordinates.
  std::string direction;
  geometry::Vec3 direction_vector = geometry::Vec3::Zero();
  double torque_nmm = 0;                      ///< a rim torque about the axis (right-handed), N mm
  std::optional<double> max_displacement_mm;  ///< this case's own limit in `optimize` (default: optimize's)

  /// Whether it loads rings round the ventilation holes (the paper's kind of case) rather than the rims.
  bool loads_hole_rings() const;
  /// Its kind's name.
  const char* kind_name() const;
};

/// `orthocast optimize`: minimum cast mass subject to the safety factor and displacement limits.
struct OptimizeSettings {
  /// The variables the search varies and their ranges, by name in design_variables() (optimize.variables):
  /// the rows searched by default unless the config gives others too (DesignSpace).
  std::map<std::string, std::array<double, 2>> ranges = default_variable_ranges();
  double min_safety_factor = 3.0;    ///< yield / max von Mises (Gauss points) at least this
  double max_displacement_mm = 4.9;  ///< the paper's allowable deformation
  int max_evaluations = 60;
  double time_limit_s = 1800;
  double coarse_max_edge_mm =
      3.0;  ///< surface edge (and tet size) of the search; the optimum is re-checked at remesh.target_edge_mm
  /// > 0: the search analyses the fea model within this radius of the loaded holes, the cut clamped
  /// (search_patch.hpp; needs load.holes > 0); 0: the whole cast.
  double search_patch_radius_mm = 20.0;
  /// > 0: the FE edge at the loaded holes of the whole-cast check (finer than the search's
  /// fea.hole_edge_mm, so that the verified safety factor is the converged one); 0: fea.hole_edge_mm.
  double check_hole_edge_mm = 0.0;
  /// The check's whole-cast model: its surface remesh and FE edge. Negative (the default, "auto"): the
  /// largest of coarse_max_edge_mm, 0.8 x the design's wall and the config's own sizes
  /// (remesh.target_edge_mm, fea.max_edge_mm) - the whole cast places each case's hot spot and drives that
  /// case's submodel, where the mesh is halved (the verified figure and its error bar), so the check's cost
  /// does not grow with a fine remesh or a thick wall; 0: the config's own sizes; > 0: this edge.
  /// best/cast.stl is always built at the config's own remesh.
  double check_max_edge_mm = -1;
  /// The check's edge for a design of wall `thickness_mm` whose config asks `remesh_mm` and `fea_mm`; 0 when
  /// the config's own sizes apply (check_max_edge_mm = 0).
  double check_edge_mm(double thickness_mm, double remesh_mm, double fea_mm) const;
  /// The search's models: true ("auto"): the patch for the one case on a few holes and the
  /// thin-shell model for the rim cases (shell_model.hpp), each calibrated against the whole cast; false
  /// ("whole_cast"): every search evaluation analyses the whole solid cast.
  bool search_models = true;
};

/// How the paper's load case is meshed (loads.json's "mesh").
struct FeaMeshSettings {
  double max_edge_mm = 1.5;  ///< target tet edge
  /// false: the fea model's triangles are the FE boundary faces (the surface remesh sets the FE size
  /// at the surface); true: TetGen splits them in their planes (same geometry) to reach max_edge_mm.
  bool refine_surface = true;
  /// > 0: target edge on and near the loaded holes' edges, where the peak stress sits (needs
  /// refine_surface); 0: no local refinement.
  double hole_edge_mm = 0;
  /// With refine_surface: every hole's wall is mapped from its facets onto its circle as the surface is
  /// split (fem/round_holes.hpp), so the FE model's holes are round to the FE size.
  bool round_holes = true;
  /// The stress the safety factor uses, and the averaging ball's radius (see fem::SafetyBasis).
  fem::SafetyBasis safety_factor_basis = fem::SafetyBasis::nodal_peak;
  double stress_average_radius_mm = 0.5;
  /// Band next to the fixed rims left out of the safety factor (fem::AnalysisSpec); negative = three
  /// wall thicknesses (solid.thickness_mm), the default.
  double exclude_near_supports_mm = -1;
  /// The band in mm for a wall of `thickness_mm`.
  double support_band_mm(double thickness_mm) const {
    return exclude_near_supports_mm < 0 ? 3.0 * thickness_mm : exclude_near_supports_mm;
  }
};

/// "scan": how the region of the scan between the clip planes is repaired and smoothed (stage 0).
struct ScanSettings {
  geometry::ScanRepairParams repair;
  geometry::ScanSmoothingParams smoothing;
  double region_margin_mm = 10.0;  ///< the scan is kept this far beyond the clip planes (repair support)
};

/// "record": who and what the design record is for (design_record.json; free text, never required).
struct RecordSettings {
  std::string patient_code;  ///< the patient's code or acronym (never a name the record need not hold)
  std::string prescriber;    ///< the prescribing clinician
  std::string device = "patient-specific ventilated cast (orthosis), printed from a 3D scan of the limb";
  std::string intended_use;  ///< e.g. "immobilisation of a distal radius fracture, 6 weeks"
};

struct DesignConfig {
  std::string units = "mm";  ///< unit of the scan file and of the clip points: mm, cm, m or in
  ScanSettings scan;
  std::array<geometry::Plane, 2>
      clip;  ///< required: raw clip planes, normals into the kept part (scan units)
  geometry::CenterlineParams centerline;
  geometry::FineClipParams fine_clip;
  geometry::FlareParams flare;
  geometry::RemeshParams remesh;
  /// "clearance_mm": the cast's inner surface this far outside the skin (padding, and the swelling the cast
  /// must accommodate): the remeshed skin offset outward before the pattern, by the solid's offset (eq. 3).
  double clearance_mm = 0.0;
  std::optional<geometry::Vec3>
      marker;  ///< user point of the blank strip and gap (scan units); none = no pattern
  std::array<double, 2> margin_mm{15, 15};  ///< centerline length kept free of holes at each end
  geometry::VentilationParams ventilation;
  geometry::GapParams gap;
  geometry::SolidParams solid;
  fem::Material material;
  LoadParams load;
  /// "load_cases": the design's load cases; empty: the paper's case alone, from `load`.
  std::vector<LoadCaseParams> load_cases;
  /// "load_preset": "clinical" adds 400 N on the distal rim in the four directions across the axis and
  /// ±1 N m about it (the forearm-cast literature's set) to the cases; "none" adds nothing.
  std::string load_preset = "none";
  /// "proximal_rim": which rim is fixed in the rim cases: 0 = the first clip plane's ("first"), 1 = "second".
  int proximal_rim = 0;
  FeaMeshSettings fea;              ///< "fea": the FE mesh written into loads.json
  geometry::PrintPoseParams print;  ///< "print": how cast_print.stl stands on the bed
  RecordSettings record;            ///< "record": the design record's patient, prescriber and device
  OptimizeSettings optimize;

  /// Factor from `units` to mm.
  double unit_scale_to_mm() const;
};

/// Stage 0's parameters: the units, the region between the clip planes (in mm) and the scan settings.
geometry::ImportParams scan_import_params(const DesignConfig& config);

/// The design's load cases with every default applied: `load_cases` (or the paper's case from `load`) and
/// the preset's cases after them.
std::vector<LoadCaseParams> design_load_cases(const DesignConfig& config);

struct KeyReference;  // optimize/config/json_schema.hpp
/// Every config key (nested ones by their dotted path) with what it accepts, in the schema's order.
std::vector<KeyReference> config_keys();
/// The config reference as a Markdown table - key, default, accepted values, meaning - README.md's table,
/// made from the schema (config_reference.cpp). @throws std::logic_error if a key has no meaning written for
/// it.
std::string config_reference_markdown();

/// Parses a JSON config. Every key except "clip" is optional; unknown keys are rejected by name.
/// @throws std::invalid_argument naming the key, the problem and the accepted range.
DesignConfig parse_design_config(const std::string& json_text);

/// Reads and parses a config file. @throws std::invalid_argument (missing file, bad JSON, bad values).
DesignConfig load_design_config(const std::filesystem::path& path);

/// The config as applied, every default filled in, as JSON text (round-trips through parse_design_config).
std::string design_config_json(const DesignConfig& config, int indent = 2);

}  // namespace orthocast::optimize
