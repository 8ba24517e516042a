// Reading a solid from STEP / IGES / BREP files or from a built-in spec, with the checks that
// turn bad input into one clear error line (missing, empty, garbage, no solid, several, zero volume).
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_MakeSolid.hxx>
#include <BRepBuilderAPI_NurbsConvert.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepCheck_Shell.hxx>
#include <BRepGProp.hxx>
#include <BRepLib.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <IGESControl_Reader.hxx>
#include <Interface_Static.hxx>
#include <ShapeAnalysis_ShapeTolerance.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <STEPControl_Reader.hxx>
#include <ShapeFix_Shape.hxx>
#include <ShapeFix_Solid.hxx>
#include <Standard_Failure.hxx>
#include <Standard_Version.hxx>
#include <StepRepr_RepresentationItem.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <XSControl_TransferReader.hxx>
#include <XSControl_WorkSession.hxx>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <gp_Ax1.hxx>
#include <gp_Mat.hxx>
#include <gp_Trsf.hxx>

#include "core/error.h"
#include "geometry/canonical.h"
#include "geometry/occ_solid.h"
#include "geometry/step_read.h"

namespace mhx::geometry {

Solid::Solid() = default;
Solid::Solid(std::shared_ptr<const SolidImpl> impl) : impl_(std::move(impl)) {}

namespace {

/// Largest vertex or edge tolerance accepted, relative to the bounding-box diagonal: the shipped
/// models stay below 2e-5, and the medial stage resolves features down to about 1e-4.
constexpr double kMaxTolerance = 1e-3;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

/// Parses "builtin:NAME[:k=v,k=v]".
TopoDS_Shape load_builtin(const std::string& spec) {
  std::string rest = spec.substr(std::string("builtin:").size());
  std::string name = rest, args;
  if (auto colon = rest.find(':'); colon != std::string::npos) {
    name = rest.substr(0, colon);
    args = rest.substr(colon + 1);
  }
  std::map<std::string, double> values;
  size_t pos = 0;
  while (pos < args.size()) {
    size_t comma = args.find(',', pos);
    std::string item = args.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    pos = comma == std::string::npos ? args.size() : comma + 1;
    if (item.empty()) continue;
    auto eq = item.find('=');
    if (eq == std::string::npos) throw InputError("expected key=value in '" + item + "'");
    const std::string key = item.substr(0, eq), text = item.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v)) throw InputError("parameter '" + key + "' is not a number: '" + text + "'");
    values[key] = v;
  }
  return make_builtin(name, values);
}

/// A shape read from a file, with the names its faces carry there.
struct ReadShape {
  TopoDS_Shape shape;
  std::vector<std::pair<TopoDS_Shape, std::string>> face_names;
};

/// The names the STEP file gives the faces of `shape` (its ADVANCED_FACE entities' names),
/// leaving out empty ones and the placeholder "NONE" some exporters write.
std::vector<std::pair<TopoDS_Shape, std::string>> step_face_names(const STEPControl_Reader& reader,
                                                                  const TopoDS_Shape& shape) {
  std::vector<std::pair<TopoDS_Shape, std::string>> out;
  const Handle(XSControl_TransferReader) transfer = reader.WS()->TransferReader();
  if (transfer.IsNull()) return out;
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) {
    const auto item = Handle(StepRepr_RepresentationItem)::DownCast(transfer->EntityFromShapeResult(ex.Current(), 1));
    if (item.IsNull() || item->Name().IsNull()) continue;
    const std::string name = item->Name()->ToCString();
    if (!name.empty() && name != "NONE") out.emplace_back(ex.Current(), name);
  }
  return out;
}

ReadShape read_file(const std::string& path) {
  namespace fs = std::filesystem;
  // OpenCASCADE's readers print their own diagnostics; medialhex reports one line instead.
  Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError("file not found");
  if (fs::is_directory(path, ec)) throw InputError("is a directory, not a CAD file");
  if (fs::file_size(path, ec) == 0) throw InputError("file is empty");
  {
    std::ifstream probe(path);
    if (!probe) throw InputError("cannot open file for reading");
  }
  const std::string ext = lower(fs::path(path).extension().string());
  ReadShape out;
  TopoDS_Shape& shape = out.shape;
  if (ext == ".step" || ext == ".stp") {
    STEPControl_Reader reader;
    read_step(reader, path);
    if (reader.TransferRoots() == 0) throw InputError("STEP file holds no transferable shape");
    shape = reader.OneShape();
    out.face_names = step_face_names(reader, shape);
  } else if (ext == ".iges" || ext == ".igs") {
    IGESControl_Reader reader;
    if (reader.ReadFile(path.c_str()) != IFSelect_RetDone) throw InputError("not a readable IGES file");
    if (reader.TransferRoots() == 0) throw InputError("IGES file holds no transferable shape");
    shape = reader.OneShape();
  } else if (ext == ".brep" || ext == ".brp") {
    BRep_Builder builder;
    if (!BRepTools::Read(shape, path.c_str(), builder)) throw InputError("not a readable BREP file");
  } else {
    throw InputError("unknown file type '" + ext + "' (expected .step, .stp, .iges, .igs or .brep)");
  }
  if (shape.IsNull()) throw InputError("file holds no shape");
  return out;
}

/// Picks the one solid of `shape`, closing a lone closed shell into a solid.
TopoDS_Solid the_solid(const TopoDS_Shape& shape) {
  std::vector<TopoDS_Solid> solids;
  for (TopExp_Explorer ex(shape, TopAbs_SOLID); ex.More(); ex.Next()) solids.push_back(TopoDS::Solid(ex.Current()));
  if (solids.size() > 1)
    throw InputError("holds " + std::to_string(solids.size()) + " solids; medialhex takes exactly one");
  if (solids.size() == 1) return solids[0];
  std::vector<TopoDS_Shell> shells;
  for (TopExp_Explorer ex(shape, TopAbs_SHELL); ex.More(); ex.Next()) shells.push_back(TopoDS::Shell(ex.Current()));
  int faces = 0;
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) ++faces;
  if (shells.size() == 1) {
    BRepCheck_Shell check(shells[0]);
    if (check.Closed() == BRepCheck_NoError) {
      BRepBuilderAPI_MakeSolid make(shells[0]);
      if (make.IsDone()) return make.Solid();
    }
    throw InputError("holds no solid, only an open shell of " + std::to_string(faces) + " faces");
  }
  if (faces > 0) throw InputError("holds no solid, only " + std::to_string(faces) + " loose faces");
  throw InputError("holds no solid");
}

}  // namespace

Solid load_solid(const std::string& spec, const Context& ctx) {
  const bool builtin = spec.rfind("builtin:", 0) == 0;
  try {
    ReadShape read = builtin ? ReadShape{load_builtin(spec), {}} : read_file(spec);
    TopoDS_Solid solid = the_solid(read.shape);
    BRepCheck_Analyzer check(solid);
    if (!check.IsValid()) {
      ShapeFix_Solid fix(solid);
      fix.Perform();
      TopExp_Explorer ex(fix.Solid(), TopAbs_SOLID);
      if (!ex.More()) throw InputError("solid is invalid and could not be repaired");
      solid = TopoDS::Solid(ex.Current());
      if (!BRepCheck_Analyzer(solid).IsValid()) throw InputError("solid is invalid (BRepCheck) and could not be repaired");
      ctx.info("repaired an invalid solid with ShapeFix");
    }
    Bnd_Box box;
    BRepBndLib::Add(solid, box);
    if (box.IsVoid()) throw InputError("solid has no extent");
    double x0, y0, z0, x1, y1, z1;
    box.Get(x0, y0, z0, x1, y1, z1);
    const double diag = std::sqrt((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0) + (z1 - z0) * (z1 - z0));
    if (!(diag > 1e-4)) throw InputError("solid is too small (bounding-box diagonal " + std::to_string(diag) + "; check the units)");
    if (diag > 1e8) throw InputError("solid is too large (bounding-box diagonal " + std::to_string(diag) + "; check the units)");
    // OpenCASCADE bridges a gap it cannot close (a vertex off its edges, an edge off its faces)
    // by growing that vertex's or edge's tolerance: the solid checks valid, but its faces do not
    // meet, and the later stages, which work to a small fraction of the diagonal, fail on it.
    const double tolerance = ShapeAnalysis_ShapeTolerance().Tolerance(solid, 1);
    if (!(tolerance <= kMaxTolerance * diag)) {
      char why[160];
      std::snprintf(why, sizeof why, "faces do not meet: a vertex or edge tolerance of %.3g is %.2g of the "
                    "bounding-box diagonal (at most %g)", tolerance, tolerance / diag, kMaxTolerance);
      throw InputError(why);
    }
    GProp_GProps props;
    BRepGProp::VolumeProperties(solid, props);
    double volume = props.Mass();
    if (volume < 0) {
      solid.Reverse();
      volume = -volume;
    }
    if (!(volume > 1e-9 * diag * diag * diag)) throw InputError("solid has zero volume");
    auto impl = std::make_shared<SolidImpl>();
    impl->shape = solid;
    impl->face_names = std::move(read.face_names);
    Solid out(impl);
    out.name = spec;
    return out;
  } catch (const InputError& e) {
    throw InputError(spec + ": " + e.what());
  } catch (const Standard_Failure& e) {
    std::string why = e.GetMessageString() ? e.GetMessageString() : "";
    if (why.empty()) why = e.DynamicType()->Name();
    throw InputError(spec + (builtin ? ": OpenCASCADE could not build it (dimensions too small or inconsistent?): "
                                     : ": OpenCASCADE failed to read it: ") + why);
  }
}

Solid transformed(const Solid& solid, const Transform& t) {
  gp_Trsf scaling, rotation, translation;
  if (t.scale != 1) scaling.SetScale(gp_Pnt(0, 0, 0), t.scale);
  if (t.angle != 0) rotation.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(t.axis.x(), t.axis.y(), t.axis.z())), t.angle);
  translation.SetTranslation(gp_Vec(t.shift.x(), t.shift.y(), t.shift.z()));
  // Copy the geometry, so that the result carries no location that the later stages would
  // have to apply.
  TopoDS_Shape shape = BRepBuilderAPI_Transform(solid.impl().shape, translation * rotation * scaling, true).Shape();
  if (t.bsplines) shape = BRepBuilderAPI_NurbsConvert(shape, true).Shape();
  auto impl = std::make_shared<SolidImpl>();
  impl->shape = shape;
  Solid out(impl);
  out.name = solid.name;
  return out;
}

namespace {

struct Moments {
  Vec3 centre;
  double diagonal;
};

/// Centre of mass and equivalent diagonal: for a box a × b × c the mean squared distance of its
/// volume from the centre is (a² + b² + c²) / 12, so the diagonal is √(12 · that mean); the
/// inertia matrix's trace is twice the volume's integral of that squared distance.
Moments moments_of(const TopoDS_Shape& shape) {
  // The adaptive integration (relative error 1e-7): the fixed-order one is off by up to 1 %
  // on B-spline faces, and the scale must not depend on how the faces are stored.
  GProp_GProps props;
  BRepGProp::VolumeProperties(shape, props, 1e-7);
  const gp_Pnt c = props.CentreOfMass();
  const gp_Mat inertia = props.MatrixOfInertia();
  const double trace = inertia(1, 1) + inertia(2, 2) + inertia(3, 3);
  return {Vec3(c.X(), c.Y(), c.Z()), std::sqrt(6 * trace / std::abs(props.Mass()))};
}

}  // namespace

TopoDS_Shape in_model_units(const TopoDS_Shape& shape, const Normalisation& n) {
  if (n.identity()) return shape;
  gp_Trsf scaling, shift;
  scaling.SetScale(gp_Pnt(0, 0, 0), 1 / n.scale);
  shift.SetTranslation(gp_Vec(n.centre.x(), n.centre.y(), n.centre.z()));
  return BRepBuilderAPI_Transform(shape, shift * scaling, true).Shape();
}

double equivalent_diagonal(const Solid& solid) { return moments_of(solid.impl().shape).diagonal; }

Solid normalised(const Solid& solid) {
  const Moments m = moments_of(solid.impl().shape);
  // Exact in floating point, so that the copy keeps the model's digits: a power-of-two scale,
  // and a shift by the centre rounded to a multiple of the power of two above the diagonal.
  // Only out of the range where the libraries' fixed tolerances suit the part: the pipeline's
  // choices on a part in range hang on those tolerances' ratio to it, and stay as they are.
  const bool small = m.diagonal < kWorkingRange[0], large = m.diagonal > kWorkingRange[1];
  const double scale = small || large ? std::exp2(std::round(std::log2(kNormalisedDiagonal / m.diagonal))) : 1;
  const double cell = std::exp2(std::ceil(std::log2(m.diagonal)));
  const bool far = m.centre.norm() > kFarFromOrigin * m.diagonal;
  const Vec3 centre = far ? Vec3((m.centre / cell).array().round().matrix() * cell) : Vec3::Zero();
  gp_Trsf shift, scaling;
  shift.SetTranslation(gp_Vec(-centre.x(), -centre.y(), -centre.z()));
  scaling.SetScale(gp_Pnt(0, 0, 0), scale);
  BRepBuilderAPI_Transform transform(solid.impl().shape, scaling * shift, true);
  TopoDS_Shape moved = transform.Shape();
  // A triangulation the file carried (BREP files do) or an earlier stage left would be kept by
  // the boundary model's mesher where it is fine enough: drop it, so that the samples follow
  // from the geometry alone.
  BRepTools::Clean(moved);
  Recognised recognised;
  auto impl = std::make_shared<SolidImpl>();
  impl->shape = recognise_canonical_faces(moved, kCanonicalTolerance * m.diagonal * scale, recognised);
  // The rebuilt solid has the same faces in the same order: names follow by index.
  TopTools_IndexedMapOfShape moved_faces, faces;
  TopExp::MapShapes(moved, TopAbs_FACE, moved_faces);
  TopExp::MapShapes(impl->shape, TopAbs_FACE, faces);
  for (const auto& [face, name] : solid.impl().face_names)
    if (const int i = moved_faces.FindIndex(transform.ModifiedShape(face)); i > 0 && i <= faces.Extent())
      impl->face_names.emplace_back(faces(i), name);
  Solid out(impl);
  out.name = solid.name;
  out.recognised = recognised;
  // Composed with the solid's own: model = c0 + (centre + stored / s) / s0.
  const Normalisation& before = solid.normalisation;
  out.normalisation.centre = before.to_model(centre);
  out.normalisation.scale = before.scale * scale;
  return out;
}

std::string occ_version() { return OCC_VERSION_COMPLETE; }

std::string library_failure_message(std::exception_ptr failure) {
  try {
    std::rethrow_exception(failure);
  } catch (const Standard_Failure& e) {
    const char* what = e.GetMessageString();
    return std::string("OpenCASCADE failed: ") + (what && *what ? what : e.DynamicType()->Name());
  } catch (const std::bad_alloc&) {
    return "out of memory";
  } catch (const std::exception& e) {
    return e.what();
  } catch (const std::string& e) {
    return e;
  } catch (const char* e) {
    return e ? e : "a library failed";
  } catch (...) {
    return "a library failed with an exception of unknown kind";
  }
}

void write_brep(const Solid& solid, const std::filesystem::path& path) {
  if (!BRepTools::Write(solid.impl().shape, path.string().c_str())) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace mhx::geometry
