#include "fem/tetgen_mesher.hpp"

#define TETLIBRARY
#include <sys/wait.h>
#include <tetgen.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <map>
#include <sstream>
#include <unordered_map>

namespace orthocast::fem {
namespace {

// Child -> parent protocol over a pipe: int32 status, then counts and arrays.
bool write_all(int fd, const void* data, std::size_t bytes) {
  const char* p = static_cast<const char*>(data);
  while (bytes) {
    const ssize_t n = ::write(fd, p, bytes);
    if (n <= 0) return false;
    p += n;
    bytes -= static_cast<std::size_t>(n);
  }
  return true;
}

bool read_all(int fd, void* data, std::size_t bytes) {
  char* p = static_cast<char*>(data);
  while (bytes) {
    const ssize_t n = ::read(fd, p, bytes);
    if (n <= 0) return false;
    p += n;
    bytes -= static_cast<std::size_t>(n);
  }
  return true;
}

[[noreturn]] void run_child(int fd, const std::vector<Vec3>& points,
                            const std::vector<std::array<int, 3>>& triangles,
                            const std::vector<double>& point_edge_mm, const std::string& switches) {
  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(points.size());
  in.pointlist = new REAL[3 * points.size()];
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) in.pointlist[3 * i + k] = points[i][k];
  if (!point_edge_mm.empty()) {
    in.numberofpointmtrs = 1;
    in.pointmtrlist = new REAL[points.size()];
    for (std::size_t i = 0; i < points.size(); ++i) in.pointmtrlist[i] = point_edge_mm[i];
  }
  in.numberoffacets = static_cast<int>(triangles.size());
  in.facetlist = new tetgenio::facet[triangles.size()];
  in.facetmarkerlist = new int[triangles.size()];
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    tetgenio::facet& facet = in.facetlist[f];
    tetgenio::init(&facet);
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&facet.polygonlist[0]);
    facet.polygonlist[0].numberofvertices = 3;
    facet.polygonlist[0].vertexlist = new int[3]{triangles[f][0], triangles[f][1], triangles[f][2]};
    in.facetmarkerlist[f] = static_cast<int>(f) + 1;  // 0 means "no marker" to TetGen
  }
  std::int32_t status = 0;
  try {
    std::vector<char> sw(switches.begin(), switches.end());
    sw.push_back('\0');
    tetrahedralize(sw.data(), &in, &out);
  } catch (int code) {
    status = code == 0 ? 99 : code;
  } catch (...) {
    status = 98;
  }
  write_all(fd, &status, 4);
  if (status == 0) {
    const std::int32_t np = out.numberofpoints, nt = out.numberoftetrahedra, nf = out.numberoftrifaces;
    write_all(fd, &np, 4);
    write_all(fd, out.pointlist, sizeof(REAL) * 3 * np);
    write_all(fd, &nt, 4);
    for (int t = 0; t < nt; ++t)
      write_all(fd, out.tetrahedronlist + t * out.numberofcorners, 4 * sizeof(int));
    write_all(fd, &nf, 4);
    write_all(fd, out.trifacelist, sizeof(int) * 3 * nf);
    write_all(fd, out.trifacemarkerlist, sizeof(int) * nf);
  }
  ::close(fd);
  ::_exit(0);
}

std::string describe_code(int code) {
  switch (code) {
    case 1:
      return "out of memory";
    case 2:
      return "internal error";
    case 3:
      return "the surface self-intersects";
    case 4:
      return "a very small input feature (sliver or near-duplicate point)";
    case 5:
      return "two very close input facets";
    case 10:
      return "an input error";
    default:
      return "error code " + std::to_string(code);
  }
}

}  // namespace

SplitSurface split_surface_to_size(const std::vector<Vec3>& points,
                                   const std::vector<std::array<int, 3>>& triangles,
                                   const std::vector<double>& point_edge_mm) {
  SplitSurface s{points, triangles, {}, point_edge_mm};
  s.source.resize(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) s.source[t] = static_cast<int>(t);
  for (int round = 0; round < 30; ++round) {
    std::unordered_map<std::uint64_t, int> midpoint;  // edges to split -> their new point
    for (const auto& t : s.triangles)
      for (int k = 0; k < 3; ++k) {
        const int a = t[k], b = t[(k + 1) % 3];
        const double target = std::min(s.point_edge_mm[a], s.point_edge_mm[b]);
        if ((s.points[a] - s.points[b]).norm() > 1.1 * target && !midpoint.count(edge_key(a, b))) {
          midpoint.emplace(edge_key(a, b), static_cast<int>(s.points.size()));
          s.points.push_back(0.5 * (s.points[a] + s.points[b]));
          s.point_edge_mm.push_back(0.5 * (s.point_edge_mm[a] + s.point_edge_mm[b]));
        }
      }
    if (midpoint.empty()) break;
    std::vector<std::array<int, 3>> next;
    std::vector<int> next_source;
    auto emit = [&](int a, int b, int c, int src) { next.push_back({a, b, c}), next_source.push_back(src); };
    for (std::size_t i = 0; i < s.triangles.size(); ++i) {
      const auto& t = s.triangles[i];
      int m[3];  // midpoint of edge k (t[k], t[k+1]) or -1
      int split = 0;
      for (int k = 0; k < 3; ++k) {
        auto it = midpoint.find(edge_key(t[k], t[(k + 1) % 3]));
        m[k] = it == midpoint.end() ? -1 : it->second;
        split += m[k] >= 0;
      }
      const int src = s.source[i];
      if (split == 0) {
        emit(t[0], t[1], t[2], src);
      } else if (split == 3) {
        emit(t[0], m[0], m[2], src), emit(m[0], t[1], m[1], src), emit(m[2], m[1], t[2], src),
            emit(m[0], m[1], m[2], src);
      } else {
        // Rotate so that edge 0 (a-b) is split; with two, edge 1 (b-c) is the other one.
        int r = 0;
        while (m[r] < 0 || (split == 2 && m[(r + 1) % 3] < 0)) ++r;
        const int a = t[r], b = t[(r + 1) % 3], c = t[(r + 2) % 3], mab = m[r], mbc = m[(r + 1) % 3];
        if (split == 1) {
          emit(a, mab, c, src), emit(mab, b, c, src);
        } else {
          emit(mab, b, mbc, src);
          // The quad a, mab, mbc, c along its shorter diagonal.
          if ((s.points[a] - s.points[mbc]).norm() < (s.points[mab] - s.points[c]).norm())
            emit(a, mab, mbc, src), emit(a, mbc, c, src);
          else
            emit(a, mab, c, src), emit(mab, mbc, c, src);
        }
      }
    }
    s.triangles.swap(next);
    s.source.swap(next_source);
  }
  return s;
}

namespace {

// Why the parameters cannot be meshed, or empty.
std::string parameter_problem(const std::vector<Vec3>& points, const TetgenParams& params) {
  if (!(params.max_edge_mm > 0) || !(params.radius_edge >= 1.0))
    return "mesh.max_edge_mm must be > 0 and the radius-edge bound >= 1";
  if (params.point_edge_mm.empty()) return {};
  if (params.point_edge_mm.size() != points.size())
    return "the point sizing field must have one edge length per input point";
  for (double h : params.point_edge_mm)
    if (!(h > 0)) return "the point sizing field must be > 0 everywhere";
  return {};
}

// The TetGen switches: PLC, quality bound, volume bound of a regular tet of max_edge (e³ / (6√2)), the
// sizing field, -Y to keep the surface, quiet.
std::string tetgen_switches(const TetgenParams& params) {
  const double max_volume = std::pow(params.max_edge_mm, 3) / (6.0 * std::sqrt(2.0));
  std::ostringstream sw;
  sw << "pq" << params.radius_edge << "a" << max_volume << (params.point_edge_mm.empty() ? "" : "m")
     << (params.keep_surface ? "Y" : "") << "Q";
  return sw.str();
}

// What the child sends back on success: nodes, tets, boundary faces with their markers. False if the
// stream ends early.
bool read_mesh(int fd, TetgenResult& result) {
  std::int32_t np = 0, nt = 0, nf = 0;
  std::vector<double> xyz;
  bool ok = read_all(fd, &np, 4);
  if (ok) {
    xyz.resize(3 * static_cast<std::size_t>(np));
    ok = read_all(fd, xyz.data(), sizeof(double) * xyz.size());
  }
  ok = ok && read_all(fd, &nt, 4);
  if (ok) {
    result.tets.resize(nt);
    ok = read_all(fd, result.tets.data(), sizeof(int) * 4 * nt);
  }
  ok = ok && read_all(fd, &nf, 4);
  if (ok) {
    result.surface.resize(nf);
    result.surface_source.resize(nf);
    ok = read_all(fd, result.surface.data(), sizeof(int) * 3 * nf) &&
         read_all(fd, result.surface_source.data(), sizeof(int) * nf);
  }
  if (!ok) return false;
  result.nodes.resize(np);
  for (int i = 0; i < np; ++i) result.nodes[i] = Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  for (int& s : result.surface_source) s -= 1;  // markers were index + 1
  return true;
}

// The result's status and message from how the child ended and what it sent.
void judge(int wstatus, bool ok, std::int32_t status, TetgenResult& result) {
  if (WIFSIGNALED(wstatus)) {
    result.status = TetgenStatus::crashed;
    result.message = std::string("TetGen aborted (") + strsignal(WTERMSIG(wstatus)) +
                     "): the surface probably has slivers or self-intersections; remesh and check it first";
  } else if (!ok || status != 0) {
    result.status = TetgenStatus::failed;
    result.message = "TetGen failed: " + (ok ? describe_code(status) : std::string("no output")) +
                     "; check that the surface is closed and free of self-intersections";
  } else if (result.tets.empty()) {
    result.status = TetgenStatus::failed;
    result.message = "TetGen produced no tetrahedra; the surface may not enclose a volume";
  } else {
    result.status = TetgenStatus::ok;
  }
}

}  // namespace

TetgenResult tetrahedralize(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles,
                            const TetgenParams& params) {
  TetgenResult result;
  result.message = parameter_problem(points, params);
  if (!result.message.empty()) return result;
  const auto t0 = std::chrono::steady_clock::now();
  result.switches = tetgen_switches(params);

  int fds[2];
  if (::pipe(fds) != 0) {
    result.message = "cannot create a pipe for the TetGen process";
    return result;
  }
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    result.message = "cannot start the TetGen process";
    return result;
  }
  if (pid == 0) {
    ::close(fds[0]);
    run_child(fds[1], points, triangles, params.point_edge_mm, result.switches);
  }
  ::close(fds[1]);
  std::int32_t status = -1;
  bool ok = read_all(fds[0], &status, 4);
  if (ok && status == 0) ok = read_mesh(fds[0], result);
  ::close(fds[0]);
  int wstatus = 0;
  ::waitpid(pid, &wstatus, 0);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  judge(wstatus, ok, status, result);
  return result;
}

}  // namespace orthocast::fem
