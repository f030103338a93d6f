// Staggered-grid indexing (thesis fig. 2.3): p, eps, rho at cell centres, u_d on the faces
// normal to d. Cell c = i + nx (j + ny k); a face normal to d has index i_d in [0, n_d] along d
// (face i_d sits between cells i_d - 1 and i_d) and the cell indices along the other two axes.
#pragma once
#include <array>

#include "sim/gas/gas_model.h"

namespace vibrobed::sim {

struct GasGrid {
  std::array<int, 3> n;   // cells per axis
  std::array<double, 3> h;  // cell size [m]

  explicit GasGrid(const GasModel& gas) : n(gas.cells), h(gas.cellSize) {}
  int nCells() const { return n[0] * n[1] * n[2]; }
  int cell(int i, int j, int k) const { return i + n[0] * (j + n[1] * k); }
  // extents of the face array normal to d
  std::array<int, 3> faceExtent(int d) const {
    std::array<int, 3> e = n;
    e[d] += 1;
    return e;
  }
  int nFaces(int d) const {
    const auto e = faceExtent(d);
    return e[0] * e[1] * e[2];
  }
  int face(int d, int i, int j, int k) const {
    const auto e = faceExtent(d);
    return i + e[0] * (j + e[1] * k);
  }
  int face(int d, const std::array<int, 3>& ijk) const { return face(d, ijk[0], ijk[1], ijk[2]); }
  int cell(const std::array<int, 3>& ijk) const { return cell(ijk[0], ijk[1], ijk[2]); }
  double volume() const { return h[0] * h[1] * h[2]; }
  double area(int d) const { return volume() / h[d]; }
};

// What a face normal to d is: solved by the momentum equation, or a fixed normal velocity.
enum class FaceKind { Interior, Wall, Inflow, Pressure };

// The kind of face (d, i_d) from the boundary flags; y faces of a 2-D gas are walls.
inline FaceKind faceKind(const GasModel& gas, int d, int id) {
  if (d == 1 && gas.twoDimensional()) return FaceKind::Wall;
  if (id > 0 && id < gas.cells[d]) return FaceKind::Interior;
  switch (gas.boundary[2 * d + (id == 0 ? 0 : 1)].type) {
    case GasBoundary::Inflow: return FaceKind::Inflow;
    case GasBoundary::Pressure: return FaceKind::Pressure;
    default: return FaceKind::Wall;
  }
}
inline bool faceSolved(FaceKind k) { return k == FaceKind::Interior || k == FaceKind::Pressure; }

}  // namespace vibrobed::sim
