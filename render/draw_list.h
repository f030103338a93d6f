// buildDrawList: Model + State (+ gas grid) -> float instance arrays in the lab frame, the only
// input of Renderer::draw. No GL here, so it is tested on its own (STYLE.md §7).
#pragma once
#include <array>
#include <vector>

#include "render/colormap.h"
#include "sim/model.h"
#include "sim/state.h"

namespace vibrobed::render {

// Tracers: PIV camera shading (thesis ch. 3): light glass with a fraction of dark beads per species.
enum class ColorMode { Species, Speed, VerticalVelocity, Height, Tracers };
enum class FieldQuantity { None, VoidFraction, Pressure, GasSpeed };

// A read-only view of gas fields on a regular cell-centred grid in the box frame (the gas
// solver's staggered velocities averaged to cell centres by whoever fills it). Cell (i, j, k)
// is at index i + nx (j + ny k) and its centre at origin + ((i + 1/2) dx, (j + 1/2) dy, (k + 1/2) dz).
struct GasGrid {
  int nx = 0, ny = 0, nz = 0;
  sim::Vec3 cellSize;                  // dx, dy, dz [m]
  sim::Vec3 origin;                    // lower corner, box frame [m]
  const std::vector<double>* voidFraction = nullptr;  // epsilon [-] (cells), may be null
  const std::vector<double>* pressure = nullptr;      // p [Pa] (cells), may be null
  const std::vector<sim::Vec3>* velocity = nullptr;   // u_g [m/s] (cells), may be null
  // lab-frame gas (thesis §2.3): eps_wall per z layer (eq. 2.32), null in the box frame
  const std::vector<double>* wallFraction = nullptr;
  double plateBottom = 0, plateTop = 0;  // lab-frame plate positions, box frame of this time [m]
  int cells() const { return nx * ny * nz; }
};

struct ViewOptions {
  ColorMode color = ColorMode::Species;
  bool autoRange = true;            // legend range from the data (symmetric for v_z)
  double rangeLo = 0, rangeHi = 1;  // used when !autoRange, in the quantity's unit
  bool clip = false;                // keep only particles with dot(clipNormal, x) >= clipOffset
  sim::Vec3 clipNormal{0, 1, 0};    // box frame
  double clipOffset = 0;            // [m]
  bool walls = true;
  bool gasArrows = false;
  double arrowScale = 1e-3;         // arrow length per gas speed [m per m/s]
  int arrowStride = 1;              // draw every n-th cell in x and z
  FieldQuantity field = FieldQuantity::None;
  int fieldSlice = -1;              // y index of the field slice, -1 = average over y
  float fieldOpacity = 0.85f;
  bool boxFrame = false;            // a camera fixed to the box: the box motion z is not added
  bool gasCells = false;            // lab-frame debug overlay: cut cells, wall (inactive) cells, plates
  std::array<float, sim::kMaxSpecies> darkFraction{0.25f, 0.25f, 0.25f, 0.25f,
                                                   0.25f, 0.25f, 0.25f, 0.25f};  // Tracers, by id
};

// True when the particle with this persistent id is a dark tracer bead at the given fraction
// (a hash of the id, so the choice survives re-sorts and is the same in every frame).
bool isDarkTracer(int id, float darkFraction);

// A colormapped 2-D image of a field on a vertical (x, z) rectangle in the lab frame.
struct FieldImage {
  int width = 0, height = 0;        // nx, nz
  std::vector<std::uint8_t> rgba;   // row 0 = lowest z
  std::array<float, 3> lower{}, upper{};  // opposite corners of the rectangle (y is constant)
  float opacity = 1;
};

struct DrawList {
  // particles (instanced sphere impostors)
  std::vector<float> center;        // [m] lab frame (3 n)
  std::vector<float> radius;        // [m] (n)
  std::vector<float> color;         // sRGB (3 n)
  size_t particles() const { return radius.size(); }

  // walls: triangles and lines, lab frame, per-vertex colour
  std::vector<float> wallTriangles;       // xyz (3 per vertex)
  std::vector<float> wallTriangleColors;  // rgba (4 per vertex)
  std::vector<float> lines;               // xyz (3 per vertex, 2 vertices a line)
  std::vector<float> lineColors;          // rgba (4 per vertex)

  // gas arrows (instanced)
  std::vector<float> arrowBase;     // [m] lab frame (3 n)
  std::vector<float> arrowVector;   // [m] (3 n), already scaled
  std::vector<float> arrowColor;    // (3 n)

  FieldImage field;                 // width == 0 when there is no underlay
  LegendRange legend;               // particle colours
  LegendRange fieldLegend;

  double boxZ = 0;                  // lab z of the box frame origin (the plate) [m]
  std::array<float, 3> boundsLo{}, boundsHi{};  // lab region the box sweeps over a period
};

constexpr double kPlateThicknessFraction = 0.04;  // drawn plate thickness / box height

DrawList buildDrawList(const sim::Model& model, const sim::State& state, const ViewOptions& view,
                       const GasGrid* gas = nullptr);

}  // namespace vibrobed::render
