// VTK XML unstructured-grid (.vtu) writer: plain ASCII, opens in ParaView (and anything VTK).
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/normalisation.h"

namespace mhx::io {

/// VTK cell type codes used here.
enum class VtkCell : std::uint8_t { Vertex = 1, Line = 3, PolyLine = 4, Triangle = 5, Quad = 9, Hexahedron = 12 };

/// \brief A named data array: `components` values per point (or per cell), flattened.
struct DataArray {
  std::string name;
  int components = 1;
  std::vector<double> values;
  bool integer = false;  ///< written as Int32 when true
  bool length = false;   ///< the values are lengths (mapped to model units when written)
};

/// \brief An unstructured grid: points, cells (node lists with a type), point and cell data.
struct Grid {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<std::int64_t>> cells;
  std::vector<VtkCell> types;
  std::vector<DataArray> point_data;
  std::vector<DataArray> cell_data;

  void add_cell(VtkCell type, std::vector<std::int64_t> nodes) {
    types.push_back(type);
    cells.push_back(std::move(nodes));
  }
};

/// \brief Writes `grid` to `path` as VTK XML, its points and length arrays mapped to model units
/// by `to_model`. Throws std::runtime_error on I/O failure or inconsistent array sizes.
void write_vtu(const std::filesystem::path& path, const Grid& grid, const geometry::Normalisation& to_model = {});

}  // namespace mhx::io
