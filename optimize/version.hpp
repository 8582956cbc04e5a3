// The orthocast version (CMake's project version), as every output names it.
#pragma once

namespace orthocast::optimize {

const char* orthocast_version();

}  // namespace orthocast::optimize
