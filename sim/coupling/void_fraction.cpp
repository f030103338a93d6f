// Void fraction per cell from particle volumes, thesis eq. 2.14, with exact sphere-slab weights.
#include "sim/coupling/void_fraction.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "sim/coupling/drag.h"
#include "sim/gas/grid.h"
#include "sim/gas/moving_walls.h"

namespace vibrobed::sim {

namespace {

// fraction of a sphere of radius R below the plane at signed distance t from its centre
double sphereBelow(double t, double R) {
  if (t <= -R) return 0;
  if (t >= R) return 1;
  const double a = R + t;
  return a * a * (2 * R - t) / (4 * R * R * R);
}

}  // namespace

AxisWeights axisWeights(double x, double R, double h, int n) {
  AxisWeights aw;
  const int lo = std::clamp(static_cast<int>(std::floor((x - R) / h)), 0, n - 1);
  const int hi = std::clamp(static_cast<int>(std::floor((x + R) / h)), 0, n - 1);
  aw.first = lo;
  aw.count = hi - lo + 1;
  assert(aw.count <= kMaxCellSpan && "particle larger than the gas cells allow");
  for (int m = lo; m <= hi; ++m) {
    const double below = m == lo ? 0.0 : sphereBelow(m * h - x, R);
    const double above = m == hi ? 1.0 : sphereBelow((m + 1) * h - x, R);
    aw.w[m - lo] = above - below;
  }
  return aw;
}

void computeParticleWeights(const Model& model, const std::vector<Vec3>& position, const std::vector<double>& radius,
                            const std::vector<std::int32_t>& species, int n, GasParticleWeights& out) {
  const GasGrid g(model.gas);
  out.start.assign(n + 1, 0);
  out.cell.clear();
  out.weight.clear();
  for (int p = 0; p < n; ++p) {
    if (model.intruder.enabled && species[p] == model.intruder.species) {  // not coupled to the gas (thesis ch. 6): no volume, no drag
      out.start[p + 1] = static_cast<int>(out.cell.size());
      continue;
    }
    const Vec3& x = position[p];
    const double R = radius[p];
    const AxisWeights wx = axisWeights(x.x, R, g.h[0], g.n[0]);
    const AxisWeights wy = axisWeights(x.y, R, g.h[1], g.n[1]);
    const AxisWeights wz = axisWeights(x.z - model.gas.gridBottom, R, g.h[2], g.n[2]);  // lab frame: from the grid bottom
    for (int c = 0; c < wz.count; ++c)
      for (int b = 0; b < wy.count; ++b)
        for (int a = 0; a < wx.count; ++a) {
          const double w = wx.w[a] * wy.w[b] * wz.w[c];
          if (w == 0) continue;
          out.cell.push_back(g.cell(wx.first + a, wy.first + b, wz.first + c));
          out.weight.push_back(w);
        }
    out.start[p + 1] = static_cast<int>(out.cell.size());
  }
}

void computeVoidFraction(const Model& model, State& state, Workspace& work) {
  const GasGrid g(model.gas);
  GasParticleWeights& pw = work.gas.particleWeights;
  if (model.gas.labFrame() && state.nParticles > 0) {
    // the lab-frame grid sees the particles at their lab positions (particle frame + its lab offset)
    std::vector<Vec3> position = state.position, velocity;
    toLabFrame(model, state.time, position, velocity);
    computeParticleWeights(model, position, state.radius, state.species, state.nParticles, pw);
  } else {
    computeParticleWeights(model, state.position, state.radius, state.species, state.nParticles, pw);
  }
  std::vector<double> solid(g.nCells(), 0.0);
  for (int p = 0; p < state.nParticles; ++p) {
    const double R = state.radius[p], volume = 4.0 / 3.0 * M_PI * R * R * R;
    for (int e = pw.start[p]; e < pw.start[p + 1]; ++e) solid[pw.cell[e]] += pw.weight[e] * volume;
  }
  const double V = g.volume();
  std::vector<double>& eps = state.gas.voidFraction;
  eps.resize(g.nCells());
  if (model.gas.labFrame()) {
    // eq. 2.30: eps = 1 - (V_wall + V_particles) / V = eps_wall - V_particles / V
    wallFractionsAt(model, state.time, state.gas.wallFraction);
    const int layer = g.n[0] * g.n[1];
    for (int c = 0; c < g.nCells(); ++c) eps[c] = std::max(0.0, state.gas.wallFraction[c / layer] - solid[c] / V);
  } else {
    for (int c = 0; c < g.nCells(); ++c) eps[c] = 1 - solid[c] / V;
  }
  mapDragToGrid(model, state, work);
}

}  // namespace vibrobed::sim
