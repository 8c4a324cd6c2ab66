// The Gmsh plugin (libmpsfem_gmsh.so, beside the executables): the one place that links Gmsh,
// loaded by read_section_mesh (gmsh_mesh.cpp) only when a case names a Gmsh file, so that no
// process pays for loading Gmsh and its geometry kernel otherwise (0.2 s at every start).
#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

#include "common/error.hpp"
#include "common/gmsh_mesh.hpp"

namespace mpsfem {

namespace {

constexpr int kQuad4 = 3;  // Gmsh's element type of the 4-node quadrilateral

// Gmsh's API is one global model: opened for one file, closed after it, with its messages kept
// from the terminal and its last error line taken for ours.
class GmshSession {
 public:
  GmshSession() {
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::logger::start();
  }
  ~GmshSession() {
    gmsh::logger::stop();
    gmsh::finalize();
  }
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

  static std::string last_error() {
    std::vector<std::string> log;
    gmsh::logger::get(log);
    for (auto it = log.rbegin(); it != log.rend(); ++it)
      if (it->rfind("Error", 0) == 0) return *it;
    return "no message";
  }
};

double area2(const std::vector<double>& x, const std::vector<double>& y,
             const std::vector<int>& loop) {
  double a = 0.0;
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const int i = loop[k], j = loop[(k + 1) % loop.size()];
    a += x[i] * y[j] - x[j] * y[i];
  }
  return a;
}

SectionMesh read(const std::string& path, const std::string& field) {
  auto fail = [&](const std::string& why) {
    throw UserError(field + " = \"" + path + "\": " + why);
  };
  GmshSession session;
  try {
    gmsh::open(path);
    if (path.size() > 4 && path.compare(path.size() - 4, 4, ".geo") == 0)
      gmsh::model::mesh::generate(2);
  } catch (...) {
    fail("Gmsh cannot read it: " + GmshSession::last_error());
  }
  std::vector<std::size_t> tags;
  std::vector<double> coord, parametric;
  gmsh::model::mesh::getNodes(tags, coord, parametric, -1, -1, false, false);
  std::vector<int> types;
  std::vector<std::vector<std::size_t>> element_tags, element_nodes;
  gmsh::model::mesh::getElements(types, element_tags, element_nodes, 2, -1);
  SectionMesh m;
  // Nodes in the quadrilaterals' order of first use: the geometry's own points and anything no
  // element holds stay out (a node without stiffness would make the structure singular).
  std::map<std::size_t, std::size_t> position;  // Gmsh tag -> its place in tags
  for (std::size_t k = 0; k < tags.size(); ++k) position[tags[k]] = k;
  std::map<std::size_t, int> index;  // Gmsh tag -> ours
  auto node = [&](std::size_t tag) {
    const auto [it, fresh] = index.try_emplace(tag, static_cast<int>(m.x.size()));
    if (fresh) {
      const std::size_t k = position.at(tag);
      m.x.push_back(coord[3 * k]);
      m.y.push_back(coord[3 * k + 1]);
    }
    return it->second;
  };
  for (std::size_t t = 0; t < types.size(); ++t) {
    if (types[t] != kQuad4) {
      std::string name;
      int dim = 0, order = 0, nodes = 0, primary = 0;
      std::vector<double> local;
      gmsh::model::mesh::getElementProperties(types[t], name, dim, order, nodes, local, primary);
      std::ostringstream os;
      os << element_tags[t].size() << " elements of type " << name
         << ": plane elements are 4-node quadrilaterals (Recombine the surfaces in Gmsh)";
      fail(os.str());
    }
    for (std::size_t e = 0; e < element_tags[t].size(); ++e) {
      std::array<int, 4> q{};
      for (int c = 0; c < 4; ++c) q[c] = node(element_nodes[t][4 * e + c]);
      const std::vector<int> corners(q.begin(), q.end());
      if (area2(m.x, m.y, corners) < 0.0) std::reverse(q.begin(), q.end());
      m.quads.push_back(q);
    }
  }
  if (m.quads.empty()) fail("no 2D elements: mesh the surfaces (gmsh -2, or a .geo)");
  // The boundary: edges of one quadrilateral only, each the way its (counter-clockwise) quad
  // runs, chained into loops; the outer boundary is the loop of largest area.
  std::map<std::pair<int, int>, int> count;
  for (const auto& q : m.quads)
    for (int c = 0; c < 4; ++c) ++count[std::minmax(q[c], q[(c + 1) % 4])];
  std::map<int, int> next;
  for (const auto& q : m.quads)
    for (int c = 0; c < 4; ++c) {
      const int a = q[c], b = q[(c + 1) % 4];
      if (count[std::minmax(a, b)] != 1) continue;
      if (!next.emplace(a, b).second) {
        std::ostringstream os;
        os << "two boundary edges leave node at (" << m.x[a] << ", " << m.y[a]
           << "): the mesh's boundary must be simple loops";
        fail(os.str());
      }
    }
  std::set<int> seen;
  double largest = 0.0;
  for (const auto& [start, unused] : next) {
    if (seen.contains(start)) continue;
    std::vector<int> loop;
    for (int n = start; !seen.contains(n); n = next.at(n)) {
      seen.insert(n);
      loop.push_back(n);
      if (!next.contains(n)) fail("its boundary does not close");
    }
    const double a = area2(m.x, m.y, loop);
    if (a > largest) {
      largest = a;
      m.outline = std::move(loop);
    }
  }
  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups);
  for (const auto& [dim, tag] : groups) {
    if (dim > 1) continue;
    std::string name;
    gmsh::model::getPhysicalName(dim, tag, name);
    std::vector<std::size_t> group_tags;
    std::vector<double> group_coord;
    gmsh::model::mesh::getNodesForPhysicalGroup(dim, tag, group_tags, group_coord);
    std::vector<int>& nodes = m.groups[name.empty() ? std::to_string(tag) : name];
    for (std::size_t t : group_tags)
      if (index.contains(t)) nodes.push_back(index.at(t));
  }
  return m;
}

}  // namespace

}  // namespace mpsfem

// The plugin's one entry: the mesh, or the error's line in `error` (no exception crosses it).
extern "C" void mpsfem_read_section_mesh(const std::string& path, const std::string& field,
                                         mpsfem::SectionMesh& mesh, std::string& error) {
  try {
    mesh = mpsfem::read(path, field);
  } catch (const std::exception& e) {
    error = e.what();
  }
}
