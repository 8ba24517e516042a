// VTK XML unstructured-grid writer (ASCII).
#include "io/vtu.h"

#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace mhx::io {

namespace {

void write_array(std::ostream& os, const DataArray& a, size_t count, const char* where, double unit) {
  if (a.values.size() != count * static_cast<size_t>(a.components))
    throw std::runtime_error(std::string("vtu: ") + where + " array '" + a.name + "' has " +
                             std::to_string(a.values.size()) + " values, expected " +
                             std::to_string(count * a.components));
  os << "        <DataArray type=\"" << (a.integer ? "Int32" : "Float64") << "\" Name=\"" << a.name
     << "\" NumberOfComponents=\"" << a.components << "\" format=\"ascii\">\n";
  for (size_t i = 0; i < a.values.size(); ++i) {
    if (a.integer) os << static_cast<long long>(a.values[i]);
    else os << (a.length ? a.values[i] * unit : a.values[i]);
    os << ((i + 1) % 9 == 0 ? '\n' : ' ');
  }
  os << "\n        </DataArray>\n";
}

}  // namespace

void write_vtu(const std::filesystem::path& path, const Grid& g, const geometry::Normalisation& to_model) {
  const double unit = to_model.to_model(1.0, 1);
  if (g.cells.size() != g.types.size()) throw std::runtime_error("vtu: cells and types differ in size");
  std::ofstream os(path);
  if (!os) throw std::runtime_error("cannot write " + path.string());
  os << std::setprecision(12);
  os << "<?xml version=\"1.0\"?>\n"
     << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
     << "  <UnstructuredGrid>\n"
     << "    <Piece NumberOfPoints=\"" << g.points.size() << "\" NumberOfCells=\"" << g.cells.size() << "\">\n";
  os << "      <PointData>\n";
  for (const auto& a : g.point_data) write_array(os, a, g.points.size(), "point", unit);
  os << "      </PointData>\n      <CellData>\n";
  for (const auto& a : g.cell_data) write_array(os, a, g.cells.size(), "cell", unit);
  os << "      </CellData>\n      <Points>\n"
     << "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& stored : g.points) {
    const Eigen::Vector3d p = to_model.to_model(stored);
    os << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  }
  os << "        </DataArray>\n      </Points>\n      <Cells>\n"
     << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& c : g.cells) {
    for (auto n : c) {
      if (n < 0 || static_cast<size_t>(n) >= g.points.size()) throw std::runtime_error("vtu: cell node out of range");
      os << n << ' ';
    }
    os << '\n';
  }
  os << "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  std::int64_t off = 0;
  for (const auto& c : g.cells) os << (off += static_cast<std::int64_t>(c.size())) << '\n';
  os << "        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (auto t : g.types) os << static_cast<int>(t) << '\n';
  os << "        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  if (!os) throw std::runtime_error("error while writing " + path.string());
}

}  // namespace mhx::io
