// Reading a STEP file so that a damaged one is one InputError line, not a crash or a hang.
//
// OpenCASCADE loads an entity with a syntax error, an unresolved or a wrongly typed reference
// with that field null or bound to the wrong entity, and everything that walks the entities
// afterwards (the session's own checks when the model is set, the STEP-to-shape translators)
// dereferences such fields unchecked and recurses through references without bounds: a null
// field is a SIGSEGV, a reference cycle or an assembly that contains itself is a stack
// overflow. So the file is parsed into a bare model, checked here, and only then handed to the
// session and the transfer.
#include "geometry/step_read.h"

#include <IFSelect_WorkLibrary.hxx>
#include <Interface_Check.hxx>
#include <Interface_EntityIterator.hxx>
#include <Interface_Graph.hxx>
#include <Interface_InterfaceModel.hxx>
#include <Interface_Protocol.hxx>
#include <STEPControl_Reader.hxx>
#include <StepBasic_ProductDefinition.hxx>
#include <StepBasic_ProductDefinitionOrReference.hxx>
#include <StepRepr_CharacterizedDefinition.hxx>
#include <StepRepr_ProductDefinitionShape.hxx>
#include <StepRepr_ProductDefinitionUsage.hxx>
#include <StepRepr_PropertyDefinition.hxx>
#include <StepRepr_RepresentationRelationship.hxx>
#include <StepRepr_RepresentedDefinition.hxx>
#include <StepRepr_ShapeRepresentationRelationship.hxx>
#include <StepShape_ContextDependentShapeRepresentation.hxx>
#include <StepShape_ShapeDefinitionRepresentation.hxx>
#include <StepShape_ShapeRepresentation.hxx>
#include <TCollection_HAsciiString.hxx>
#include <XSControl_WorkSession.hxx>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"

namespace mhx::geometry {

namespace {

/// Directed graph on the model's entity numbers 1..n (index 0 unused).
using Adjacency = std::vector<std::vector<int>>;

/// `text` on one line: an error message is one line however the library worded it.
std::string one_line(std::string text) {
  std::replace_if(text.begin(), text.end(), [](char c) { return c == '\n' || c == '\r' || c == '\t'; }, ' ');
  return text;
}

std::string label(const Handle(Interface_InterfaceModel)& model, int i) {
  return model->StringLabel(model->Value(i))->ToCString();
}

/// An entity on a directed cycle of `next`, or 0. Iterative, so that a long chain of
/// references cannot overflow the stack here either.
int on_cycle(const Adjacency& next) {
  enum : char { kNew, kOpen, kDone };
  std::vector<char> state(next.size(), kNew);
  std::vector<std::pair<int, size_t>> path;  // entity, index of its next successor
  for (size_t root = 1; root < next.size(); ++root) {
    if (state[root] != kNew) continue;
    state[root] = kOpen;
    path.push_back({static_cast<int>(root), 0});
    while (!path.empty()) {
      const int i = path.back().first;
      size_t& k = path.back().second;  // valid until the next push_back
      if (k == next[i].size()) {
        state[i] = kDone;
        path.pop_back();
        continue;
      }
      const int j = next[i][k++];
      if (state[j] == kOpen) return j;
      if (state[j] == kNew) {
        state[j] = kOpen;
        path.push_back({j, 0});
      }
    }
  }
  return 0;
}

/// The file's own errors (syntax, unresolved references): an unresolved reference is not
/// always recorded on the entity that holds it, so any of them rejects the file.
void check_file_errors(const Handle(Interface_InterfaceModel)& model) {
  const Handle(Interface_Check)& global = model->GlobalCheck(true);
  if (global.IsNull() || !global->HasFailed()) return;
  std::string first = global->CFail(1);
  const std::string parsing = "Undefined Parsing: ";
  if (first.rfind(parsing, 0) == 0) first = first.substr(parsing.size());
  std::string why = "damaged STEP file: " + first;
  if (global->NbFails() > 1) why += " (and " + std::to_string(global->NbFails() - 1) + " more)";
  throw InputError(one_line(why));
}

/// Rejects a damaged entity among those the shape transfer reads: what the shape
/// representations and the relations between them reach (items, the geometry and topology
/// below them, pcurves, context, units). Damaged product data outside them is tolerated, as
/// the transfer does without it.
void check_shape_entities(const Handle(Interface_InterfaceModel)& model, const Adjacency& shareds) {
  const int n = model->NbEntities();
  std::vector<char> seen(n + 1, 0);
  std::vector<int> stack;
  for (int i = 1; i <= n; ++i) {
    const Handle(Standard_Transient)& e = model->Value(i);
    if (e->IsKind(STANDARD_TYPE(StepShape_ShapeRepresentation)) ||
        e->IsKind(STANDARD_TYPE(StepRepr_RepresentationRelationship))) {
      seen[i] = 1;
      stack.push_back(i);
    }
  }
  int damaged = 0, first = 0;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    const Handle(Interface_Check)& check = model->Check(i, true);
    if (!check.IsNull() && check->HasFailed()) {
      ++damaged;
      if (first == 0 || i < first) first = i;
    }
    for (int j : shareds[i])
      if (!seen[j]) {
        seen[j] = 1;
        stack.push_back(j);
      }
  }
  if (damaged == 0) return;
  std::string why = "damaged STEP file: entity " + label(model, first) + ": " + model->Check(first, true)->CFail(1);
  if (damaged > 1) why += " (and " + std::to_string(damaged - 1) + " more)";
  throw InputError(one_line(why));
}

/// The product that `e` defines the shape of (a product definition shape's product), or 0.
int product_of_shape(const Handle(Interface_InterfaceModel)& model, const Handle(StepRepr_PropertyDefinition)& e) {
  const auto shape = Handle(StepRepr_ProductDefinitionShape)::DownCast(e);
  return shape.IsNull() ? 0 : model->Number(shape->Definition().ProductDefinition());
}

/// Rejects an assembly that contains itself, the transfer following each usage from the
/// assembly to its component without end: a cycle of usages, or a usage whose placement
/// relates representations that do not belong one to the assembly and one to the component
/// (the transfer takes the component from the representation, so it may be the assembly).
void check_assembly(const Handle(Interface_InterfaceModel)& model) {
  const int n = model->NbEntities();
  Adjacency uses(n + 1), products_of_rep(n + 1);
  for (int i = 1; i <= n; ++i) {
    const Handle(Standard_Transient)& e = model->Value(i);
    if (const auto usage = Handle(StepRepr_ProductDefinitionUsage)::DownCast(e); !usage.IsNull()) {
      const int from = model->Number(usage->RelatingProductDefinitionAP242().Value());
      const int to = model->Number(usage->RelatedProductDefinitionAP242().Value());
      if (from > 0 && to > 0) uses[from].push_back(to);
    } else if (const auto sdr = Handle(StepShape_ShapeDefinitionRepresentation)::DownCast(e); !sdr.IsNull()) {
      const int rep = model->Number(sdr->UsedRepresentation());
      const int product = product_of_shape(model, sdr->Definition().PropertyDefinition());
      if (rep > 0 && product > 0) products_of_rep[rep].push_back(product);
    }
  }
  if (const int i = on_cycle(uses))
    throw InputError("damaged STEP file: product " + label(model, i) + " is an assembly that contains itself");
  for (int i = 1; i <= n; ++i) {
    const auto placed = Handle(StepShape_ContextDependentShapeRepresentation)::DownCast(model->Value(i));
    if (placed.IsNull() || placed->RepresentationRelation().IsNull() || placed->RepresentedProductRelation().IsNull())
      continue;
    const auto usage = Handle(StepRepr_ProductDefinitionUsage)::DownCast(
        placed->RepresentedProductRelation()->Definition().ProductDefinitionRelationship());
    if (usage.IsNull()) continue;
    const int assembly = model->Number(usage->RelatingProductDefinitionAP242().Value());
    const int component = model->Number(usage->RelatedProductDefinitionAP242().Value());
    const auto& p1 = products_of_rep[model->Number(placed->RepresentationRelation()->Rep1())];
    const auto& p2 = products_of_rep[model->Number(placed->RepresentationRelation()->Rep2())];
    if (p1.empty() || p2.empty()) continue;  // the transfer then does not go through products
    auto has = [](const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); };
    const bool forward = has(p1, component) && has(p2, assembly) && !has(p1, assembly);
    const bool reversed = has(p2, component) && has(p1, assembly) && !has(p2, assembly);
    if (!forward && !reversed)
      throw InputError("damaged STEP file: the placement " + label(model, i) + " of assembly usage " +
                       label(model, model->Number(usage)) + " relates shapes of other products");
  }
}

}  // namespace

void read_step(STEPControl_Reader& reader, const std::string& path) {
  const Handle(XSControl_WorkSession) session = reader.WS();
  const Handle(IFSelect_WorkLibrary)& library = session->WorkLibrary();
  const Handle(Interface_Protocol)& protocol = session->Protocol();
  if (library.IsNull() || protocol.IsNull()) throw std::logic_error("OpenCASCADE's STEP session has no reader");
  // What XSControl_Reader::ReadFile does, with the checks between the parse and SetModel.
  Handle(Interface_InterfaceModel) model;
  if (library->ReadFile(path.c_str(), model, protocol) != 0 || model.IsNull())
    throw InputError("not a readable STEP file");
  check_file_errors(model);
  const Interface_Graph graph(model, protocol);
  const int n = model->NbEntities();
  Adjacency shareds(n + 1);
  for (int i = 1; i <= n; ++i)
    for (Interface_EntityIterator it = graph.Shareds(model->Value(i)); it.More(); it.Next())
      if (const int j = model->Number(it.Value()); j > 0) shareds[i].push_back(j);
  if (const int i = on_cycle(shareds))
    throw InputError("damaged STEP file: entity " + label(model, i) + " refers back to itself");
  check_shape_entities(model, shareds);
  check_assembly(model);
  session->SetModel(model);
  session->SetLoadedFile(path.c_str());
  session->InitTransferReader(4);
}

}  // namespace mhx::geometry
