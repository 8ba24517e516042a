#include "hexmesh/export.h"

#include <algorithm>
#include <map>
#include <numeric>

#include "core/error.h"
#include "hexmesh/gmsh_session.h"

namespace mhx::hexmesh {

namespace {

constexpr int kLine = 1, kQuad = 3, kHex = 5;  // Gmsh element types

const std::map<MeshFormat, std::pair<const char*, const char*>>& format_names() {
  static const std::map<MeshFormat, std::pair<const char*, const char*>> names{
      {MeshFormat::Msh41, {"msh41", "mesh.msh"}}, {MeshFormat::Msh22, {"msh22", "mesh.msh"}},
      {MeshFormat::Inp, {"inp", "mesh.inp"}},     {MeshFormat::Bdf, {"bdf", "mesh.bdf"}},
      {MeshFormat::Unv, {"unv", "mesh.unv"}},     {MeshFormat::Vtk, {"vtk", "mesh.vtk"}},
      {MeshFormat::Su2, {"su2", "mesh.su2"}}};
  return names;
}

/// Formats whose writers repeat an element once per physical group it belongs to.
bool repeats_elements(MeshFormat f) { return f == MeshFormat::Msh22; }

/// Gmsh element tags from `next` on, `count` of them.
std::vector<std::size_t> element_tags(std::size_t count, std::size_t& next) {
  std::vector<std::size_t> tags(count);
  std::iota(tags.begin(), tags.end(), next);
  next += count;
  return tags;
}

template <std::size_t N>
std::vector<std::size_t> node_tags(const std::vector<std::array<int, N>>& elements) {
  std::vector<std::size_t> out;
  out.reserve(N * elements.size());
  for (const auto& e : elements)
    for (int v : e) out.push_back(static_cast<std::size_t>(v) + 1);
  return out;
}

/// The hexes as one discrete volume per block (entity and physical group k+1), the nodes on the
/// first. Returns the volumes' tags.
std::vector<int> add_volumes(const HexMesh& mesh, const geometry::Normalisation& to_model, std::size_t& next_element) {
  std::vector<std::size_t> tags(mesh.nodes.size());
  std::vector<double> coords;
  coords.reserve(3 * mesh.nodes.size());
  for (size_t i = 0; i < mesh.nodes.size(); ++i) {
    tags[i] = i + 1;
    const Vec3 p = to_model.to_model(mesh.nodes[i]);
    coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  }
  std::map<int, std::vector<std::array<int, 8>>> by_block;
  for (size_t e = 0; e < mesh.hexes.size(); ++e) by_block[mesh.block[e].value].push_back(mesh.hexes[e]);
  std::vector<int> volumes;
  for (const auto& [block, hexes] : by_block) {
    const int entity = gmsh::model::addDiscreteEntity(3, block + 1);
    if (volumes.empty()) gmsh::model::mesh::addNodes(3, entity, tags, coords);
    volumes.push_back(entity);
    gmsh::model::mesh::addElementsByType(entity, kHex, element_tags(hexes.size(), next_element), node_tags(hexes));
    const int group = gmsh::model::addPhysicalGroup(3, {entity}, block + 1);
    gmsh::model::setPhysicalName(3, group, "block_" + std::to_string(block));
  }
  return volumes;
}

/// The surface and curve groups as discrete entities with physical groups k+1.
void add_boundary_groups(const MeshGroups& groups, std::size_t& next_element) {
  for (size_t k = 0; k < groups.surfaces.size(); ++k) {
    const auto& g = groups.surfaces[k];
    const int tag = static_cast<int>(k) + 1;
    gmsh::model::addDiscreteEntity(2, tag);
    gmsh::model::mesh::addElementsByType(tag, kQuad, element_tags(g.quads.size(), next_element), node_tags(g.quads));
    gmsh::model::setPhysicalName(2, gmsh::model::addPhysicalGroup(2, {tag}, tag), g.name);
  }
  for (size_t k = 0; k < groups.curves.size(); ++k) {
    const auto& g = groups.curves[k];
    const int tag = static_cast<int>(k) + 1;
    gmsh::model::addDiscreteEntity(1, tag);
    gmsh::model::mesh::addElementsByType(tag, kLine, element_tags(g.lines.size(), next_element), node_tags(g.lines));
    gmsh::model::setPhysicalName(1, gmsh::model::addPhysicalGroup(1, {tag}, tag), g.name);
  }
}

}  // namespace

std::string gmsh_version() {
  GmshSession session;
  std::string version;
  gmsh::option::getString("General.Version", version);
  return version;
}

const std::vector<MeshFormat>& all_formats() {
  static const std::vector<MeshFormat> all{MeshFormat::Msh41, MeshFormat::Msh22, MeshFormat::Inp, MeshFormat::Bdf,
                                           MeshFormat::Unv,   MeshFormat::Vtk,   MeshFormat::Su2};
  return all;
}

const char* to_string(MeshFormat f) { return format_names().at(f).first; }

std::optional<MeshFormat> format_from_string(const std::string& name) {
  for (const auto& [f, n] : format_names())
    if (name == n.first) return f;
  return std::nullopt;
}

std::string file_name(MeshFormat f) { return format_names().at(f).second; }

void write_mesh_files(const std::filesystem::path& dir, const HexMesh& mesh, const MeshGroups& groups,
                      const std::vector<MeshFormat>& formats, const geometry::Normalisation& to_model) {
  if (formats.empty()) return;
  GmshSession session;
  std::string writing;
  try {
    std::size_t next_element = 1;
    const std::vector<int> volumes = add_volumes(mesh, to_model, next_element);
    add_boundary_groups(groups, next_element);
    const int solid = gmsh::model::addPhysicalGroup(3, volumes, groups.blocks + 1);
    gmsh::model::setPhysicalName(3, solid, "solid");
    gmsh::option::setNumber("Mesh.SaveAll", 0);
    gmsh::option::setNumber("Mesh.SaveGroupsOfNodes", 1);
    // Formats that keep the solid's group first, then the others without it.
    std::vector<MeshFormat> order = formats;
    std::stable_partition(order.begin(), order.end(), [](MeshFormat f) { return !repeats_elements(f); });
    bool solid_removed = false;
    for (const MeshFormat f : order) {
      if (repeats_elements(f) && !solid_removed) {
        gmsh::model::removePhysicalGroups({{3, solid}});
        solid_removed = true;
      }
      gmsh::option::setNumber("Mesh.MshFileVersion", f == MeshFormat::Msh22 ? 2.2 : 4.1);
      writing = file_name(f);
      gmsh::write((dir / writing).string());
    }
  } catch (...) {
    throw StageError("output", (writing.empty() ? std::string("building the mesh for Gmsh") : "writing " + writing) +
                                   ": " + last_gmsh_error());
  }
}

}  // namespace mhx::hexmesh
