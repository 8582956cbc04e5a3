// Result files: the VTU holds every node and element with its fields; the CalculiX deck states the same
// model (nodes, elements, material, supports, pressures) card by card.
#include "fem/results_io.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "fem/fem_meshes.hpp"

namespace orthocast::fem {
namespace {

const Material kPP{"PP", 0.90, 1300.0, 0.42, 35.0};

struct Block {
  TetMesh mesh;
  LoadCase load;
  ElasticSolution solution;
};

// A 2 x 1 x 1 block clamped at x = 0, pressure on x = 2, one oblique roller.
Block clamped_block() {
  const test::GridMesh g = test::box_mesh(2, 1, 1, 2, 1, 1);
  Block b;
  b.mesh = make_quadratic(g.nodes, g.tets);
  for (std::size_t v = 0; v < b.mesh.nodes.size(); ++v)
    if (b.mesh.nodes[v].x() < 1e-12) b.load.fixed_nodes.push_back(static_cast<int>(v));
  for (const BoundaryFace& f : boundary_faces(b.mesh))
    if (b.mesh.nodes[f.nodes[0]].x() > 2 - 1e-12 && b.mesh.nodes[f.nodes[1]].x() > 2 - 1e-12 &&
        b.mesh.nodes[f.nodes[2]].x() > 2 - 1e-12)
      b.load.pressure.push_back({f, 1.5});
  b.solution = solve_elasticity(b.mesh, kPP, b.load);
  return b;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// The data lines between a card and the next card ("*...").
std::vector<std::string> card_lines(const std::string& deck, const std::string& card) {
  std::istringstream in(deck.substr(deck.find(card)));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> out;
  while (std::getline(in, line) && !line.empty() && line[0] != '*') out.push_back(line);
  return out;
}

TEST(Vtu, HoldsEveryNodeAndElementWithItsFields) {
  const Block b = clamped_block();
  std::ostringstream out;
  write_vtu(out, b.mesh, {{"load", &b.solution}}, kPP);
  const std::string vtu = out.str();
  EXPECT_NE(vtu.find("NumberOfPoints=\"" + std::to_string(b.mesh.nodes.size()) + "\""), std::string::npos);
  EXPECT_NE(vtu.find("NumberOfCells=\"" + std::to_string(b.mesh.element_count()) + "\""), std::string::npos);
  for (const char* field : {"displacement_mm", "von_mises_mpa", "safety_factor", "von_mises_max_gauss_mpa"})
    EXPECT_NE(vtu.find(std::string("Name=\"") + field + "\""), std::string::npos) << field;
  EXPECT_EQ(vtu.find("load.von_mises_mpa"), std::string::npos);  // one case: no per-case fields
  // Two cases: the envelope unsuffixed, and each case's own fields.
  std::ostringstream two;
  write_vtu(two, b.mesh, {{"load", &b.solution}, {"again", &b.solution}}, kPP);
  for (const char* field :
       {"von_mises_mpa", "load.von_mises_mpa", "again.displacement_mm", "again.safety_factor"})
    EXPECT_NE(two.str().find(std::string("Name=\"") + field + "\""), std::string::npos) << field;
  // With a layer criterion: its field, and the safety factor dividing the larger stress at each node.
  Block layered = clamped_block();
  layered.solution.layer_stress_nodal.assign(layered.mesh.nodes.size(), 0.0);
  layered.solution.layer_stress_nodal[0] = 2 * layered.solution.von_mises_nodal[0] + 1;
  std::ostringstream with_layers;
  write_vtu(with_layers, layered.mesh, {{"load", &layered.solution}}, kPP);
  const std::string lv = with_layers.str();
  ASSERT_NE(lv.find("Name=\"layer_stress_mpa\""), std::string::npos);
  std::istringstream sf(lv.substr(lv.find('\n', lv.find("Name=\"safety_factor\"")) + 1));
  double first = 0;
  sf >> first;
  EXPECT_NEAR(first, kPP.allowable() / layered.solution.layer_stress_nodal[0], 1e-6 * first);
  EXPECT_EQ(vtu.find("layer_stress_mpa"), std::string::npos);  // none without one
  const std::string types = vtu.substr(vtu.find("Name=\"types\""));
  EXPECT_EQ(count(types.substr(0, types.find("</DataArray>")), "\n24"),
            b.mesh.element_count());  // VTK_QUADRATIC_TETRA
}

TEST(CalculixDeck, StatesTheSameModelCardByCard) {
  const Block b = clamped_block();
  std::ostringstream out;
  write_calculix_deck(out, b.mesh, kPP, b.load);
  const std::string deck = out.str();
  EXPECT_EQ(card_lines(deck, "*NODE, NSET=NALL").size(), b.mesh.nodes.size());
  const auto elements = card_lines(deck, "*ELEMENT, TYPE=C3D10");
  ASSERT_EQ(elements.size(), b.mesh.element_count());
  EXPECT_EQ(count(elements.front(), ","), 10u);  // number + 10 nodes
  std::size_t fixed = 0;
  for (const std::string& line : card_lines(deck, "*NSET, NSET=FIXED")) fixed += count(line, ",") + 1;
  EXPECT_EQ(fixed, b.load.fixed_nodes.size());
  EXPECT_EQ(card_lines(deck, "*ELASTIC").front(), "1300, 0.42");
  EXPECT_NE(deck.find("FIXED, 1, 3, 0."), std::string::npos);
  EXPECT_EQ(card_lines(deck, "*DLOAD").size(), b.load.pressure.size());
  EXPECT_NE(deck.find("*NODE PRINT"), std::string::npos);
  EXPECT_NE(deck.find("*END STEP"), std::string::npos);
}

}  // namespace
}  // namespace orthocast::fem
