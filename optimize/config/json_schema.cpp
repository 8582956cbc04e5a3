#include "optimize/config/json_schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "optimize/version.hpp"

namespace orthocast::optimize {

const char* orthocast_version() { return ORTHOCAST_VERSION; }

JsonReader::JsonReader(const nlohmann::json& object, std::string path)
    : object_(object), path_(std::move(path)) {
  if (!object_.is_object())
    throw std::invalid_argument((path_.empty() ? std::string("the config") : "'" + path_ + "'") +
                                " must be a JSON object {...}");
}

void JsonReader::allow_only(const std::vector<std::string>& allowed) const {
  for (const auto& [key, unused] : object_.items())
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw std::invalid_argument("unknown key '" + key_path(key.c_str()) +
                                  "'; allowed here: " + fmt::format("{}", fmt::join(allowed, ", ")));
}

void JsonReader::number(const char* key, double& value, double lo, double hi, bool open_lo) const {
  if (!has(key)) return;
  const auto& v = object_.at(key);
  if (!v.is_number()) throw std::invalid_argument("'" + key_path(key) + "' must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x) || (open_lo ? x <= lo : x < lo) || x > hi)
    throw std::invalid_argument(fmt::format("'{}' = {:g} is out of range; it must be {} {:g} and <= {:g}",
                                            key_path(key), x, open_lo ? ">" : ">=", lo, hi));
  value = x;
}

void JsonReader::integer(const char* key, int& value, int lo, int hi) const {
  if (!has(key)) return;
  const auto& v = object_.at(key);
  if (!v.is_number_integer()) throw std::invalid_argument("'" + key_path(key) + "' must be a whole number");
  // Beyond long long an unsigned value would wrap negative: clamp it above any range first.
  const long long x =
      v.is_number_unsigned() && v.get<unsigned long long>() > LLONG_MAX ? LLONG_MAX : v.get<long long>();
  if (x < lo || x > hi)
    throw std::invalid_argument(fmt::format("'{}' = {} is out of range [{}, {}]", key_path(key), x, lo, hi));
  value = static_cast<int>(x);
}

void JsonReader::boolean(const char* key, bool& value) const {
  if (!has(key)) return;
  if (!object_.at(key).is_boolean())
    throw std::invalid_argument("'" + key_path(key) + "' must be true or false");
  value = object_.at(key).get<bool>();
}

void JsonReader::string(const char* key, std::string& value) const {
  if (!has(key)) return;
  if (!object_.at(key).is_string()) throw std::invalid_argument("'" + key_path(key) + "' must be a string");
  value = object_.at(key).get<std::string>();
}

void JsonReader::vec3(const char* key, geometry::Vec3& value, bool nonzero) const {
  if (!has(key)) return;
  const auto& v = object_.at(key);
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    throw std::invalid_argument("'" + key_path(key) + "' must be an array of three numbers [x, y, z]");
  geometry::Vec3 x(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  if (!x.allFinite()) throw std::invalid_argument("'" + key_path(key) + "' has a non-finite component");
  if (nonzero && x.norm() < 1e-12)
    throw std::invalid_argument("'" + key_path(key) + "' must not be the zero vector");
  value = x;
}

std::string range_text(double lo, double hi, bool open_lo) {
  const auto bound = [](double v) {  // whole bounds in full (2000000, not 2e+06)
    return std::abs(v) < 1e15 && v == std::round(v) ? fmt::format("{}", static_cast<long long>(v))
                                                    : fmt::format("{:g}", v);
  };
  return fmt::format("{}{}, {}]", open_lo ? "(" : "[", bound(lo), bound(hi));
}

bool whole_number_in(const nlohmann::json& v, long long lo, long long hi) {
  if (!v.is_number_integer()) return false;
  if (v.is_number_unsigned())
    return hi >= 0 && v.get<unsigned long long>() <= static_cast<unsigned long long>(hi) &&
           static_cast<long long>(v.get<unsigned long long>()) >= lo;
  return v.get<long long>() >= lo && v.get<long long>() <= hi;
}

nlohmann::json to_json(const geometry::Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json to_json(const geometry::Plane& p) {
  return {{"point", to_json(p.point)}, {"normal", to_json(p.normal)}};
}

void check_case_name(const std::string& name, const std::string& path) {
  const bool ok = !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (!ok)
    throw std::invalid_argument("'" + path + "' \"" + name +
                                "\" is not a load case name: use 1-64 letters, digits, '_' or '-'");
}

Schema<fem::Material> material_schema() {
  using M = fem::Material;
  return {{custom<M>(
               "base",  // first: a library material the other keys then change
               [](const JsonReader& r, M& m) {
                 std::string base;
                 r.string("base", base);
                 if (!base.empty()) m = library_material(base);
               },
               [](const M&, nlohmann::json&) {}),
           text<M>("name", &M::name), number<M>("density_g_cm3", &M::density_g_cm3, 0.0, 30.0, true),
           number<M>("E_mpa", &M::E_mpa, 0.0, 1e6, true), number<M>("nu", &M::nu, -0.999, 0.499),
           number<M>("yield_mpa", &M::yield_mpa, 0.0, 1e5, true),
           number<M>("allowable_mpa", &M::allowable_mpa, 0.0, 1e5),
           number<M>("cross_layer_strength_mpa", &M::cross_layer_strength_mpa, 0.0, 1e5),
           number<M>("interlayer_shear_strength_mpa", &M::interlayer_shear_strength_mpa, 0.0, 1e5),
           text<M>("source", &M::source)},
          [](const M& m, const JsonReader&) { fem::validate(m); }};
}

nlohmann::json parse_json_text(const std::string& text, const char* what) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(std::string(what) + " is not valid JSON: " + e.what());
  }
}

std::string read_text_file(const std::filesystem::path& path, const char* what) {
  std::ifstream in(path);
  if (!in)
    throw std::invalid_argument(std::string(what) + " file '" + path.string() +
                                "' cannot be read; check the path");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

nlohmann::json output_header(const char* output) {
  return {{"version", orthocast_version()}, {"output", output}};
}

}  // namespace orthocast::optimize
