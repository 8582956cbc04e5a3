// Private to geometry/solid.cpp and geometry/round_rims.cpp: the hole walls' split (RoundRims, solid.hpp).
#pragma once

#include "geometry/solid.hpp"

namespace orthocast::geometry {

/// Each wall quad of a hole `rims` lists (by RoundRims::hole_of_loop) that spans more than 2π / segments
/// about its axis becomes that many quads with their inner corners on the circle, the shell triangles on the
/// split edges fanned; `inner_count`: the inner shell's vertex count (the outer shell's vertex i +
/// inner_count is the offset of inner vertex i).
/// @throws std::invalid_argument if `rims` lacks an axis, a radius or a loop's hole.
void split_hole_walls(CastSolid& solid, const RoundRims& rims, int inner_count);

}  // namespace orthocast::geometry
