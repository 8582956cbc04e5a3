#include "fem/results_io.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <ostream>
#include <stdexcept>

namespace orthocast::fem {
namespace {

// A double as ASCII at 10 significant digits and a separator, by std::to_chars: several times faster than
// ostream's << on the millions of values of a cast's result file.
void put(std::ostream& out, double x, char end) {
  char buf[40];
  auto r = std::to_chars(buf, buf + sizeof buf - 1, x, std::chars_format::general, 10);
  *r.ptr++ = end;
  out.write(buf, r.ptr - buf);
}

}  // namespace

void write_vtu(std::ostream& out, const TetMesh& mesh, const std::vector<NamedSolution>& cases,
               const Material& material) {
  if (cases.empty()) throw std::invalid_argument("write_vtu needs a solution");
  const std::size_t nn = mesh.nodes.size(), ne = mesh.element_count();
  const int npe = mesh.nodes_per_element;
  std::vector<double> nodal(nn, 0.0), layer_nodal;
  const bool layers = !cases.front().solution->layer_stress_nodal.empty();
  if (layers) layer_nodal.assign(nn, 0.0);
  for (const NamedSolution& c : cases)
    for (std::size_t v = 0; v < nn; ++v) {
      nodal[v] = std::max(nodal[v], c.solution->von_mises_nodal[v]);
      if (layers) layer_nodal[v] = std::max(layer_nodal[v], c.solution->layer_stress_nodal[v]);
    }
  out.precision(10);
  out << "<?xml version=\"1.0\"?>\n<!-- orthocast FEA result; units: mm, MPa -->\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n"
      << "<Piece NumberOfPoints=\"" << nn << "\" NumberOfCells=\"" << ne << "\">\n";
  out << "<PointData Vectors=\"displacement_mm\" Scalars=\"von_mises_mpa\">\n";
  // With a layer criterion: its equivalent stress too, and the safety factor divides the larger of the two.
  auto point_fields = [&](const std::string& prefix, const Eigen::VectorXd& u, const std::vector<double>& vm,
                          const std::vector<double>& layer) {
    out << "<DataArray type=\"Float64\" Name=\"" << prefix
        << "displacement_mm\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (std::size_t v = 0; v < nn; ++v)
      put(out, u[3 * v], ' '), put(out, u[3 * v + 1], ' '), put(out, u[3 * v + 2], '\n');
    out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"" << prefix
        << "von_mises_mpa\" format=\"ascii\">\n";
    for (double x : vm) put(out, x, '\n');
    if (!layer.empty()) {
      out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"" << prefix
          << "layer_stress_mpa\" format=\"ascii\">\n";
      for (double x : layer) put(out, x, '\n');
    }
    out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"" << prefix
        << "safety_factor\" format=\"ascii\">\n";
    for (std::size_t v = 0; v < nn; ++v) {
      const double x = layer.empty() ? vm[v] : std::max(vm[v], layer[v]);
      put(out, x > 0 ? std::min(1e6, material.allowable() / x) : 1e6, '\n');
    }
    out << "</DataArray>\n";
  };
  point_fields("", cases.front().solution->displacement, nodal, layer_nodal);
  if (cases.size() > 1)
    for (const NamedSolution& c : cases)
      point_fields(c.name + ".", c.solution->displacement, c.solution->von_mises_nodal,
                   c.solution->layer_stress_nodal);
  out << "</PointData>\n<CellData Scalars=\"von_mises_max_gauss_mpa\">\n"
      << "<DataArray type=\"Float64\" Name=\"von_mises_max_gauss_mpa\" format=\"ascii\">\n";
  for (std::size_t e = 0; e < ne; ++e) {
    double peak = 0;
    for (const NamedSolution& c : cases) {
      const ElasticSolution& s = *c.solution;
      const int gp = s.gauss_points_per_element;
      peak = std::max(peak, *std::max_element(s.von_mises_gauss.begin() + e * gp,
                                              s.von_mises_gauss.begin() + (e + 1) * gp));
    }
    put(out, peak, '\n');
  }
  out << "</DataArray>\n</CellData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
         "format=\"ascii\">\n";
  for (const Vec3& x : mesh.nodes) put(out, x.x(), ' '), put(out, x.y(), ' '), put(out, x.z(), '\n');
  out << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" "
         "format=\"ascii\">\n";
  // VTK_QUADRATIC_TETRA uses the same node order as C3D10.
  for (std::size_t e = 0; e < ne; ++e) {
    for (int a = 0; a < npe; ++a) out << mesh.element(e)[a] << (a + 1 < npe ? ' ' : '\n');
  }
  out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t e = 1; e <= ne; ++e) out << e * npe << '\n';
  out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t e = 0; e < ne; ++e) out << (npe == 10 ? 24 : 10) << '\n';
  out << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}

void write_calculix_deck(std::ostream& out, const TetMesh& mesh, const Material& material,
                         const LoadCase& load) {
  out.precision(12);
  out << "** orthocast export: units mm, N, MPa\n*HEADING\northocast model\n*NODE, NSET=NALL\n";
  for (std::size_t v = 0; v < mesh.nodes.size(); ++v)
    out << v + 1 << ", " << mesh.nodes[v].x() << ", " << mesh.nodes[v].y() << ", " << mesh.nodes[v].z()
        << '\n';
  out << "*ELEMENT, TYPE=" << (mesh.nodes_per_element == 10 ? "C3D10" : "C3D4") << ", ELSET=EALL\n";
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    out << e + 1;
    for (int a = 0; a < mesh.nodes_per_element; ++a) {
      out << ", " << mesh.element(e)[a] + 1;
    }
    out << '\n';
  }
  if (!load.fixed_nodes.empty()) {
    out << "*NSET, NSET=FIXED\n";
    for (std::size_t i = 0; i < load.fixed_nodes.size(); ++i)
      out << load.fixed_nodes[i] + 1 << ((i % 12 == 11 || i + 1 == load.fixed_nodes.size()) ? "\n" : ", ");
  }
  out << "*MATERIAL, NAME=CAST\n*ELASTIC\n"
      << material.E_mpa << ", " << material.nu << '\n'
      << "*SOLID SECTION, ELSET=EALL, MATERIAL=CAST\n";
  // Oblique rollers: n · u = 0 as a linear equation (the dominant component first, as CalculiX eliminates
  // it).
  for (const RollerNode& r : load.roller_nodes) {
    int k = 0;
    r.normal.cwiseAbs().maxCoeff(&k);
    if (std::abs(std::abs(r.normal[k]) - 1.0) < 1e-9) continue;
    out << "*EQUATION\n3\n" << r.node + 1 << ", " << k + 1 << ", " << r.normal[k];
    for (int j = 0; j < 3; ++j)
      if (j != k) out << ", " << r.node + 1 << ", " << j + 1 << ", " << r.normal[j];
    out << '\n';
  }
  out << "*STEP\n*STATIC\n*BOUNDARY\n";
  if (!load.fixed_nodes.empty()) out << "FIXED, 1, 3, 0.\n";
  for (const RollerNode& r : load.roller_nodes) {
    int k = 0;
    r.normal.cwiseAbs().maxCoeff(&k);
    if (std::abs(std::abs(r.normal[k]) - 1.0) < 1e-9)
      out << r.node + 1 << ", " << k + 1 << ", " << k + 1 << ", 0.\n";
  }
  // Whole faces as face pressures (CalculiX integrates them itself); faces loaded in part (rings) as the
  // consistent nodal forces orthocast integrates, which CalculiX cannot express as a face load.
  bool any_whole = false;
  std::map<int, Vec3> ring_forces;
  for (const PressureFace& p : load.pressure) {
    if (p.region < 0) {
      any_whole = true;
      continue;
    }
    pressure_face_forces(mesh, load, p, [&](int node, const Vec3& f) {
      auto [it, inserted] = ring_forces.emplace(node, Vec3::Zero());
      it->second += f;
    });
  }
  for (const TractionLoad& t : load.tractions)
    for (const BoundaryFace& face : t.faces)
      traction_face_forces(mesh, t, face, [&](int node, const Vec3& f) {
        auto [it, inserted] = ring_forces.emplace(node, Vec3::Zero());
        it->second += f;
      });
  if (any_whole) {
    out << "*DLOAD\n";
    for (const PressureFace& p : load.pressure)
      if (p.region < 0)
        out << p.face.element + 1 << ", P" << p.face.local_face << ", " << p.pressure_mpa << '\n';
  }
  if (!ring_forces.empty()) {
    out << "*CLOAD\n";
    out.precision(14);  // CalculiX reads at most 20 characters a field: "-1.2345678901234e-17"
    for (const auto& [node, f] : ring_forces)
      for (int k = 0; k < 3; ++k)
        if (f[k] != 0) out << node + 1 << ", " << k + 1 << ", " << f[k] << '\n';
  }
  out << "*NODE PRINT, NSET=NALL\nU\n*EL PRINT, ELSET=EALL\nS\n*NODE FILE\nU\n*EL FILE\nS\n*END STEP\n";
}

}  // namespace orthocast::fem
