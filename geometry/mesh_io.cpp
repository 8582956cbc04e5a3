#include "geometry/mesh_io.hpp"

#include <CGAL/IO/polygon_soup_io.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "geometry/cgal_types.hpp"

namespace orthocast::geometry {
namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// An STL is ASCII when it starts with "solid" and its first kilobyte mentions "facet";
// binary STLs exported by some tools also start with "solid" in the header.
bool stl_is_ascii(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  std::size_t start = head.find_first_not_of(" \t\r\n");
  return start != std::string::npos && head.compare(start, 5, "solid") == 0 &&
         head.find("facet") != std::string::npos;
}

void check_binary_stl_size(const std::filesystem::path& path, std::uintmax_t size) {
  if (size < 84)
    throw std::invalid_argument("'" + path.string() +
                                "' is truncated: a binary STL needs an 84-byte header, the file has " +
                                std::to_string(size) + " bytes; re-export the scan");
  std::ifstream in(path, std::ios::binary);
  in.seekg(80);
  std::uint32_t count = 0;
  in.read(reinterpret_cast<char*>(&count), 4);
  const std::uintmax_t expected = 84 + 50ull * count;
  if (size < expected)
    throw std::invalid_argument("'" + path.string() + "' is truncated: its header announces " +
                                std::to_string(count) + " triangles (" + std::to_string(expected) +
                                " bytes) but the file has " + std::to_string(size) +
                                " bytes; re-export or re-download the scan");
  if (count == 0)
    throw std::invalid_argument("'" + path.string() +
                                "' holds no triangles; export the scan as a triangle mesh");
}

// Binary STL fast path. CGAL's STL reader merges corner points through a std::map, which takes ~2.5 s
// on a 400k-triangle scan; sorting the corners by their exact float bit patterns gives the same merge in
// ~0.15 s.
void read_binary_stl(const std::filesystem::path& path, PolygonSoup& soup) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(80);
  std::uint32_t count = 0;
  in.read(reinterpret_cast<char*>(&count), 4);
  std::vector<char> records(50ull * count);
  in.read(records.data(), static_cast<std::streamsize>(records.size()));
  if (static_cast<std::size_t>(in.gcount()) != records.size())
    throw std::invalid_argument("'" + path.string() + "' is truncated; re-export the scan");
  // Corners are welded by their exact coordinates (the bits of the three floats, -0 as +0) and numbered in
  // the order they first appear in the file. A sort of the 3n corners puts equal ones side by side: half
  // the time of a hash map on a scan of a few hundred thousand triangles.
  struct Corner {
    std::array<std::uint32_t, 3> bits;
    std::uint32_t index;  // 3 f + c
    auto operator<=>(const Corner&) const = default;
  };
  const std::size_t corner_count = 3ull * count;
  std::vector<Corner> corners(corner_count);
  std::vector<std::array<float, 3>> xyz(corner_count);
  for (std::size_t i = 0; i < corner_count; ++i) {
    std::memcpy(xyz[i].data(), records.data() + 50ull * (i / 3) + 12 + 12 * (i % 3), 12);
    for (int k = 0; k < 3; ++k) {
      if (xyz[i][k] == 0.0f) xyz[i][k] = 0.0f;  // -0 and +0 are the same point
      std::memcpy(&corners[i].bits[k], &xyz[i][k], 4);
    }
    corners[i].index = static_cast<std::uint32_t>(i);
  }
  std::sort(corners.begin(), corners.end());
  // Each run of equal corners is one point, first seen at its run's smallest index (the run's first).
  std::vector<std::uint32_t> run_of_corner(corner_count);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> first_seen;  // (first corner, run)
  for (std::size_t i = 0; i < corner_count; ++i) {
    if (i == 0 || corners[i].bits != corners[i - 1].bits)
      first_seen.push_back({corners[i].index, static_cast<std::uint32_t>(first_seen.size())});
    run_of_corner[corners[i].index] = first_seen.back().second;
  }
  std::sort(first_seen.begin(), first_seen.end());
  std::vector<int> point_of_run(first_seen.size());
  soup.points.resize(first_seen.size());
  for (std::size_t p = 0; p < first_seen.size(); ++p) {
    point_of_run[first_seen[p].second] = static_cast<int>(p);
    const std::array<float, 3>& x = xyz[first_seen[p].first];
    soup.points[p] = Vec3(x[0], x[1], x[2]);
  }
  soup.polygons.resize(count);
  for (std::size_t f = 0; f < count; ++f)
    soup.polygons[f] = {point_of_run[run_of_corner[3 * f]], point_of_run[run_of_corner[3 * f + 1]],
                        point_of_run[run_of_corner[3 * f + 2]]};
}

// A header may declare more items than its file holds; CGAL sizes its arrays by the declaration, so a few
// hundred bytes could ask for gigabytes. Every vertex or face takes at least a few bytes in either encoding.
void check_declared_counts(const std::filesystem::path& path, double items, const char* what) {
  std::error_code ec;
  const double bytes = static_cast<double>(std::filesystem::file_size(path, ec));
  if (ec || items * 4 <= bytes) return;
  std::ostringstream why;
  why << "'" << path.string() << "' declares " << items << " " << what << " but has only "
      << static_cast<long long>(bytes) << " bytes (truncated or malformed); re-export the scan";
  throw std::invalid_argument(why.str());
}

// CGAL 5.5's PLY reader takes the last element of a "property" line without checking that an "element" line
// came first (undefined behaviour: found by fuzzing). Such a header is refused here.
void check_ply_header(const std::filesystem::path& path) {
  // Tokenized as CGAL's PLY_reader::init does (the first word of each line from the third on is the
  // keyword): a word that merely starts with "element" opens no element there.
  // CGAL also reads a vertex's x, y, z as float or double whatever their declared type (a null pointer
  // for any other).
  std::ifstream in(path, std::ios::binary);
  std::string line, element;
  bool any_element = false;
  double items = 0;
  for (long long n = 1; std::getline(in, line); ++n) {
    if (n <= 2) continue;  // "ply" and the format line
    std::istringstream words(line);
    std::string keyword, name, type, count_word;
    std::size_t count = 0;
    if (!(words >> keyword)) continue;
    if (keyword == "end_header") return check_declared_counts(path, items, "elements");
    if (keyword == "element" && words >> name >> count_word) {
      // CGAL reads the count as size_t, which takes "-1" for 2^64 - 1 and then reads that many items.
      if (count_word[0] == '-')
        throw std::invalid_argument("'" + path.string() + "' declares " + count_word + " of element '" + name +
                                    "' (malformed); re-export the scan");
      std::istringstream(count_word) >> count;
      any_element = true, element = name, items += double(count);
    }
    if (keyword != "property") continue;
    if (!any_element)
      throw std::invalid_argument(
          "'" + path.string() +
          "' has a PLY header with a property before any element (malformed); re-export "
          "the scan");
    if (!(words >> type)) continue;
    std::string count_type;
    // CGAL sizes each list by its count before reading it: a 32-bit count lets a few bytes ask for gigabytes.
    if (type == "list" && words >> count_type &&
        !(count_type == "uchar" || count_type == "uint8" || count_type == "char" || count_type == "int8" ||
          count_type == "ushort" || count_type == "uint16" || count_type == "short" || count_type == "int16"))
      throw std::invalid_argument("'" + path.string() + "' counts a list with " + count_type +
                                  "; export the scan with uchar list counts (property list uchar int ...)");
    std::string item_type;
    if (type == "list") words >> item_type;  // the count type was read above
    if ((element == "vertex" || element == "vertices") && words >> name &&
        (name == "x" || name == "y" || name == "z") &&
        !(type == "float" || type == "float32" || type == "double" || type == "float64"))
      throw std::invalid_argument("'" + path.string() + "' gives the vertex coordinate " + name + " as " + type +
                                  "; export the scan with float or double coordinates");
  }
  // CGAL reads a header without end_header up to the end of the file and then its elements from a stream at
  // its end (with a count of 2^64 - 1 that never stops: found by fuzzing).
  throw std::invalid_argument("'" + path.string() + "' has a PLY header without end_header (truncated or "
                              "malformed); re-export the scan");
}

// CGAL 5.5's OFF reader converts each facet entry to size_t from a double, which is undefined for a
// negative one: refuse a facet with a negative vertex index first. Read line by line as CGAL's scanner
// does (a vertex or facet is one line; '#' starts a comment; the counts follow the "OFF" keyword).
void check_off_facets(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::vector<double> counts;
  long long vertices = -1, facets = -1, vertex = 0, facet = 0;
  bool keyword = false;
  for (long long n = 0; std::getline(in, line); ++n) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    if (!keyword) {
      std::string first;
      if (!(words >> first)) continue;
      // The keyword alone ([ST][C][N][4]OFF): glued to anything else, CGAL and this check would read the
      // counts differently (found by fuzzing). nOFF (a dimension before the counts) is not taken.
      static const std::regex off_keyword("(ST)?C?N?4?OFF");
      if (!std::regex_match(first, off_keyword))
        throw std::invalid_argument("'" + path.string() + "' does not start with the keyword OFF (it starts with \"" +
                                    first.substr(0, 20) + "\"); export the scan as OFF, STL, OBJ or PLY");
      keyword = true;
    }
    double x = 0;
    while (vertices < 0 && words >> x) {
      counts.push_back(x);
      if (counts.size() == 3) {
        if (!(counts[0] >= 0 && counts[1] >= 0)) return;  // CGAL refuses negative or NaN counts
        check_declared_counts(path, counts[0] + counts[1], "vertices and facets");  // also an inf or 1e66
        vertices = static_cast<long long>(counts[0]), facets = static_cast<long long>(counts[1]);
      }
    }
    if (vertices < 0) {
      if (words.fail() && !words.eof()) return;  // a binary or odd header: CGAL decides
      continue;
    }
    std::vector<double> entries;
    while (words >> x) entries.push_back(x);
    if (entries.empty()) continue;
    if (vertex < vertices) {
      ++vertex;
      continue;
    }
    if (facet++ >= facets) return;
    // CGAL casts the corner count and each index to size_t: each must be a whole number in range, and the
    // line must hold that many indices.
    const auto bad = [&](const std::string& what) {
      return std::invalid_argument("'" + path.string() + "' has a facet with " + what + " (facet " +
                                   std::to_string(facet) + "); re-export the scan");
    };
    if (!(entries[0] >= 0 && entries[0] <= 1e6 && entries[0] == std::floor(entries[0])))
      throw bad("a corner count of " + std::to_string(entries[0]));
    const std::size_t size = static_cast<std::size_t>(entries[0]);
    if (entries.size() < size + 1) throw bad("fewer vertex indices than its corner count");
    for (std::size_t k = 1; k <= size; ++k) {
      if (entries[k] < 0) throw bad("a negative vertex index");
      if (!(entries[k] < static_cast<double>(vertices))) throw bad("a vertex index beyond the vertices");
    }
  }
}

}  // namespace

PolygonSoup read_polygon_soup(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw std::invalid_argument("scan file '" + path.string() + "' does not exist; check the path");
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::invalid_argument("'" + path.string() +
                                "' is not a regular file; pass a mesh file (.stl, .obj, .ply)");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size == 0)
    throw std::invalid_argument("scan file '" + path.string() + "' is empty; re-export the scan");

  PolygonSoup soup;
  const std::string ext = lower_extension(path);
  if (ext == ".stl") {
    soup.format = stl_is_ascii(path) ? "stl-ascii" : "stl-binary";
    if (soup.format == "stl-binary") {
      check_binary_stl_size(path, size);
      read_binary_stl(path, soup);
      return soup;
    }
  } else if (ext == ".obj" || ext == ".ply" || ext == ".off") {
    soup.format = ext.substr(1);
    if (ext == ".ply") check_ply_header(path);
    if (ext == ".off") check_off_facets(path);
  } else {
    throw std::invalid_argument("unknown mesh format '" + ext + "' of '" + path.string() +
                                "'; convert the scan to .stl, .obj or .ply");
  }

  std::vector<Point3> points;
  std::vector<std::vector<std::size_t>> polygons;
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_soup(path.string(), points, polygons, CGAL::parameters::verbose(false));
  } catch (const std::exception&) {
    ok = false;
  }
  if (!ok)
    throw std::invalid_argument("could not parse '" + path.string() + "' as " + soup.format +
                                " (truncated or malformed); re-export the scan");
  if (polygons.empty())
    throw std::invalid_argument("'" + path.string() +
                                "' holds no triangles; export the scan as a triangle mesh");

  soup.points.reserve(points.size());
  for (const Point3& p : points) soup.points.emplace_back(p.x(), p.y(), p.z());
  soup.polygons.reserve(polygons.size());
  for (const auto& poly : polygons) {
    std::vector<int> ids;
    ids.reserve(poly.size());
    for (std::size_t id : poly) {
      if (id >= points.size())
        throw std::invalid_argument("'" + path.string() + "' refers to vertex " + std::to_string(id) +
                                    " of " + std::to_string(points.size()) +
                                    "; the file is corrupt, re-export it");
      ids.push_back(static_cast<int>(id));
    }
    soup.polygons.push_back(std::move(ids));
  }
  return soup;
}

void write_file_atomic(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write,
                       bool binary) {
  std::random_device rd;
  const std::filesystem::path tmp =
      path.parent_path() / ("." + path.filename().string() + ".tmp" + std::to_string(rd() % 1000000));
  {
    std::ofstream out(tmp, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
    if (!out)
      throw std::runtime_error("cannot write '" + tmp.string() + "'; check that the folder is writable");
    try {
      write(out);
      out.flush();
    } catch (...) {  // a writer that fails half-way leaves no temporary file behind
      out.close();
      std::filesystem::remove(tmp);
      throw;
    }
    if (!out) {
      std::filesystem::remove(tmp);
      throw std::runtime_error("writing '" + path.string() + "' failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw std::runtime_error("cannot move '" + tmp.string() + "' to '" + path.string() +
                             "': " + ec.message());
  }
}

void write_stl(const std::filesystem::path& path, const SurfaceMesh& mesh) {
  write_file_atomic(
      path,
      [&](std::ostream& out) {
        char header[80] = {};
        std::snprintf(header, sizeof header, "orthocast binary STL, units: mm");
        out.write(header, 80);
        const std::uint32_t count = static_cast<std::uint32_t>(mesh.triangles.size());
        out.write(reinterpret_cast<const char*>(&count), 4);
        for (const Triangle& t : mesh.triangles) {
          const Vec3& a = mesh.vertices[t[0]];
          const Vec3& b = mesh.vertices[t[1]];
          const Vec3& c = mesh.vertices[t[2]];
          Vec3 n = (b - a).cross(c - a);
          if (n.norm() > 0) n.normalize();
          float record[12];
          for (int k = 0; k < 3; ++k) {
            record[k] = static_cast<float>(n[k]);
            record[3 + k] = static_cast<float>(a[k]);
            record[6 + k] = static_cast<float>(b[k]);
            record[9 + k] = static_cast<float>(c[k]);
          }
          out.write(reinterpret_cast<const char*>(record), sizeof record);
          const std::uint16_t attribute = 0;
          out.write(reinterpret_cast<const char*>(&attribute), 2);
        }
      },
      true);
}

void write_polyline_vtk(const std::filesystem::path& path, const std::vector<Vec3>& points,
                        const std::string& scalar_name, const std::vector<double>& scalars) {
  write_file_atomic(path, [&](std::ostream& out) {
    out.precision(9);
    out << "# vtk DataFile Version 3.0\northocast polyline, units: mm\nASCII\nDATASET POLYDATA\n";
    out << "POINTS " << points.size() << " double\n";
    for (const Vec3& p : points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    out << "LINES 1 " << points.size() + 1 << '\n' << points.size();
    for (std::size_t i = 0; i < points.size(); ++i) out << ' ' << i;
    out << '\n';
    if (!scalars.empty()) {
      out << "POINT_DATA " << points.size() << "\nSCALARS " << scalar_name
          << " double 1\nLOOKUP_TABLE default\n";
      for (double s : scalars) out << s << '\n';
    }
  });
}

void write_polylines_vtk(const std::filesystem::path& path, const std::vector<std::vector<Vec3>>& lines) {
  write_file_atomic(path, [&](std::ostream& out) {
    out.precision(9);
    std::size_t total = 0;
    for (const auto& l : lines) total += l.size();
    out << "# vtk DataFile Version 3.0\northocast polylines, units: mm\nASCII\nDATASET POLYDATA\n";
    out << "POINTS " << total << " double\n";
    for (const auto& l : lines)
      for (const Vec3& p : l) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    out << "LINES " << lines.size() << ' ' << total + lines.size() << '\n';
    std::size_t base = 0;
    for (const auto& l : lines) {
      out << l.size();
      for (std::size_t i = 0; i < l.size(); ++i) out << ' ' << base + i;
      out << '\n';
      base += l.size();
    }
  });
}

void write_points_vtk(const std::filesystem::path& path, const std::vector<Vec3>& points) {
  write_file_atomic(path, [&](std::ostream& out) {
    out.precision(9);
    out << "# vtk DataFile Version 3.0\northocast points, units: mm\nASCII\nDATASET POLYDATA\n";
    out << "POINTS " << points.size() << " double\n";
    for (const Vec3& p : points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    out << "VERTICES " << points.size() << ' ' << 2 * points.size() << '\n';
    for (std::size_t i = 0; i < points.size(); ++i) out << "1 " << i << '\n';
  });
}

}  // namespace orthocast::geometry
