// Reading and echoing JSON configs through one table per section: each field names its key, how it is
// read (type, range) and how it is written back, so the allow-list of keys, the parser and the echo in
// every output cannot drift apart. Private to optimize/*.cpp (nlohmann in the interface).
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fem/material.hpp"
#include "fem/stress_measures.hpp"
#include "geometry/mesh.hpp"
#include "optimize/config/materials.hpp"

namespace orthocast::optimize {

/// Reads config fields from one JSON object, checking names, types and ranges, with the dotted key path in
/// every error ("'flare.band_mm' = 0 is out of range ...").
class JsonReader {
 public:
  /// @throws std::invalid_argument unless `object` is a JSON object.
  JsonReader(const nlohmann::json& object, std::string path);

  /// Rejects any key not in `allowed`, naming it and listing the allowed ones.
  void allow_only(const std::vector<std::string>& allowed) const;
  bool has(const char* key) const { return object_.contains(key); }
  const nlohmann::json& at(const char* key) const { return object_.at(key); }
  JsonReader child(const char* key) const { return JsonReader(object_.at(key), key_path(key)); }
  std::string key_path(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& path() const { return path_; }

  /// Each reads `key` into `value` if present, else leaves it; ranges are inclusive unless `open_lo`.
  void number(const char* key, double& value, double lo, double hi, bool open_lo = false) const;
  void integer(const char* key, int& value, int lo, int hi) const;
  void boolean(const char* key, bool& value) const;
  void string(const char* key, std::string& value) const;
  void vec3(const char* key, geometry::Vec3& value, bool nonzero = false) const;

 private:
  const nlohmann::json& object_;
  std::string path_;
};

/// Whether `v` is a whole number in [lo, hi], tested before any narrowing (a huge value must not wrap into
/// range).
bool whole_number_in(const nlohmann::json& v, long long lo, long long hi);

nlohmann::json to_json(const geometry::Vec3& v);
nlohmann::json to_json(const geometry::Plane& p);

/// A key as the config reference lists it: its dotted path and the values it accepts.
struct KeyReference {
  std::string key;  ///< e.g. "flare.band_mm"
  std::string
      accepted;  ///< e.g. "(0, 100]", "true or false", "\"auto\" or \"whole_cast\""; empty: see its meaning
};

/// One key of a config section of type S: how it is read into S and written back from it, and what it accepts
/// (for the reference); a nested section lists its own keys instead.
template <class S>
struct Field {
  std::string key;
  std::function<void(const JsonReader&, S&)> read;
  std::function<void(const S&, nlohmann::json&)> write;
  std::string accepted;
  std::function<std::vector<KeyReference>()> section_keys;  ///< set for a nested section
};

/// A section's fields, in the order they are read, and a check of the whole section after reading.
template <class S>
struct Schema {
  std::vector<Field<S>> fields;
  std::function<void(const S&, const JsonReader&)> check;
};

/// Reads the keys present in r into `value` (unknown keys rejected), then runs the section's check.
template <class S>
void read_section(const JsonReader& r, const Schema<S>& schema, S& value) {
  std::vector<std::string> keys;
  for (const Field<S>& f : schema.fields) keys.push_back(f.key);
  r.allow_only(keys);
  for (const Field<S>& f : schema.fields) f.read(r, value);
  if (schema.check) schema.check(value, r);
}

/// Every key of the schema, nested sections' keys under their dotted paths, in the schema's order.
template <class S>
std::vector<KeyReference> schema_keys(const Schema<S>& schema) {
  std::vector<KeyReference> keys;
  for (const Field<S>& f : schema.fields) {
    if (!f.section_keys) {
      keys.push_back({f.key, f.accepted});
      continue;
    }
    for (KeyReference k : f.section_keys()) keys.push_back({f.key + "." + k.key, k.accepted});
  }
  return keys;
}

/// "[lo, hi]" ("(lo, hi]" when lo is open), the bounds as the range check takes them.
std::string range_text(double lo, double hi, bool open_lo);

/// Every field of `value` as JSON (the echo: defaults filled in; round-trips through read_section).
template <class S>
nlohmann::json write_section(const Schema<S>& schema, const S& value) {
  nlohmann::json j = nlohmann::json::object();
  for (const Field<S>& f : schema.fields) f.write(value, j);
  return j;
}

// ---- field builders. `at` is a callable S& -> T& that also takes a const S& (a generic lambda), or a
// pointer to a member of S. ----

template <class S, class M>
auto accessor(M S::*member) {
  return [member](auto& s) -> auto& { return s.*member; };
}
template <class S, class F>
F accessor(F at) {
  return at;
}

template <class S, class At>
Field<S> number(const char* key, At at_, double lo, double hi, bool open_lo = false) {
  auto at = accessor<S>(at_);
  return {key, [=](const JsonReader& r, S& s) { r.number(key, at(s), lo, hi, open_lo); },
          [=](const S& s, nlohmann::json& j) { j[key] = at(s); }, range_text(lo, hi, open_lo)};
}

template <class S, class At>
Field<S> integer(const char* key, At at_, int lo, int hi) {
  auto at = accessor<S>(at_);
  return {key, [=](const JsonReader& r, S& s) { r.integer(key, at(s), lo, hi); },
          [=](const S& s, nlohmann::json& j) { j[key] = at(s); },
          "whole number in " + range_text(lo, hi, false)};
}

template <class S, class At>
Field<S> boolean(const char* key, At at_) {
  auto at = accessor<S>(at_);
  return {key, [=](const JsonReader& r, S& s) { r.boolean(key, at(s)); },
          [=](const S& s, nlohmann::json& j) { j[key] = at(s); }, "true or false"};
}

template <class S, class At>
Field<S> text(const char* key, At at_) {
  auto at = accessor<S>(at_);
  return {key, [=](const JsonReader& r, S& s) { r.string(key, at(s)); },
          [=](const S& s, nlohmann::json& j) { j[key] = at(s); }, "text"};
}

/// An optional point [x, y, z]: absent in the JSON, absent in S, and written only when present.
template <class S, class At>
Field<S> optional_point(const char* key, At at_) {
  auto at = accessor<S>(at_);
  return {key,
          [=](const JsonReader& r, S& s) {
            if (!r.has(key)) return;
            geometry::Vec3 p;
            r.vec3(key, p);
            at(s) = p;
          },
          [=](const S& s, nlohmann::json& j) {
            if (at(s)) j[key] = to_json(*at(s));
          },
          "[x, y, z] (mm)"};
}

/// "\"a\", \"b\" or \"c\"": the names a choice accepts.
template <class V>
std::string choice_text(const std::vector<std::pair<std::string, V>>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    text.append(i == 0 ? "" : i + 1 == names.size() ? " or " : ", ");
    text.append(1, '"').append(names[i].first).append(1, '"');
  }
  return text;
}

/// A value named by one of a few strings; anything else is the error "'<path>' must be <explanation>".
template <class S, class V, class At>
Field<S> choice(const char* key, At at_, std::vector<std::pair<std::string, V>> names,
                std::string explanation) {
  auto at = accessor<S>(at_);
  return {key,
          [=](const JsonReader& r, S& s) {
            if (!r.has(key)) return;
            std::string name;
            r.string(key, name);
            for (const auto& [n, v] : names)
              if (n == name) {
                at(s) = v;
                return;
              }
            throw std::invalid_argument("'" + r.key_path(key) + "' must be " + explanation);
          },
          [=](const S& s, nlohmann::json& j) {
            for (const auto& [n, v] : names)
              if (v == at(s)) j[key] = n;
          },
          choice_text(names)};
}

/// A nested section: the object under `key` read with its own schema into the sub-struct `at` selects.
template <class S, class T, class At>
Field<S> section(const char* key, At at_, Schema<T> schema) {
  auto at = accessor<S>(at_);
  return {key,
          [=](const JsonReader& r, S& s) {
            if (r.has(key)) read_section(r.child(key), schema, at(s));
          },
          [=](const S& s, nlohmann::json& j) { j[key] = write_section(schema, at(s)); }, "",
          [schema] { return schema_keys(schema); }};
}

/// Anything else: a reader that is called whether or not the key is present (it checks), and a writer.
template <class S>
Field<S> custom(const char* key, std::function<void(const JsonReader&, S&)> read,
                std::function<void(const S&, nlohmann::json&)> write) {
  return {key, std::move(read), std::move(write)};
}

/// A load case's name: 1-64 letters, digits, '_' or '-' (it names result fields and files).
/// @throws std::invalid_argument naming `path` otherwise.
void check_case_name(const std::string& name, const std::string& path);

/// The material section, shared by the design config and load-case files.
Schema<fem::Material> material_schema();

/// The material: a library name (optimize/config/materials.hpp) or an object with material_schema's keys
/// (over the paper's PP); written back as the object.
template <class S>
Field<S> material_section(const char* key, fem::Material S::*at) {
  const Schema<fem::Material> schema = material_schema();
  return {key,
          [=](const JsonReader& r, S& s) {
            if (!r.has(key)) return;
            if (r.at(key).is_string()) {
              s.*at = library_material(r.at(key).get<std::string>());
              return;
            }
            read_section(r.child(key), schema, s.*at);
          },
          [=](const S& s, nlohmann::json& j) { j[key] = write_section(schema, s.*at); }, "",
          [schema] { return schema_keys(schema); }};
}

/// Shared by the config's "fea" and the load case's "mesh"/"stress" sections: the names of the surface
/// modes and safety-factor bases, and what the error says they mean.
std::string refine_surface_explanation();
std::vector<std::pair<std::string, fem::SafetyBasis>> safety_basis_names();
std::string safety_basis_explanation();

struct DesignConfig;
/// The config as applied, every default filled in (design.json's and optimum.json's "config").
nlohmann::json design_config_to_json(const DesignConfig& config);

/// Parses JSON text; `what` names the file kind in the error ("config", "load case").
/// @throws std::invalid_argument for invalid JSON.
nlohmann::json parse_json_text(const std::string& text, const char* what);
std::string read_text_file(const std::filesystem::path& path, const char* what);

/// Reads a JSON file and parses it with `parse`, prefixing errors with "<what> '<file name>': ".
/// @throws std::invalid_argument for an unreadable file or what `parse` throws.
template <class T, class Parse>
T load_json_file(const std::filesystem::path& path, const char* what, Parse parse) {
  const std::string text = read_text_file(path, what);
  try {
    return parse(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(what) + " '" + path.filename().string() + "': " + e.what());
  }
}

/// {"version", "output"}: the header of every JSON output.
nlohmann::json output_header(const char* output);

}  // namespace orthocast::optimize
