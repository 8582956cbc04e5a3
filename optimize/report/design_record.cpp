#include "optimize/report/design_record.hpp"

#include <fmt/format.h>
#include <openssl/evp.h>

#include <fstream>
#include <memory>
#include <nlopt.hpp>
#include <stdexcept>
#include <vector>

#include "fem/linear_solver.hpp"
#include "geometry/mesh_io.hpp"
#include "geometry/versions.hpp"
#include "optimize/config/json_schema.hpp"
#include "optimize/pipeline/subprocess.hpp"
#include "optimize/report/markdown_html.hpp"
#include "optimize/version.hpp"

namespace orthocast::optimize {
namespace {

using json = nlohmann::json;

// One SHA-256 digest, fed in pieces.
class Sha256 {
 public:
  Sha256() : ctx_(EVP_MD_CTX_new(), EVP_MD_CTX_free) {
    if (!ctx_ || EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr) != 1)
      throw std::runtime_error("SHA-256 is not available (OpenSSL's EVP_sha256)");
  }
  void add(const char* data, std::size_t size) { EVP_DigestUpdate(ctx_.get(), data, size); }
  std::string hex() {
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int size = 0;
    EVP_DigestFinal_ex(ctx_.get(), digest, &size);
    std::string out;
    for (unsigned int i = 0; i < size; ++i) out += fmt::format("{:02x}", digest[i]);
    return out;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, void (*)(EVP_MD_CTX*)> ctx_;
};

json read_json(const std::filesystem::path& path, const char* what) {
  return load_json_file<json>(path, what,
                              [what](const std::string& text) { return parse_json_text(text, what); });
}

json libraries() {
  json j = json::object();
  for (const auto& [name, version] : geometry::library_versions()) j[name] = version;
  for (const auto& [name, version] : fem::library_versions()) j[name] = version;
  j["NLopt"] =
      fmt::format("{}.{}.{}", nlopt::version_major(), nlopt::version_minor(), nlopt::version_bugfix());
  j["nlohmann_json"] = fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR,
                                   NLOHMANN_JSON_VERSION_PATCH);
  j["fmt"] = fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100);
  j["OpenSSL"] = OPENSSL_VERSION_TEXT;
  return j;
}

json solid_checks(const json& s) {
  json j;
  for (const char* key : {"closed", "manifold", "self_intersections", "components", "genus", "volume_mm3"})
    if (s.contains(key)) j[key] = s[key];
  return j;
}

// Each case's verification from fea.json: its safety factor (the governing criterion's), von Mises alone, the
// criterion, its error bar where the mesh was checked at its hot spot, its displacement and equilibrium.
json verification(const json& fea) {
  json v = {{"analysed", true},
            {"min_safety_factor", fea["results"]["min_safety_factor"]},
            {"safety_factor_basis", fea["results"].value("safety_factor_basis", "")},
            {"criterion", fea["results"].value("safety_factor_criterion_description", "")},
            {"mesh",
             {{"element_type", fea["mesh"].value("element_type", "")},
              {"elements", fea["mesh"].value("elements", 0)},
              {"dofs", fea["mesh"].value("dofs", 0)}}},
            {"cases", json::array()}};
  if (fea["results"].contains("governing_case")) v["governing_case"] = fea["results"]["governing_case"];
  if (fea["results"].contains("min_safety_factor_error"))
    v["min_safety_factor_error"] = fea["results"]["min_safety_factor_error"];
  const json cases =
      fea.contains("cases") ? fea["cases"] : json::array({{{"name", "load"}, {"results", fea["results"]}}});
  for (const json& c : cases) {
    const json& r = c["results"];
    json row = {
        {"name", c.value("name", "load")},
        {"kind", c.value("kind", "")},
        {"min_safety_factor", r["min_safety_factor"]},
        {"min_safety_factor_von_mises", r.value("min_safety_factor_von_mises", r["min_safety_factor"])},
        {"safety_factor_criterion", r.value("safety_factor_criterion", "von_mises")},
        {"max_displacement_mm", r["max_displacement_mm"]},
        {"equilibrium_error", r["equilibrium_error"]}};
    // One case: its error bar is the analysis's (fea.json keeps it in "results").
    const json& checked = r.contains("min_safety_factor_error") || cases.size() > 1 ? r : fea["results"];
    row["error"] = checked.contains("min_safety_factor_error") ? checked["min_safety_factor_error"] : json();
    v["cases"].push_back(row);
  }
  return v;
}

json assumptions(bool analysed) {
  json a = json::array(
      {"linear elastic, small displacements; the strengths are the material's (material.source), derated by "
       "material.allowable_mpa when given",
       "the supports are idealised (a clamped rim, a rigid limb under the load rings) and the safety factor "
       "leaves "
       "out a band next to them (fea.exclude_near_supports_mm), where the idealisation alone sets the stress",
       "the loads are the configured load cases (the paper's pressure on rings round the holes, the clinical "
       "rim forces and torques), not a measurement of this patient",
       "the cast's geometry is the scan's, offset by the clearance: a scan's error is the cast's fit error"});
  if (!analysed)
    a.push_back(
        "not analysed: run `orthocast design --analyze` (or `orthocast analyze`) for the verification");
  return a;
}

std::string md_text(const std::string& text) {  // user text inside Markdown: no markup, no table breaks
  std::string out;
  for (char c : text) {
    if (std::string("\\`*_[]<>|#").find(c) != std::string::npos) out += '\\';
    out += c == '\n' ? ' ' : c;
  }
  return out;
}

std::string cell(const json& v) {
  if (v.is_null()) return "-";
  if (v.is_string()) return md_text(v.get<std::string>());
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_float()) return fmt::format("{:.4g}", v.get<double>());
  return md_text(v.dump());
}

}  // namespace

std::string sha256_of_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::invalid_argument("'" + path.string() + "' cannot be read for its SHA-256; check the path");
  Sha256 digest;
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    digest.add(buffer.data(), static_cast<std::size_t>(in.gcount()));
  }
  return digest.hex();
}

std::string sha256_of_text(const std::string& text) {
  Sha256 digest;
  digest.add(text.data(), text.size());
  return digest.hex();
}

json design_record_json(const std::filesystem::path& folder, const std::filesystem::path& scan) {
  const json design = read_json(folder / "design.json", "design.json");
  // A cast without load cases (no holes, no rim cases) has no loads.json: no build direction then.
  const json loads = std::filesystem::exists(folder / "loads.json")
                         ? read_json(folder / "loads.json", "loads.json")
                         : json::object();
  const bool analysed = std::filesystem::exists(folder / "fea.json");
  const json& config = design["config"];
  json r;
  r["orthocast"] = output_header("design_record");
  r["units"] = {{"length", "mm"}, {"mass", "g"}, {"stress", "MPa"}, {"force", "N"}};
  r["record"] = config.value("record", json::object());
  r["inputs"] = {{"scan",
                  {{"file", scan.filename().string()},
                   {"size_bytes", std::filesystem::file_size(scan)},
                   {"sha256", sha256_of_file(scan)},
                   {"format", design["input"].value("format", "")},
                   {"triangles", design["input"].value("file_triangles", 0)}}},
                 {"config",
                  {{"sha256", sha256_of_text(config.dump(2))},
                   {"note",
                    "of the config as applied (design.json's \"config\" as JSON with 2-space indent, every "
                    "default filled in): it reproduces the design"}}}};
  r["software"] = {{"name", "orthocast"},
                   {"version", orthocast_version()},
                   {"commit", orthocast_build_commit()},
                   {"libraries", libraries()}};
  r["material"] = config["material"];
  const json& solid = design["solid"];
  r["design"] = {{"wall_mm", solid["thickness_mm"]},
                 {"measured_wall_mm", solid.value("measured_thickness_mm", json())},
                 {"clearance_mm", config.value("clearance_mm", 0.0)},
                 {"mass_g", solid["mass_g"]},
                 {"volume_mm3", solid["volume_mm3"]},
                 {"holes",
                  {{"count", design["holes"].value("count", 0)},
                   {"diameter_mm", design["holes"].value("diameter_mm", json())},
                   {"open_area_fraction", design["holes"].value("open_area_fraction", json())}}}};
  r["checks"] = {{"cast", solid_checks(solid)}, {"fea_model", solid_checks(design["fea_model"])}};
  json print = {{"file", design["print"].value("file", "cast_print.stl")},
                {"stands_on_rim", design["print"].value("stands_on_rim", "")},
                {"height_mm", design["print"].value("height_mm", 0.0)},
                {"support_area_mm2", design["print"].value("support_area_mm2", json())}};
  if (loads.contains("stress") && loads["stress"].contains("build_direction"))
    print["build_direction"] = loads["stress"]["build_direction"];
  if (design["print"].contains("slicer")) print["slicer"] = design["print"]["slicer"];
  r["print"] = print;
  r["verification"] = analysed ? verification(read_json(folder / "fea.json", "fea.json"))
                               : json{{"analysed", false}, {"cases", json::array()}};
  r["assumptions"] = assumptions(analysed);
  r["sign_off"] = {
      {"designed_by", ""},
      {"checked_by", ""},
      {"date", ""},
      {"statement",
       "This custom-made device conforms to the general safety and performance requirements, except: "
       "(state any not met and why)."}};
  return r;
}

std::string design_record_markdown(const json& r) {
  std::string md =
      "# Design record: custom-made orthopaedic cast\n\nLengths mm, masses g, stresses MPa, forces N. Made "
      "by "
      "orthocast " +
      cell(r["software"]["version"]) + " (commit " + cell(r["software"]["commit"]) +
      ") from the design's own outputs (design.json, loads.json, fea.json).\n\n";
  const json& record = r["record"];
  md += "## Device\n\n| item | as prescribed and made |\n|---|---|\n";
  md += "| patient code | " + cell(record.value("patient_code", "")) + " |\n";
  md += "| prescriber | " + cell(record.value("prescriber", "")) + " |\n";
  md += "| device | " + cell(record.value("device", "")) + " |\n";
  md += "| intended use | " + cell(record.value("intended_use", "")) + " |\n";
  const json& m = r["material"];
  md += "| material | " + cell(m["name"]) + ": E " + cell(m["E_mpa"]) + " MPa, strength " +
        cell(m["yield_mpa"]) + " MPa" +
        (m.value("cross_layer_strength_mpa", 0.0) > 0
             ? " along the layers, " + cell(m["cross_layer_strength_mpa"]) + " MPa across them"
             : std::string()) +
        ", density " + cell(m["density_g_cm3"]) + " g/cm3 (source: " + cell(m.value("source", "")) + ") |\n";
  const json& d = r["design"];
  md += "| wall | " + cell(d["wall_mm"]) + " mm; clearance " + cell(d["clearance_mm"]) + " mm |\n";
  md += "| ventilation holes | " + cell(d["holes"]["count"]) + " of " + cell(d["holes"]["diameter_mm"]) +
        " mm (open area " + cell(d["holes"]["open_area_fraction"]) + ") |\n";
  md += "| mass | " + cell(d["mass_g"]) + " g |\n\n";
  md += "## Inputs\n\n| input | file | SHA-256 |\n|---|---|---|\n";
  md += "| scan | " + cell(r["inputs"]["scan"]["file"]) + " (" + cell(r["inputs"]["scan"]["size_bytes"]) +
        " bytes) | `" + r["inputs"]["scan"]["sha256"].get<std::string>() + "` |\n";
  md += "| config as applied | design.json \"config\" | `" +
        r["inputs"]["config"]["sha256"].get<std::string>() + "` |\n\n";
  md += "## Checks of the printable cast\n\n| check | cast | fea model |\n|---|---|---|\n";
  for (const char* key : {"closed", "manifold", "self_intersections", "components", "genus", "volume_mm3"})
    md += std::string("| ") + key + " | " + cell(r["checks"]["cast"].value(key, json())) + " | " +
          cell(r["checks"]["fea_model"].value(key, json())) + " |\n";
  md += "\n## Verification (finite elements)\n\n";
  const json& v = r["verification"];
  if (!v["analysed"].get<bool>()) {
    md += "Not analysed.\n\n";
  } else {
    md += "Criterion: " + cell(v["criterion"]) + ". Basis: " + cell(v["safety_factor_basis"]) +
          ". Mesh: " + cell(v["mesh"]["elements"]) + " " + cell(v["mesh"]["element_type"]) + " elements, " +
          cell(v["mesh"]["dofs"]) + " dofs.\n\n";
    md +=
        "| case | kind | safety factor | error | von Mises alone | criterion | max displacement (mm) | "
        "equilibrium "
        "error |\n|---|---|---|---|---|---|---|---|\n";
    for (const json& c : v["cases"])
      md += "| " + cell(c["name"]) + " | " + cell(c["kind"]) + " | " + cell(c["min_safety_factor"]) + " | " +
            cell(c["error"]) + " | " + cell(c["min_safety_factor_von_mises"]) + " | " +
            cell(c["safety_factor_criterion"]) + " | " + cell(c["max_displacement_mm"]) + " | " +
            cell(c["equilibrium_error"]) + " |\n";
    md += "\n";
  }
  const json& p = r["print"];
  md += "## Print\n\nStanding on the " + cell(p["stands_on_rim"]) + " rim (" + cell(p["file"]) + "), " +
        cell(p["height_mm"]) + " mm tall" +
        (p.contains("build_direction")
             ? "; build direction " + cell(p["build_direction"]) + " in the scan's frame"
             : std::string()) +
        ".";
  if (p.contains("slicer"))
    md += " Sliced by " + cell(p["slicer"]["program"]) + ": " + cell(p["slicer"]["filament_mass_g"]) +
          " g of filament, " + cell(p["slicer"]["print_time"]) + ".";
  md += "\n\n## Assumptions\n\n";
  for (const json& a : r["assumptions"]) md += "- " + cell(a) + "\n";
  md += "\n## Software\n\n| library | version |\n|---|---|\n";
  for (const auto& [name, version] : r["software"]["libraries"].items())
    md += "| " + md_text(name) + " | " + cell(version) + " |\n";
  md += "\n## Sign-off\n\n" + cell(r["sign_off"]["statement"]) +
        "\n\n| | name | signature | date |\n|---|---|---|---|\n| designed by | | | |\n| checked by | | | |\n";
  return md;
}

void write_design_record(const std::filesystem::path& folder, const std::filesystem::path& scan) {
  const json record = design_record_json(folder, scan);
  const std::string text = record.dump(2), html = markdown_to_html(design_record_markdown(record), folder,
                                                                   "orthocast design record");
  geometry::write_file_atomic(folder / "design_record.json", [&](std::ostream& o) { o << text << '\n'; });
  geometry::write_file_atomic(folder / "design_record.html", [&](std::ostream& o) { o << html; });
}

std::optional<std::filesystem::path> find_record_printer() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"})
    if (auto found = find_program(name)) return found;
  return std::nullopt;
}

void write_design_record_pdf(const std::filesystem::path& folder, const std::filesystem::path& printer) {
  const std::filesystem::path html = std::filesystem::absolute(folder / "design_record.html");
  const std::filesystem::path pdf = folder / "design_record.pdf",
                              partial = folder / "design_record.pdf.partial";
  std::filesystem::remove(partial);
  // Headless, no sandbox (it may run as root in a container) and no GPU: the page is the record's own HTML,
  // which holds no script (markdown_to_html renders no raw HTML).
  const int status =
      run_program({printer.string(), "--headless", "--no-sandbox", "--disable-gpu", "--no-pdf-header-footer",
                   "--print-to-pdf=" + partial.string(), "file://" + html.string()});
  if (status != 0 || !std::filesystem::exists(partial) || std::filesystem::file_size(partial) == 0) {
    std::filesystem::remove(partial);
    throw std::runtime_error("printing design_record.html to PDF with " + printer.string() +
                             " failed (exit status " + std::to_string(status) +
                             "); the HTML record is written");
  }
  std::filesystem::rename(partial, pdf);
}

}  // namespace orthocast::optimize
