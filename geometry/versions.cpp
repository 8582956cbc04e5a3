#include "geometry/versions.hpp"

#include <CGAL/version.h>

#include <boost/version.hpp>

namespace orthocast::geometry {

std::vector<std::pair<std::string, std::string>> library_versions() {
  return {{"CGAL", CGAL_VERSION_STR}, {"Boost", BOOST_LIB_VERSION}};
}

}  // namespace orthocast::geometry
