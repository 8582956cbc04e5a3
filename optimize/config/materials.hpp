// The printed materials a config may name ("material": "PETG-FDM"): the paper's PP and the printing processes
// casts are made with, each with its density, stiffness, in-layer and cross-layer strength and where the
// figures come from (../shared/CLINICAL.md's sources; where a source gives a range, its conservative end).
#pragma once

#include <string>
#include <vector>

#include "fem/material.hpp"

namespace orthocast::optimize {

/// The library, in the order the error message lists it.
const std::vector<fem::Material>& material_library();

/// The library's material called `name`.
/// @throws std::invalid_argument naming the library's materials when there is none of that name.
const fem::Material& library_material(const std::string& name);

/// "PP, PLA-FDM, PETG-FDM, PA12-MJF".
std::string material_library_names();

}  // namespace orthocast::optimize
