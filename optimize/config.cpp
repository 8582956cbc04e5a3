#include "optimize/config.hpp"

#include "optimize/config_json.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace orthocast::optimize {

double DesignConfig::unit_scale_to_mm() const {
  if (units == "mm") return 1.0;
  if (units == "cm") return 10.0;
  if (units == "m") return 1000.0;
  if (units == "in") return 25.4;
  throw std::invalid_argument("units must be one of mm, cm, m, in (got '" + units + "')");
}

DesignConfig parse_design_config(const std::string& json_text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(std::string("config is not valid JSON: ") + e.what());
  }
  return design_config_from_json(j);
}

DesignConfig load_design_config(const std::filesystem::path& path) {
  return load_json_file<DesignConfig>(path, "config", parse_design_config);
}

std::string design_config_json(const DesignConfig& config, int indent) { return to_json(config).dump(indent); }

}  // namespace orthocast::optimize
