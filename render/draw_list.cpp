// buildDrawList: particles, walls, gas arrows and field underlay as float arrays in the lab frame
// (particle frame + its lab offset: z_box(t) of thesis eq. 2.22 unless the bottom plate is fixed),
// so the plate and glued particles move.
#include "render/draw_list.h"

#include <algorithm>
#include <cmath>

#include "sim/gas/moving_walls.h"
#include "sim/particle_frame.h"

namespace vibrobed::render {

namespace {

using sim::Vec3;

constexpr std::array<float, 4> kEdgeColor{0.35f, 0.38f, 0.42f, 1.0f};
constexpr std::array<float, 4> kPlateColor{0.30f, 0.32f, 0.36f, 1.0f};
constexpr std::array<float, 4> kPlaneColor{0.55f, 0.60f, 0.70f, 0.35f};
constexpr Rgb kGluedColor{0.45f, 0.45f, 0.48f};

void push3(std::vector<float>& v, double x, double y, double z) {
  v.push_back(float(x));
  v.push_back(float(y));
  v.push_back(float(z));
}
void push4(std::vector<float>& v, const std::array<float, 4>& c) { v.insert(v.end(), c.begin(), c.end()); }

double quantityOf(ColorMode mode, const sim::State& s, int i) {
  switch (mode) {
    case ColorMode::Speed: return norm(s.velocity[i]);
    case ColorMode::VerticalVelocity: return s.velocity[i].z;
    case ColorMode::Height: return s.position[i].z;
    case ColorMode::Species:
    case ColorMode::Tracers: break;
  }
  return 0;
}

const char* labelOf(ColorMode mode) {
  switch (mode) {
    case ColorMode::Speed: return "speed (box frame) [m/s]";
    case ColorMode::VerticalVelocity: return "v_z (box frame) [m/s]";
    case ColorMode::Height: return "height above plate [m]";
    case ColorMode::Species:
    case ColorMode::Tracers: break;
  }
  return "species";
}

bool isBoxFace(const sim::Plane& p, const Vec3& size) {
  for (int a = 0; a < 3; ++a) {
    if (std::abs(std::abs(p.normal[a]) - 1) > 1e-9) continue;
    if (p.normal[a] > 0) return std::abs(p.offset) <= 1e-12 * (1 + size[a]);
    return std::abs(p.offset + size[a]) <= 1e-9 * size[a];
  }
  return false;
}

// the polygon where a plane cuts the box, as a triangle fan
void addPlanePolygon(const sim::Plane& p, const Vec3& L, double boxZ, DrawList& out) {
  std::vector<Vec3> points;
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 4; ++c) {
      Vec3 lo, hi;
      const int b = (a + 1) % 3, d = (a + 2) % 3;
      lo[b] = hi[b] = (c & 1) ? L[b] : 0;
      lo[d] = hi[d] = (c & 2) ? L[d] : 0;
      hi[a] = L[a];
      const double fl = dot(p.normal, lo) - p.offset, fh = dot(p.normal, hi) - p.offset;
      if ((fl < 0) == (fh < 0) || fl == fh) continue;
      points.push_back(lo + (fl / (fl - fh)) * (hi - lo));
    }
  if (points.size() < 3) return;
  Vec3 centre;
  for (const Vec3& q : points) centre += q;
  centre *= 1.0 / double(points.size());
  const Vec3 helper = std::abs(p.normal.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 u = cross(p.normal, helper), w = cross(p.normal, u);
  std::sort(points.begin(), points.end(), [&](const Vec3& a, const Vec3& b) {
    return std::atan2(dot(a - centre, w), dot(a - centre, u)) < std::atan2(dot(b - centre, w), dot(b - centre, u));
  });
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3& a = points[i];
    const Vec3& b = points[(i + 1) % points.size()];
    for (const Vec3* q : {static_cast<const Vec3*>(&centre), &a, &b}) {
      push3(out.wallTriangles, q->x, q->y, q->z + boxZ);
      push4(out.wallTriangleColors, kPlaneColor);
    }
  }
}

// an axis-aligned solid block, 12 triangles
void addBlock(const Vec3& lo, const Vec3& hi, const std::array<float, 4>& color, DrawList& out) {
  const auto corner = [&](int m) { return Vec3{(m & 1) ? hi.x : lo.x, (m & 2) ? hi.y : lo.y, (m & 4) ? hi.z : lo.z}; };
  static const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& f : faces)
    for (int t : {0, 1, 2, 0, 2, 3}) {
      const Vec3 q = corner(f[t]);
      push3(out.wallTriangles, q.x, q.y, q.z);
      push4(out.wallTriangleColors, color);
    }
}

// the box outline and the bottom plate. Walls that move relative to the bottom plate (lab-frame
// walls, sim/particle_frame.h) are drawn where they are at time t: in a piston scene the column
// (side walls and top) is fixed in the lab from the piston's lowest position to the top, and only
// the bottom plate moves; a lid moving over a fixed bottom is drawn as a second plate
void addWalls(const sim::Model& model, double t, double boxZ, DrawList& out) {
  const Vec3 L = model.box.size;
  const double A = model.vibration.amplitude;
  const double shift = model.movingPlanes ? sim::boxMotionAt(model.vibration, t).z - A : 0.0;  // z_box(t) - A
  const double sides = model.sideWallMotion * shift;  // the side walls' displacement in the particle frame
  // the column the side walls span: the stroke of a plate that moves relative to them is included
  const double zLo = sides - (model.sideWallMotion != 0 ? A : 0.0);
  const double zHi = sides + L.z + (model.topWallMotion != model.sideWallMotion ? A : 0.0);
  for (int a = 0; a < 3; ++a)  // the 12 edges of the column
    for (int c = 0; c < 4; ++c) {
      Vec3 lo, hi;
      const int b = (a + 1) % 3, d = (a + 2) % 3;
      lo[b] = hi[b] = (c & 1) ? L[b] : 0;
      lo[d] = hi[d] = (c & 2) ? L[d] : 0;
      hi[a] = L[a];
      if (a == 2) lo.z = zLo, hi.z = zHi;
      else if (lo.z > 0) lo.z = hi.z = zHi;
      else lo.z = hi.z = zLo;
      push3(out.lines, lo.x, lo.y, lo.z + boxZ);
      push3(out.lines, hi.x, hi.y, hi.z + boxZ);
      push4(out.lineColors, kEdgeColor);
      push4(out.lineColors, kEdgeColor);
    }
  const double t0 = kPlateThicknessFraction * L.z;
  for (const sim::Plane& p : model.planes) {
    if (!isBoxFace(p, L)) {
      addPlanePolygon(p, L, boxZ, out);
    } else if (p.normal.z > 0.5) {  // the vibrating bottom plate, drawn as a solid slab
      addBlock({0, 0, boxZ - t0}, {L.x, L.y, boxZ}, kPlateColor, out);
    } else if (p.normal.z < -0.5 && p.motion != model.sideWallMotion) {  // a lid moving in the column
      const double top = L.z + p.motion * shift + boxZ;
      addBlock({0, 0, top}, {L.x, L.y, top + t0}, kPlateColor, out);
    }
  }
}

// lab-frame debug overlay (thesis §2.3): the x-z outline of every cell a plate cuts (orange), a
// cross over every wall cell taken out of the update (grey), the plates' lab positions (red), on
// the front face y = 0
void addCellOverlay(const GasGrid& g, double boxZ, DrawList& out) {
  if (!g.wallFraction || static_cast<int>(g.wallFraction->size()) != g.nz) return;
  const std::array<float, 4> cut{1.0f, 0.55f, 0.1f, 1.0f}, wall{0.45f, 0.45f, 0.45f, 1.0f}, plate{0.9f, 0.1f, 0.1f, 1.0f};
  auto line = [&](double x0, double z0, double x1, double z1, const std::array<float, 4>& c) {
    push3(out.lines, x0, 0.0, z0 + boxZ);
    push3(out.lines, x1, 0.0, z1 + boxZ);
    push4(out.lineColors, c);
    push4(out.lineColors, c);
  };
  for (int k = 0; k < g.nz; ++k) {
    const double open = (*g.wallFraction)[k];
    const bool inactive = !sim::layerActive(open), isCut = !inactive && open < 1;
    if (!inactive && !isCut) continue;
    for (int i = 0; i < g.nx; ++i) {
      const double x0 = g.origin.x + i * g.cellSize.x, x1 = x0 + g.cellSize.x;
      const double z0 = g.origin.z + k * g.cellSize.z, z1 = z0 + g.cellSize.z;
      if (isCut) {
        line(x0, z0, x1, z0, cut);
        line(x1, z0, x1, z1, cut);
        line(x1, z1, x0, z1, cut);
        line(x0, z1, x0, z0, cut);
      } else {
        line(x0, z0, x1, z1, wall);
        line(x0, z1, x1, z0, wall);
      }
    }
  }
  const double x1 = g.origin.x + g.nx * g.cellSize.x;
  line(g.origin.x, g.plateBottom, x1, g.plateBottom, plate);
  line(g.origin.x, g.plateTop, x1, g.plateTop, plate);
}

// the field averaged over y (or one y slice), colormapped, on the back of the box
void addField(const GasGrid& g, const ViewOptions& view, double boxZ, const sim::Box& box, DrawList& out) {
  const std::vector<double>* source = view.field == FieldQuantity::VoidFraction ? g.voidFraction
                                      : view.field == FieldQuantity::Pressure   ? g.pressure
                                                                                : nullptr;
  if (view.field == FieldQuantity::GasSpeed && !g.velocity) return;
  if (view.field != FieldQuantity::GasSpeed && !source) return;
  const auto value = [&](int i, int j, int k) {
    const int c = i + g.nx * (j + g.ny * k);
    return source ? (*source)[c] : norm((*g.velocity)[c]);
  };
  const int j0 = view.fieldSlice < 0 ? 0 : std::min(view.fieldSlice, g.ny - 1);
  const int j1 = view.fieldSlice < 0 ? g.ny : j0 + 1;
  std::vector<double> plane(size_t(g.nx) * g.nz);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      double sum = 0;
      for (int j = j0; j < j1; ++j) sum += value(i, j, k);
      plane[i + g.nx * k] = sum / (j1 - j0);
    }
  const auto [lo, hi] = std::minmax_element(plane.begin(), plane.end());
  LegendRange& legend = out.fieldLegend;
  legend = {true, view.field == FieldQuantity::VoidFraction ? "void fraction [-]"
                  : view.field == FieldQuantity::Pressure   ? "pressure [Pa]"
                                                            : "gas speed [m/s]",
            *lo, *hi, Colormap::Viridis};
  FieldImage& f = out.field;
  f.width = g.nx;
  f.height = g.nz;
  f.rgba.resize(plane.size() * 4);
  for (size_t c = 0; c < plane.size(); ++c) {
    const Rgb rgb = colormap(legend.map, legend.normalized(plane[c]));
    for (int k = 0; k < 3; ++k) f.rgba[c * 4 + k] = std::uint8_t(std::lround(rgb[k] * 255));
    f.rgba[c * 4 + 3] = 255;
  }
  const float y = float(box.size.y);
  f.lower = {float(g.origin.x), y, float(g.origin.z + boxZ)};
  f.upper = {float(g.origin.x + g.nx * g.cellSize.x), y, float(g.origin.z + g.nz * g.cellSize.z + boxZ)};
  f.opacity = view.fieldOpacity;
}

// arrows at cell centres (every arrowStride-th cell in x and z), velocity averaged over y
void addArrows(const GasGrid& g, const ViewOptions& view, double boxZ, DrawList& out) {
  if (!g.velocity) return;
  const int stride = std::max(1, view.arrowStride);
  std::vector<Vec3> mean;
  std::vector<Vec3> base;
  double maxSpeed = 0;
  for (int k = stride / 2; k < g.nz; k += stride)
    for (int i = stride / 2; i < g.nx; i += stride) {
      Vec3 u;
      for (int j = 0; j < g.ny; ++j) u += (*g.velocity)[i + g.nx * (j + g.ny * k)];
      u *= 1.0 / std::max(1, g.ny);
      mean.push_back(u);
      base.push_back({g.origin.x + (i + 0.5) * g.cellSize.x, g.origin.y + 0.5 * g.ny * g.cellSize.y,
                      g.origin.z + (k + 0.5) * g.cellSize.z + boxZ});
      maxSpeed = std::max(maxSpeed, norm(u));
    }
  for (size_t a = 0; a < mean.size(); ++a) {
    push3(out.arrowBase, base[a].x, base[a].y, base[a].z);
    const Vec3 v = view.arrowScale * mean[a];
    push3(out.arrowVector, v.x, v.y, v.z);
    const Rgb c = colormap(Colormap::Viridis, maxSpeed > 0 ? norm(mean[a]) / maxSpeed : 0);
    out.arrowColor.insert(out.arrowColor.end(), c.begin(), c.end());
  }
}

// the species colour scaled to a grey level (Rec. 601 luma), so the grey camera sees light or dark glass
Rgb tracerColor(const Rgb& species, bool dark) {
  const float luma = 0.299f * species[0] + 0.587f * species[1] + 0.114f * species[2];
  const float target = dark ? 0.12f : 0.8f;
  Rgb c;
  for (int k = 0; k < 3; ++k) c[k] = luma > 0 ? std::min(1.0f, species[k] * target / luma) : target;
  return c;
}

}  // namespace

bool isDarkTracer(int id, float darkFraction) {
  unsigned long long z = static_cast<unsigned long long>(id) + 0x9E3779B97F4A7C15ull;  // splitmix64
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return double(z >> 11) * 0x1.0p-53 < darkFraction;
}

DrawList buildDrawList(const sim::Model& model, const sim::State& state, const ViewOptions& view,
                       const GasGrid* gas) {
  DrawList out;
  const double boxZ = view.boxFrame ? 0.0 : sim::particleFrameAt(model, state.time).z;  // the particle frame in the lab
  out.boxZ = boxZ;
  const Vec3 L = model.box.size;
  out.boundsLo = {0.f, 0.f, float(-kPlateThicknessFraction * L.z)};
  out.boundsHi = {float(L.x), float(L.y), float(L.z + 2 * model.vibration.amplitude)};

  // which particles are kept (clip plane), and the legend range over the kept mobile ones
  const int n = state.nParticles;
  std::vector<int> kept;
  kept.reserve(n);
  for (int i = 0; i < n; ++i)
    if (!view.clip || dot(view.clipNormal, state.position[i]) >= view.clipOffset) kept.push_back(i);
  LegendRange& legend = out.legend;
  if (view.color != ColorMode::Species && view.color != ColorMode::Tracers) {
    legend.visible = true;
    legend.label = labelOf(view.color);
    legend.map = view.color == ColorMode::VerticalVelocity ? Colormap::CoolWarm : Colormap::Viridis;
    if (view.autoRange) {
      double lo = 1e300, hi = -1e300;
      for (int i : kept)
        if (state.invMass[i] > 0) {
          const double q = quantityOf(view.color, state, i);
          lo = std::min(lo, q);
          hi = std::max(hi, q);
        }
      if (lo > hi) lo = hi = 0;
      if (view.color == ColorMode::VerticalVelocity) hi = std::max(std::abs(lo), std::abs(hi)), lo = -hi;
      if (view.color == ColorMode::Speed) lo = 0;
      legend.lo = lo;
      legend.hi = hi;
    } else {
      legend.lo = view.rangeLo;
      legend.hi = view.rangeHi;
    }
  }

  out.center.reserve(3 * kept.size());
  out.radius.reserve(kept.size());
  out.color.reserve(3 * kept.size());
  for (int i : kept) {
    const Vec3& p = state.position[i];
    push3(out.center, p.x, p.y, p.z + boxZ);
    out.radius.push_back(float(state.radius[i]));
    Rgb c;
    const int s = state.species[i];
    if (view.color == ColorMode::Tracers) {
      const int k = s >= 0 && s < int(model.species.size()) ? s : 0;
      c = tracerColor(model.species[k].color, isDarkTracer(state.id[i], view.darkFraction[k]));
    } else if (view.color == ColorMode::Species)
      c = s >= 0 && s < int(model.species.size()) ? model.species[s].color : kGluedColor;
    else if (state.invMass[i] == 0)
      c = kGluedColor;
    else
      c = colormap(legend.map, legend.normalized(quantityOf(view.color, state, i)));
    out.color.insert(out.color.end(), c.begin(), c.end());
  }

  if (view.walls) addWalls(model, state.time, boxZ, out);
  if (gas && gas->cells() > 0) {
    if (view.field != FieldQuantity::None) addField(*gas, view, boxZ, model.box, out);
    if (view.gasArrows) addArrows(*gas, view, boxZ, out);
    if (view.gasCells) addCellOverlay(*gas, boxZ, out);
  }
  return out;
}

}  // namespace vibrobed::render
