// Internal: reading a STEP file into a reader, rejecting damaged files before OpenCASCADE
// walks them. Includes OpenCASCADE; only geometry's .cpp files include this.
#pragma once
#include <string>

class STEPControl_Reader;

namespace mhx::geometry {

/// Parses `path` into `reader`'s session, ready for TransferRoots. Throws InputError (one line)
/// if the file is not STEP, has syntax errors or unresolved references, a damaged entity under
/// a shape representation, a reference cycle, or an assembly that contains itself.
void read_step(STEPControl_Reader& reader, const std::string& path);

}  // namespace mhx::geometry
