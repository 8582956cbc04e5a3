// JSON mapping of the config structs (nlohmann). Private to optimize/*.cpp and the tools that write reports.
#pragma once

#include "optimize/config.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <initializer_list>
#include <string>

namespace orthocast::optimize {

/// Reads config fields from JSON objects, checking names, types and ranges, with the dotted key path in
/// every error ("flare.band_mm must be > 0 ...").
class JsonReader {
 public:
  JsonReader(const nlohmann::json& object, std::string path);

  /// Rejects any key not in `allowed`, naming it and listing the allowed ones.
  void allow_only(std::initializer_list<const char*> allowed) const;
  bool has(const char* key) const { return object_.contains(key); }

  /// Reads `key` into `value` if present; checks lo <= value <= hi (inclusive unless `open`).
  void number(const char* key, double& value, double lo, double hi, bool open_lo = false) const;
  void integer(const char* key, int& value, int lo, int hi) const;
  void boolean(const char* key, bool& value) const;
  void string(const char* key, std::string& value) const;
  void vec3(const char* key, geometry::Vec3& value, bool nonzero = false) const;
  JsonReader child(const char* key) const;
  const nlohmann::json& at(const char* key) const;
  std::string key_path(const char* key) const { return path_.empty() ? key : path_ + "." + key; }

 private:
  const nlohmann::json& object_;
  std::string path_;
};

DesignConfig design_config_from_json(const nlohmann::json& j);
/// Reads a JSON file and parses it with `parse`, prefixing errors with "<what> '<file name>': ".
/// @throws std::invalid_argument for an unreadable file or what `parse` throws.
template <class T, class Parse>
T load_json_file(const std::filesystem::path& path, const char* what, Parse parse);
/// Reads a "material" object (name, density_g_cm3, E_mpa, nu, yield_mpa) over the defaults in `m`, and checks it.
void read_material(const JsonReader& r, fem::Material& m);
nlohmann::json to_json(const fem::Material& m);
/// "keep" (false) or "refine" (true): whether TetGen may split the solid's triangles; anything else is an
/// error naming `key`.
bool parse_refine_surface(const std::string& name, const std::string& key);
/// "gauss_peak" or "ball_average"; anything else is an error naming `key`.
fem::SafetyBasis parse_safety_basis(const std::string& name, const std::string& key);
nlohmann::json to_json(const DesignConfig& config);
nlohmann::json to_json(const geometry::Vec3& v);
nlohmann::json to_json(const geometry::Plane& p);

std::string read_text_file(const std::filesystem::path& path, const char* what);

template <class T, class Parse>
T load_json_file(const std::filesystem::path& path, const char* what, Parse parse) {
  const std::string text = read_text_file(path, what);
  try {
    return parse(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(what) + " '" + path.filename().string() + "': " + e.what());
  }
}

}  // namespace orthocast::optimize
