// The orthocast version (CMake's project version), as every output names it, and the commit a build is made from.
#pragma once

namespace orthocast::optimize {

const char* orthocast_version();
/// The git commit of the sources this binary was built from (written at build time; "... with uncommitted
/// changes" when the checkout differed from it).
const char* orthocast_build_commit();

}  // namespace orthocast::optimize
