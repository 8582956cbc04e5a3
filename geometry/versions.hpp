// The libraries geometry/ is built on and their versions (for the design record).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace orthocast::geometry {

/// (library, version), e.g. ("CGAL", "5.5.1").
std::vector<std::pair<std::string, std::string>> library_versions();

}  // namespace orthocast::geometry
