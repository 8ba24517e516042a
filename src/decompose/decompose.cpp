// Block decomposition with OpenCASCADE: BRepAlgoAPI_Splitter with the partition faces and the
// concave-edge planes as tools, internal faces dropped, regions classified by their faces'
// corners (DESIGN §4.7).
#include "decompose/decompose.h"

#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepAlgoAPI_Splitter.hxx>
#include <tuple>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepLib.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepTools.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <ElSLib.hxx>
#include <GProp_GProps.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <Poly_Triangulation.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Iterator.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <TopoDS_Wire.hxx>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include "core/error.h"
#include "decompose/block_topology.h"
#include "decompose/hole_cuts.h"
#include "decompose/occ_blocks.h"
#include "geometry/occ_faces.h"
#include "geometry/occ_solid.h"

namespace mhx::decompose {

const char* to_string(BlockKind kind) {
  switch (kind) {
    case BlockKind::Mappable: return "mappable";
    case BlockKind::Swept: return "swept";
    case BlockKind::Other: return "other";
  }
  return "?";
}

int Decomposition::count(BlockKind kind) const {
  return static_cast<int>(std::count_if(blocks.begin(), blocks.end(), [&](const Block& b) { return b.kind == kind; }));
}

BlockShapes::BlockShapes() : impl_(std::make_shared<BlockShapesImpl>()) {}
BlockShapes::BlockShapes(std::shared_ptr<const BlockShapesImpl> impl) : impl_(std::move(impl)) {}
std::size_t BlockShapes::size() const { return impl_->solids.size(); }

void BlockShapes::write_step(const std::filesystem::path& path, const geometry::Normalisation& to_model) const {
  BRep_Builder builder;
  TopoDS_Compound compound;
  builder.MakeCompound(compound);
  for (const auto& s : impl_->solids) builder.Add(compound, s);
  // The writer prints its own statistics; medialhex reports instead.
  Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
  STEPControl_Writer writer;
  if (writer.Transfer(geometry::in_model_units(compound, to_model), STEPControl_AsIs) != IFSelect_RetDone ||
      writer.Write(path.string().c_str()) != IFSelect_RetDone)
    throw std::runtime_error("cannot write " + path.string());
}

bool bounds(const TopoDS_Shape& edge) {
  return edge.Orientation() == TopAbs_FORWARD || edge.Orientation() == TopAbs_REVERSED;
}

gp_Vec oriented_tangent(const TopoDS_Edge& edge, bool at_end) {
  BRepAdaptor_Curve c(edge);
  const bool reversed = edge.Orientation() == TopAbs_REVERSED;
  // The end of the oriented edge is the first parameter when the edge is reversed.
  const bool first = at_end == reversed;
  const double t = first ? c.FirstParameter() : c.LastParameter();
  gp_Pnt p;
  gp_Vec d;
  c.D1(t, p, d);
  if (reversed) d.Reverse();
  const double len = d.Magnitude();
  return len > 0 ? d / len : d;
}

std::vector<TopoDS_Edge> ordered_edges(const TopoDS_Wire& wire, const TopoDS_Face& face) {
  BRep_Builder builder;
  TopoDS_Wire bounding;
  builder.MakeWire(bounding);
  for (TopoDS_Iterator it(wire); it.More(); it.Next())
    if (bounds(it.Value())) builder.Add(bounding, it.Value());
  std::vector<TopoDS_Edge> out;
  for (BRepTools_WireExplorer we(bounding, face); we.More(); we.Next())
    if (!BRep_Tool::Degenerated(we.Current())) out.push_back(we.Current());
  return out;
}

namespace {

Vec3 to_vec(const gp_XYZ& p) { return {p.X(), p.Y(), p.Z()}; }

/// Corners, curves and holes of one face.
BlockFace classify_face(const TopoDS_Face& face, double corner_angle) {
  BlockFace out;
  TopTools_IndexedMapOfShape edges;
  for (TopExp_Explorer e(face, TopAbs_EDGE); e.More(); e.Next())
    if (bounds(e.Current())) edges.Add(e.Current());
  out.curves = edges.Extent();
  const TopoDS_Wire outer = BRepTools::OuterWire(face);
  for (TopExp_Explorer w(face, TopAbs_WIRE); w.More(); w.Next()) {
    bool boundary = false;
    for (TopExp_Explorer e(w.Current(), TopAbs_EDGE); e.More() && !boundary; e.Next()) boundary = bounds(e.Current());
    if (boundary && !w.Current().IsSame(outer)) ++out.holes;
  }
  const std::vector<TopoDS_Edge> ordered = ordered_edges(outer, face);
  const size_t n = ordered.size();
  for (size_t i = 0; i < n; ++i) {
    const gp_Vec in = oriented_tangent(ordered[i], true);
    const gp_Vec out_t = oriented_tangent(ordered[(i + 1) % n], false);
    const double c = std::clamp(in.Dot(out_t), -1.0, 1.0);
    if (std::acos(c) > corner_angle) ++out.corners;
  }
  return out;
}

/// Whether the solid's boundary is concave at `edge` between faces `f1` and `f2` (both
/// oriented as in the solid). The face lies to the left of its oriented edges seen from the
/// outward normal, so n1 × t points into f1; it is concave where that runs out along n2.
bool is_concave(const TopoDS_Edge& edge, const TopoDS_Face& f1, const TopoDS_Face& f2) {
  TopoDS_Edge in_f1;
  for (TopExp_Explorer e(f1, TopAbs_EDGE); e.More(); e.Next())
    if (e.Current().IsSame(edge)) in_f1 = TopoDS::Edge(e.Current());
  if (in_f1.IsNull()) return false;
  BRepAdaptor_Curve c(in_f1);
  const double t = 0.5 * (c.FirstParameter() + c.LastParameter());
  gp_Pnt p;
  gp_Vec d;
  c.D1(t, p, d);
  if (in_f1.Orientation() == TopAbs_REVERSED) d.Reverse();
  if (d.Magnitude() <= 0) return false;
  d.Normalize();
  const gp_Vec n1 = outward_normal(f1, p), n2 = outward_normal(f2, p);
  if (n1.Magnitude() == 0 || n2.Magnitude() == 0) return false;
  const gp_Vec into_f1 = n1.Crossed(d);
  return into_f1.Dot(n2) > std::sin(5.0 * std::numbers::pi / 180);
}

/// The faces on both sides of each edge of `shape` (seams and edges with other counts skipped).
std::vector<std::tuple<TopoDS_Edge, TopoDS_Face, TopoDS_Face>> edge_face_pairs(const TopoDS_Shape& shape) {
  TopTools_IndexedDataMapOfShapeListOfShape map;
  TopExp::MapShapesAndAncestors(shape, TopAbs_EDGE, TopAbs_FACE, map);
  std::vector<std::tuple<TopoDS_Edge, TopoDS_Face, TopoDS_Face>> out;
  for (int i = 1; i <= map.Extent(); ++i) {
    const auto& faces = map.FindFromIndex(i);
    if (faces.Extent() != 2) continue;
    const TopoDS_Face& a = TopoDS::Face(faces.First());
    const TopoDS_Face& b = TopoDS::Face(faces.Last());
    if (a.IsSame(b)) continue;  // a seam
    out.emplace_back(TopoDS::Edge(map.FindKey(i)), a, b);
  }
  return out;
}

/// Big planar faces through the planar faces that meet at concave edges of `solid`, one per
/// distinct plane, each covering the solid's bounding box.
std::vector<TopoDS_Face> concave_planes(const TopoDS_Shape& solid, const geometry::BoundaryModel& boundary) {
  std::vector<gp_Pln> planes;
  auto add = [&](const TopoDS_Face& f) {
    BRepAdaptor_Surface s(f);
    if (s.GetType() != GeomAbs_Plane) return;
    const gp_Pln pl = s.Plane();
    const double tol = 1e-6 * boundary.diagonal;
    for (const auto& q : planes)
      if (q.Axis().IsParallel(pl.Axis(), 1e-6) && q.Distance(pl.Location()) < tol) return;
    planes.push_back(pl);
  };
  for (const auto& [e, a, b] : edge_face_pairs(solid))
    if (is_concave(e, a, b) || is_concave(e, b, a)) {
      add(a);
      add(b);
    }
  // A cylinder meeting one of those planes at a concave edge, its axis along the plane's
  // normal (a round boss on a plate): the whole cylinder, on through the plate, so that the
  // blocks under the boss end where the boss's own do.
  std::vector<gp_Cylinder> cylinders;
  for (const auto& [e, a, b] : edge_face_pairs(solid)) {
    if (!(is_concave(e, a, b) || is_concave(e, b, a))) continue;
    BRepAdaptor_Surface sa(a), sb(b);
    const bool ab = sa.GetType() == GeomAbs_Plane && sb.GetType() == GeomAbs_Cylinder;
    const bool ba = sb.GetType() == GeomAbs_Plane && sa.GetType() == GeomAbs_Cylinder;
    if (!ab && !ba) continue;
    const gp_Pln pl = ab ? sa.Plane() : sb.Plane();
    const gp_Cylinder cyl = ab ? sb.Cylinder() : sa.Cylinder();
    if (!cyl.Axis().IsParallel(pl.Axis(), 1e-6)) continue;
    const double tol = 1e-6 * boundary.diagonal;
    bool known = false;
    for (const auto& c : cylinders)
      known = known || (c.Axis().IsCoaxial(cyl.Axis(), 1e-6, tol) && std::abs(c.Radius() - cyl.Radius()) < tol);
    if (!known) cylinders.push_back(cyl);
  }
  const Vec3 centre = boundary.bbox.center();
  const double half = boundary.diagonal;
  std::vector<TopoDS_Face> out;
  for (const auto& cyl : cylinders) {
    double u, v;
    ElSLib::Parameters(cyl, gp_Pnt(centre.x(), centre.y(), centre.z()), u, v);
    BRepBuilderAPI_MakeFace mf(cyl, 0, 2 * std::numbers::pi, v - half, v + half);
    if (mf.IsDone()) out.push_back(mf.Face());
  }
  for (auto pl : planes) {
    // Re-centre the plane's frame on the box centre so that ±half covers the solid.
    double u, v;
    ElSLib::Parameters(pl, gp_Pnt(centre.x(), centre.y(), centre.z()), u, v);
    BRepBuilderAPI_MakeFace mf(pl, u - half, u + half, v - half, v + half);
    if (mf.IsDone()) out.push_back(mf.Face());
  }
  return out;
}

/// Rebuilds `solid` without the faces marked INTERNAL (a cut that ended inside it); appends
/// them to `dropped`.
TopoDS_Solid drop_internal_faces(const TopoDS_Solid& solid, std::vector<TopoDS_Shape>& dropped) {
  bool any = false;
  for (TopExp_Explorer f(solid, TopAbs_FACE); f.More(); f.Next()) any |= f.Current().Orientation() == TopAbs_INTERNAL;
  if (!any) return solid;
  BRep_Builder builder;
  TopoDS_Solid out;
  builder.MakeSolid(out);
  for (TopExp_Explorer sh(solid, TopAbs_SHELL); sh.More(); sh.Next()) {
    TopoDS_Shell shell;
    builder.MakeShell(shell);
    int kept = 0;
    for (TopExp_Explorer f(sh.Current(), TopAbs_FACE); f.More(); f.Next()) {
      if (f.Current().Orientation() == TopAbs_INTERNAL) {
        dropped.push_back(f.Current());
        continue;
      }
      builder.Add(shell, f.Current());
      ++kept;
    }
    if (kept == 0) continue;  // a shell of internal faces only (a cut ending inside the region)
    shell.Closed(BRep_Tool::IsClosed(shell));
    builder.Add(out, shell);
  }
  return out;
}

/// ", from partition surfaces a, b, …" for the keys up to `last_surface` (the rest are planes
/// added at concave edges or holes), at most 8 of them; empty if none.
std::string surface_list(const std::set<int>& keys, int last_surface) {
  std::string out;
  int listed = 0, more = 0;
  for (int k : keys) {
    if (k > last_surface) continue;
    if (listed == 8) {
      ++more;
      continue;
    }
    out += (listed++ == 0 ? ", from partition surfaces " : ", ") + std::to_string(k);
  }
  if (more > 0) out += " and " + std::to_string(more) + " more";
  return out;
}

/// Triangulation tolerance of the regions (for their volumes and the blocks' VTK output),
/// relative to the diagonal.
constexpr double kDeflection = 2e-3;

/// The volume enclosed by the shape's triangulation (made at `deflection` if it has none that
/// fine), by the divergence theorem; its centroid in `centre`. Not OpenCASCADE's integration
/// over the faces: that runs over the faces' parameter domains, bounded by their pcurves, and
/// the pcurves of faces cut at a loose fuzzy value are off by about that value (the plate
/// with holes' regions then sum to 1.7 % less than the solid, while their triangulations, and
/// the same regions read back from STEP, which re-projects the pcurves, sum to it).
double volume_of(const TopoDS_Shape& s, double deflection, Vec3* centre = nullptr) {
  if (!(deflection > 0)) throw StageError("decompose", "no triangulation tolerance");
  BRepMesh_IncrementalMesh(s, deflection, false, 0.5, false);
  double volume = 0;
  Vec3 moment = Vec3::Zero();
  for (TopExp_Explorer f(s, TopAbs_FACE); f.More(); f.Next()) {
    const TopoDS_Face& face = TopoDS::Face(f.Current());
    if (!bounds(face)) continue;  // an internal face encloses nothing
    TopLoc_Location loc;
    const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, loc);
    if (tri.IsNull()) {
      // Not triangulated: OpenCASCADE's integration after all.
      GProp_GProps props;
      BRepGProp::VolumeProperties(s, props, 1e-7);
      if (centre) *centre = to_vec(props.CentreOfMass().XYZ());
      return props.Mass();
    }
    const bool flip = face.Orientation() == TopAbs_REVERSED;
    for (int i = 1; i <= tri->NbTriangles(); ++i) {
      int a, b, c;
      tri->Triangle(i).Get(a, b, c);
      if (flip) std::swap(b, c);
      const Vec3 pa = to_vec(tri->Node(a).Transformed(loc).XYZ()), pb = to_vec(tri->Node(b).Transformed(loc).XYZ()),
                 pc = to_vec(tri->Node(c).Transformed(loc).XYZ());
      const double v = pa.dot(pb.cross(pc)) / 6;  // the tetrahedron with the origin
      volume += v;
      moment += v * (pa + pb + pc) / 4;
    }
  }
  if (centre) *centre = volume != 0 ? Vec3(moment / volume) : Vec3(moment);
  return volume;
}

/// Mappable, swept or other, from the faces and their adjacency in the block.
void classify_block(const TopoDS_Solid& solid, double corner_angle, double smooth_angle, double sliver_width,
                    const TopTools_DataMapOfShapeInteger& origin, Block& block) {
  TopTools_IndexedMapOfShape faces;
  TopExp::MapShapes(solid, TopAbs_FACE, faces);
  const int nf = faces.Extent();
  for (int i = 1; i <= nf; ++i) block.faces.push_back(classify_face(TopoDS::Face(faces(i)), corner_angle));
  // Face adjacency through shared edges.
  std::vector<std::vector<bool>> adjacent(nf, std::vector<bool>(nf, false));
  for (const auto& [e, a, b] : edge_face_pairs(solid)) {
    const int ia = faces.FindIndex(a) - 1, ib = faces.FindIndex(b) - 1;
    if (ia >= 0 && ib >= 0) adjacent[ia][ib] = adjacent[ib][ia] = true;
    block.concave_edges += is_concave(e, a, b) || is_concave(e, b, a);
  }
  int holed = -1;  // a face with a hole: not a logical cube, but may be a sweep's source
  for (int i = 0; i < nf && holed < 0; ++i)
    if (block.faces[i].holes > 0) holed = i;
  auto four = [&](int i) { return block.faces[i].corners == 4 && block.faces[i].holes == 0; };
  CubeTopology cube;
  if (holed < 0) {
    cube = cube_topology(solid, smooth_angle, sliver_width, origin);
    block.logical_faces = cube.logical_faces;
    if (cube.ok) {
      block.kind = BlockKind::Mappable;
      return;
    }
  }
  for (int s = 0; s < nf; ++s)
    for (int t = s + 1; t < nf; ++t) {
      // One four-sided side face per edge of the source (edges meeting smoothly, without a
      // corner between them, still have a side face each).
      if (adjacent[s][t] || block.faces[s].curves != block.faces[t].curves) continue;
      bool ok = nf == block.faces[s].curves + 2;
      for (int k = 0; ok && k < nf; ++k)
        if (k != s && k != t) ok = four(k) && adjacent[k][s] && adjacent[k][t];
      if (ok) {
        block.kind = BlockKind::Swept;
        return;
      }
    }
  if (holed >= 0) {
    block.why = "face " + std::to_string(holed) + " has a hole";
    return;
  }
  int worst = 0;
  for (int i = 0; i < nf; ++i)
    if (std::abs(block.faces[i].corners - 4) > std::abs(block.faces[worst].corners - 4)) worst = i;
  block.why = "not a cube: " + cube.why + " (" + std::to_string(nf) + " faces; face " + std::to_string(worst) +
              " has " + std::to_string(block.faces[worst].corners) + " corners)";
  if (block.concave_edges > 0) block.why += "; " + std::to_string(block.concave_edges) + " concave edges";
}

/// The block's boundary triangulation (made for its volume, by volume_of).
void triangulate_block(const TopoDS_Solid& solid, Block& block) {
  for (TopExp_Explorer f(solid, TopAbs_FACE); f.More(); f.Next()) {
    const TopoDS_Face& face = TopoDS::Face(f.Current());
    TopLoc_Location loc;
    const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, loc);
    if (tri.IsNull()) continue;
    const int base = static_cast<int>(block.points.size());
    for (int i = 1; i <= tri->NbNodes(); ++i) block.points.push_back(to_vec(tri->Node(i).Transformed(loc).XYZ()));
    const bool flip = face.Orientation() == TopAbs_REVERSED;
    for (int i = 1; i <= tri->NbTriangles(); ++i) {
      int a, b, c;
      tri->Triangle(i).Get(a, b, c);
      if (flip) std::swap(b, c);
      block.triangles.push_back({base + a - 1, base + b - 1, base + c - 1});
    }
  }
}

/// Block `id` of `out` from its region (volume and centroid already known): its kind and its
/// boundary triangulation.
Block make_block(int id, const TopoDS_Solid& region, double volume, const Vec3& centroid, const Decomposition& out,
                 double corner, const TopTools_DataMapOfShapeInteger& origin) {
  Block b;
  b.id = BlockId(id);
  b.volume = volume;
  b.centroid = centroid;
  classify_block(region, corner, out.smooth_angle, out.sliver_width, origin, b);
  triangulate_block(region, b);
  return b;
}

struct SplitResult {
  std::vector<TopoDS_Solid> solids;
  TopTools_DataMapOfShapeInteger origin;  ///< split images of the tools -> their keys
  std::vector<char> invalid_ids;          ///< per solid: BRepCheck_Analyzer rejects it
  std::vector<double> volumes;            ///< per solid (of its triangulation)
  std::vector<Vec3> centroids;            ///< per solid
  int internal = 0;                       ///< faces left inside a region (dropped)
  std::set<int> internal_keys;            ///< the keys of the tools they come from
  double volume = 0;                      ///< Σ volumes
  int invalid = 0;
  SideMismatch mismatch;                  ///< sides of the regions' cubes their neighbours lack
  bool ok = false;
};

SplitResult split(const TopoDS_Shape& solid, const std::vector<std::pair<TopoDS_Face, int>>& tool_faces,
                  double fuzzy, double deflection) {
  SplitResult out;
  try {
    TopTools_ListOfShape args, tools;
    args.Append(solid);
    for (const auto& [f, key] : tool_faces) tools.Append(f);
    BRepAlgoAPI_Splitter splitter;
    splitter.SetArguments(args);
    splitter.SetTools(tools);
    splitter.SetFuzzyValue(fuzzy);
    splitter.SetRunParallel(false);
    splitter.Build();
    if (splitter.HasErrors() || !splitter.IsDone()) return out;
    for (const auto& [f, key] : tool_faces) {
      const TopTools_ListOfShape& images = splitter.Modified(f);
      if (images.IsEmpty()) out.origin.Bind(f, key);
      for (const auto& im : images) out.origin.Bind(im, key);
    }
    for (TopExp_Explorer s(splitter.Shape(), TopAbs_SOLID); s.More(); s.Next()) {
      std::vector<TopoDS_Shape> inside;
      TopoDS_Solid piece = drop_internal_faces(TopoDS::Solid(s.Current()), inside);
      out.internal += static_cast<int>(inside.size());
      for (const auto& f : inside)
        if (out.origin.IsBound(f)) out.internal_keys.insert(out.origin.Find(f));
      out.centroids.emplace_back();
      out.volumes.push_back(volume_of(piece, deflection, &out.centroids.back()));
      out.volume += out.volumes.back();
      bool bad = !BRepCheck_Analyzer(piece).IsValid();
      if (bad) {
        // The splitter leaves some edges' tolerances below their pcurves' distance from the
        // 3D curve (up to the fuzzy value): raise them to it, the geometry as it is.
        BRepLib::SameParameter(piece, fuzzy, Standard_True);
        BRepLib::UpdateTolerances(piece);
        bad = !BRepCheck_Analyzer(piece).IsValid();
      }
      out.invalid += bad;
      out.invalid_ids.push_back(bad);
      out.solids.push_back(piece);
    }
    out.ok = !out.solids.empty();
  } catch (const Standard_Failure&) {
    out.ok = false;
  }
  return out;
}

/// The sides of the logical cubes of `r`'s valid regions (slivers, below `sliver_volume`, left
/// out: they are dropped) that their neighbours' cubes do not have.
SideMismatch cube_mismatch(const SplitResult& r, const DecomposeParams& params, double diagonal, double sliver_volume) {
  std::vector<CubeTopology> cubes(r.solids.size());
  for (size_t i = 0; i < r.solids.size(); ++i)
    if (!r.invalid_ids[i] && std::abs(r.volumes[i]) >= sliver_volume)
      cubes[i] = cube_topology(r.solids[i], params.smooth_angle_deg * std::numbers::pi / 180,
                               params.sliver_width * diagonal, r.origin);
  return mismatched_sides(r.solids, cubes);
}

/// Splits with each fuzzy value of `params` in turn until one is accepted; the best result
/// and its volume error (the fuzzy value used in `fuzzy_used`).
std::pair<SplitResult, double> split_until_accepted(const TopoDS_Shape& shape,
                                                    const std::vector<std::pair<TopoDS_Face, int>>& tools,
                                                    double solid_volume, double diagonal, const DecomposeParams& params,
                                                    const Context& ctx, double& fuzzy_used) {
  SplitResult best;
  double best_err = 1e300;
  for (double rel : params.fuzzy) {
    ctx.report("decompose", 0);
    const double fuzzy = rel * diagonal;
    const auto t0 = std::chrono::steady_clock::now();
    SplitResult r;
    if (tools.empty()) {
      r.solids = {TopoDS::Solid(shape)};
      r.invalid_ids = {0};
      r.centroids.emplace_back();
      r.volumes = {volume_of(shape, kDeflection * diagonal, &r.centroids.back())};
      r.volume = r.volumes.back();
      r.ok = true;
    } else {
      r = split(shape, tools, fuzzy, kDeflection * diagonal);
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!r.ok) {
      ctx.info("decompose: the splitter failed with fuzzy value " + std::to_string(rel) + " of the diagonal");
      continue;
    }
    const double err = std::abs(r.volume - solid_volume) / solid_volume;
    r.mismatch = cube_mismatch(r, params, diagonal, params.sliver_volume * solid_volume);
    if (!tools.empty())
      ctx.info("decompose: fuzzy " + std::to_string(rel) + " of the diagonal: " + std::to_string(r.solids.size()) +
               " regions, " + std::to_string(r.invalid) + " invalid, " + std::to_string(r.internal) +
               " cut faces inside regions, " + std::to_string(r.mismatch.count) +
               " cube sides without their match, volume error " + std::to_string(err) + ", " +
               std::to_string(secs) + " s");
    // Best: fewest invalid regions, then fewest cut faces left inside a region (a cut the
    // splitter did not make, e.g. at too tight a fuzzy value for faces that nearly meet), then
    // fewest cube sides without their match (two cuts nearly meeting, kept apart at too tight a
    // fuzzy value), then the volume.
    const auto rank = [](const SplitResult& x, double e) {
      return std::make_tuple(x.invalid, x.internal, x.mismatch.count, e);
    };
    if (!best.ok || rank(r, err) < rank(best, best_err)) {
      best = std::move(r);
      best_err = err;
      fuzzy_used = fuzzy;
    }
    if (best.invalid == 0 && best.internal == 0 && best.mismatch.count == 0 && best_err < params.volume_tolerance)
      break;
  }
  return {std::move(best), best_err};
}

Decomposition decompose_occ(const geometry::Solid& solid, const geometry::BoundaryModel& boundary,
                            const geometry::FaceSet& cuts, const DecomposeParams& params, const Context& ctx) {
  const TopoDS_Shape& shape = solid.impl().shape;
  Decomposition out;
  // Each tool face with the key of what it cuts along: its partition surface, or a plane.
  std::vector<std::pair<TopoDS_Face, int>> tools;
  int max_id = -1;
  for (size_t i = 0; i < cuts.size(); ++i) {
    tools.emplace_back(cuts.impl().faces[i], cuts.impl().ids[i]);
    max_id = std::max(max_id, cuts.impl().ids[i]);
  }
  const int last_surface = max_id;  // keys above: planes added here
  out.tool_faces = static_cast<int>(cuts.size());
  if (params.cut_concave) {
    const auto planes = concave_planes(shape, boundary);
    for (const auto& f : planes) tools.emplace_back(f, ++max_id);
    out.cut_planes = static_cast<int>(planes.size());
  }
  const double solid_volume = volume_of(shape, kDeflection * boundary.diagonal);
  if (!(solid_volume > 0)) throw StageError("decompose", "the solid has no volume");

  auto [best, best_err] = split_until_accepted(shape, tools, solid_volume, boundary.diagonal, params, ctx, out.fuzzy);
  // Regions around a through hole that no partition surface cuts: an O-grid, by half-planes
  // from the hole's axis to the corners of the faces the hole goes through.
  if (params.cut_holes && best.ok) {
    const auto cuts_o = hole_cuts(best.solids, best.origin, params.corner_angle_deg * std::numbers::pi / 180);
    if (!cuts_o.empty()) {
      for (const auto& f : cuts_o) tools.emplace_back(f, ++max_id);
      out.hole_cuts = static_cast<int>(cuts_o.size());
      ctx.info("decompose: " + std::to_string(cuts_o.size()) + " O-grid cuts around through holes");
      std::tie(best, best_err) =
          split_until_accepted(shape, tools, solid_volume, boundary.diagonal, params, ctx, out.fuzzy);
    }
  }
  if (!best.ok) throw StageError("decompose", "the splitter failed at every fuzzy value tried");
  // Slivers (two cuts that nearly coincide) hold no hex: drop them; their neighbours' faces
  // towards them are parts of larger logical faces.
  const double sliver = params.sliver_volume * solid_volume;
  std::vector<TopoDS_Solid> kept;
  std::vector<double> kept_volumes;
  std::vector<Vec3> kept_centroids;
  std::string which;  // the invalid regions, by their ids after the slivers are dropped
  std::vector<int> kept_id(best.solids.size(), -1);
  for (size_t i = 0; i < best.solids.size(); ++i) {
    if (std::abs(best.volumes[i]) < sliver) {
      ++out.slivers;
      continue;
    }
    kept_id[i] = static_cast<int>(kept.size());
    if (best.invalid_ids[i]) which += (which.empty() ? "region " : ", ") + std::to_string(kept.size());
    kept.push_back(best.solids[i]);
    kept_volumes.push_back(best.volumes[i]);
    kept_centroids.push_back(best.centroids[i]);
  }
  best.solids = std::move(kept);
  if (best.invalid > 0 || best_err > params.volume_tolerance)
    out.problem = "no fuzzy value gave a usable split; the best left " + std::to_string(best.invalid) +
                  " invalid regions" + (which.empty() ? "" : " (" + which + ")") + " and missed " +
                  std::to_string(100 * best_err) +
                  " % of the solid's volume (partition faces that overlap or leave gaps)" +
                  (best.internal > 0 ? "; " + std::to_string(best.internal) +
                                           " cut faces end inside a region (the partition surfaces do not close it)" +
                                           surface_list(best.internal_keys, last_surface)
                                     : std::string());
  if (out.problem.empty() && best.mismatch.count > 0)
    out.problem = "regions " + std::to_string(kept_id[best.mismatch.block]) + " and " +
                  std::to_string(kept_id[best.mismatch.neighbour]) + " meet at a side with different corners (" +
                  std::to_string(best.mismatch.count) +
                  " cube sides without their match: a T-junction, or two cuts that nearly meet)";
  out.internal_faces = best.internal;
  for (int key : best.internal_keys)
    if (key <= last_surface) out.internal_surfaces.push_back(key);
  out.invalid_blocks = best.invalid;
  out.smooth_angle = params.smooth_angle_deg * std::numbers::pi / 180;
  out.sliver_width = params.sliver_width * boundary.diagonal;
  out.volume_error = best_err;

  // Every region was triangulated at kDeflection for its volume (volume_of, in the split).
  auto impl = std::make_shared<BlockShapesImpl>();
  const double corner = params.corner_angle_deg * std::numbers::pi / 180;
  for (size_t i = 0; i < best.solids.size(); ++i)
    out.blocks.push_back(make_block(static_cast<int>(i), best.solids[i], kept_volumes[i], kept_centroids[i], out,
                                    corner, best.origin));
  double kept_volume = 0;
  for (const auto& b : out.blocks) kept_volume += b.volume;
  out.volume_error = std::abs(kept_volume - solid_volume) / solid_volume;
  if (!out.problem.empty())
    for (const auto& b : out.blocks)
      ctx.info("decompose: region " + std::to_string(b.id.value) + " volume " + std::to_string(b.volume) + " of " +
               std::to_string(solid_volume));
  impl->solids = std::move(best.solids);
  impl->origin = std::move(best.origin);
  out.shapes = BlockShapes(std::move(impl));
  return out;
}

}  // namespace

Decomposition decompose_solid(const geometry::Solid& solid, const geometry::BoundaryModel& boundary,
                              const geometry::FaceSet& cuts, const DecomposeParams& params, const Context& ctx) {
  try {
    return decompose_occ(solid, boundary, cuts, params, ctx);
  } catch (const Standard_Failure& e) {
    const char* what = e.GetMessageString();
    throw StageError("decompose", std::string("OpenCASCADE failed: ") +
                                      (what && *what ? what : e.DynamicType()->Name()));
  }
}

Decomposition make_decomposition(const std::vector<TopoDS_Solid>& regions, double diagonal, double solid_volume,
                                 const DecomposeParams& params) {
  Decomposition out;
  out.smooth_angle = params.smooth_angle_deg * std::numbers::pi / 180;
  out.sliver_width = params.sliver_width * diagonal;
  const double corner = params.corner_angle_deg * std::numbers::pi / 180;
  auto impl = std::make_shared<BlockShapesImpl>();
  double total = 0;
  for (size_t i = 0; i < regions.size(); ++i) {
    Vec3 centroid;
    const double volume = volume_of(regions[i], kDeflection * diagonal, &centroid);
    total += volume;
    out.blocks.push_back(make_block(static_cast<int>(i), regions[i], volume, centroid, out, corner, impl->origin));
  }
  out.volume_error = std::abs(total - solid_volume) / solid_volume;
  impl->solids = regions;
  out.shapes = BlockShapes(std::move(impl));
  return out;
}

}  // namespace mhx::decompose
