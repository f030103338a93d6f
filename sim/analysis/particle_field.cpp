// Particle-average fields on the PIV window grid (thesis eqs. 3.4-3.5, §5.4 flux ε_s·v).
#include "sim/analysis/particle_field.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "sim/analysis/velocity_field.h"

namespace vibrobed::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

void commit(std::ofstream& out, const std::string& path) {
  out.close();
  if (!out || std::rename((path + ".tmp").c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot write '" + path + "'");
}

VelocityGrid emptyGrid(const PivField& grid, const PixelMapping& mapping) {
  VelocityGrid g;
  g.nx = grid.nx;
  g.ny = grid.ny;
  const size_t n = grid.size();
  for (auto* v : {&g.px, &g.py, &g.x, &g.z, &g.vx, &g.vz, &g.weight}) v->assign(n, 0.0);
  g.valid.assign(n, 0);
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      const int k = grid.index(i, j);
      g.px[k] = grid.originX + i * grid.step + 0.5 * (grid.windowSize - 1);
      g.py[k] = grid.originY + j * grid.step + 0.5 * (grid.windowSize - 1);
      g.x[k] = mapping.worldX(g.px[k]);
      g.z[k] = mapping.worldZ(g.py[k]);
    }
  return g;
}

}  // namespace

PivField pivWindowGrid(int width, int height, const PivOptions& o) {
  PivField f;
  const int n = o.windowSize;
  if (n > width || n > height) throw std::invalid_argument("piv: window larger than the image");
  f.windowSize = n;
  f.step = std::max(1, int(std::lround(n * (1.0 - o.overlap))));
  f.resize((width - n) / f.step + 1, (height - n) / f.step + 1);
  f.originX = (width - n - (f.nx - 1) * f.step) / 2;
  f.originY = (height - n - (f.ny - 1) * f.step) / 2;
  return f;
}

ParticleSnapshot takeSnapshot(const State& state, double zShift) {
  ParticleSnapshot s;
  s.time = state.time;
  s.zShift = zShift;
  int maxId = -1;
  for (int i = 0; i < state.nParticles; ++i) maxId = std::max(maxId, int(state.id[i]));
  s.position.assign(size_t(maxId + 1), Vec3{});
  s.radius.assign(size_t(maxId + 1), 0.0);
  for (int i = 0; i < state.nParticles; ++i) {
    if (state.invMass[i] == 0) continue;  // glued wall beads
    s.position[state.id[i]] = state.position[i];
    s.radius[state.id[i]] = state.radius[i];
  }
  return s;
}

namespace {

// ParticleLayer::Visible: per subsample (sub x sub per pixel) the id of the particle whose surface
// the front camera (looking along +y, orthographic) meets first, -1 for background; then the mean
// displacement over the window's subsamples.
VelocityGrid visibleField(const ParticleSnapshot& a, const ParticleSnapshot& b, const PixelMapping& m,
                          const PivField& grid, VelocityGrid g, double dt) {
  const int sub = 2, w = m.width * sub, h = m.height * sub;
  std::vector<int> id(size_t(w) * h, -1);
  std::vector<double> depth(size_t(w) * h, std::numeric_limits<double>::infinity());
  const size_t ids = std::min(a.radius.size(), b.radius.size());
  const double s = m.pixelsPerMeter * sub;  // subsamples per metre
  for (size_t q = 0; q < ids; ++q) {
    const double r = a.radius[q];
    if (r <= 0 || b.radius[q] <= 0) continue;
    const Vec3& p = a.position[q];
    // subsample (u, v) has its centre at x = xLeft + (u + 0.5) / s, z = zTop - (v + 0.5) / s
    const double cu = (p.x - m.xLeft) * s - 0.5, cv = (m.zTop - (p.z + a.zShift)) * s - 0.5, rr = r * s;
    for (int v = std::max(0, int(std::ceil(cv - rr))); v <= std::min(h - 1, int(std::floor(cv + rr))); ++v)
      for (int u = std::max(0, int(std::ceil(cu - rr))); u <= std::min(w - 1, int(std::floor(cu + rr))); ++u) {
        const double rho2 = ((u - cu) * (u - cu) + (v - cv) * (v - cv)) / (s * s);
        if (rho2 > r * r) continue;
        const double front = p.y - std::sqrt(r * r - rho2);
        const size_t k = size_t(v) * w + u;
        if (front < depth[k]) depth[k] = front, id[k] = int(q);
      }
  }
  const int n = grid.windowSize;
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      const int k = grid.index(i, j), x0 = (grid.originX + i * grid.step) * sub, y0 = (grid.originY + j * grid.step) * sub;
      double sx = 0, sz = 0, count = 0;
      for (int v = y0; v < std::min(h, y0 + n * sub); ++v)
        for (int u = x0; u < std::min(w, x0 + n * sub); ++u) {
          const int q = id[size_t(v) * w + u];
          if (q < 0) continue;
          sx += b.position[q].x - a.position[q].x;
          sz += b.position[q].z + b.zShift - a.position[q].z - a.zShift;
          count += 1;
        }
      if (count == 0) continue;
      g.vx[k] = sx / (count * dt);
      g.vz[k] = sz / (count * dt);
      g.weight[k] = count / (sub * sub);  // visible particle pixels in the window
      g.valid[k] = 1;
    }
  return g;
}

// the used blocks merged into g equal runs of neighbouring blocks (block i of n to group i g / n)
std::vector<FieldAverage> mergeIntoGroups(const std::vector<FieldAverage>& blocks, int groups) {
  std::vector<const FieldAverage*> used;
  for (const FieldAverage& b : blocks)
    if (b.fields() > 0) used.push_back(&b);
  const int g = std::min<int>(groups, int(used.size()));
  if (g < 2) return {};
  std::vector<FieldAverage> group(g);
  for (size_t i = 0; i < used.size(); ++i) group[i * g / used.size()].merge(*used[i]);
  return group;
}

// mask narrowed to the windows valid in the whole average and in every part; returns their number
int keepWindowsValidInAll(std::vector<uint8_t>& mask, const VelocityGrid& whole, const std::vector<VelocityGrid>& parts,
                          const char* what) {
  if (mask.size() != whole.size()) throw std::invalid_argument(std::string(what) + ": mask on a different grid");
  int windows = 0;
  for (size_t k = 0; k < mask.size(); ++k) {
    bool ok = mask[k] && whole.valid[k];
    for (const VelocityGrid& p : parts) ok = ok && p.valid[k];
    windows += mask[k] = ok;
  }
  return windows;
}

}  // namespace

VelocityGrid particleField(const Model& model, const ParticleSnapshot& a, const ParticleSnapshot& b,
                           const PixelMapping& mapping, const PivField& grid, ParticleLayer layer,
                           bool flux, WindowChoice choice) {
  VelocityGrid g = emptyGrid(grid, mapping);
  const double dt = b.time - a.time;
  if (dt <= 0) throw std::invalid_argument("particleField: snapshots out of order");
  if (layer == ParticleLayer::Visible) {
    if (flux) throw std::invalid_argument("particleField: no flux field for the visible layer");
    return visibleField(a, b, mapping, grid, std::move(g), dt);
  }
  std::vector<double> volume(g.size(), 0.0);
  const int n = grid.windowSize, step = grid.step;
  const size_t ids = std::min(a.radius.size(), b.radius.size());
  // each particle counts in every (overlapping) window whose pixel area holds its centre halfway
  // between a and b. Taken at a, the windows' sharp edges would select particles by where they sit
  // in their cage: in a packed bed a particle just inside an edge at a tends to move back out by b,
  // a bias that averaging does not remove (0.13 mm/s in vx, a fifth of the RMS velocity, in
  // the V3 bed); halfway, a stationary jiggle gives no mean displacement, as in PIV, whose two
  // windows sit symmetrically about the same place.
  const double h = choice == WindowChoice::Halfway ? 0.5 : 0.0;
  for (size_t id = 0; id < ids; ++id) {
    const double r = a.radius[id];
    if (r <= 0 || b.radius[id] <= 0) continue;
    const Vec3 d = b.position[id] - a.position[id];
    const double dz = d.z + b.zShift - a.zShift;
    const Vec3 p = a.position[id] + h * d;
    if (layer == ParticleLayer::Front && p.y > 2 * r) continue;
    const double cx = mapping.pixelX(p.x), cy = mapping.pixelY(p.z + a.zShift + h * (b.zShift - a.zShift));
    // window i covers pixel centres originX + i step ... + n - 1, i.e. cx in [c0 - 0.5, c0 + n - 0.5)
    const int iHi = int(std::floor((cx + 0.5 - grid.originX) / step));
    const int jHi = int(std::floor((cy + 0.5 - grid.originY) / step));
    for (int j = std::max(0, jHi - n / step); j <= std::min(grid.ny - 1, jHi); ++j) {
      const double y0 = grid.originY + j * step - 0.5;
      if (cy < y0 || cy >= y0 + n) continue;
      for (int i = std::max(0, iHi - n / step); i <= std::min(grid.nx - 1, iHi); ++i) {
        const double x0 = grid.originX + i * step - 0.5;
        if (cx < x0 || cx >= x0 + n) continue;
        const int k = grid.index(i, j);
        g.vx[k] += d.x;
        g.vz[k] += dz;
        g.weight[k] += 1;
        volume[k] += 4.0 / 3.0 * kPi * r * r * r;
      }
    }
  }
  // eqs. 3.4-3.5, and f = ε_s v with ε_s over the window area times the box depth
  const double cellVolume = double(n) * n / (mapping.pixelsPerMeter * mapping.pixelsPerMeter) * model.box.size.y;
  for (size_t k = 0; k < g.size(); ++k) {
    if (g.weight[k] == 0) continue;
    const double scale = (flux ? volume[k] / cellVolume : 1.0) / (g.weight[k] * dt);
    g.vx[k] *= scale;
    g.vz[k] *= scale;
    g.valid[k] = 1;
  }
  return g;
}

VelocityGrid pivVelocity(const PivField& field, const PixelMapping& mapping, double dt) {
  VelocityGrid g = emptyGrid(field, mapping);
  const double factor = 1.0 / (mapping.pixelsPerMeter * dt);
  for (size_t k = 0; k < g.size(); ++k) {
    g.vx[k] = field.dx[k] * factor;
    g.vz[k] = -field.dy[k] * factor;  // image y runs down
    g.valid[k] = field.valid[k];
    g.weight[k] = field.valid[k] ? 1 : 0;
  }
  return g;
}

void FieldAverage::add(const VelocityGrid& f) {
  if (fields_ == 0) {
    sum_ = f;
    std::fill(sum_.vx.begin(), sum_.vx.end(), 0.0);
    std::fill(sum_.vz.begin(), sum_.vz.end(), 0.0);
    std::fill(sum_.weight.begin(), sum_.weight.end(), 0.0);
    particles_.assign(f.size(), 0.0);
  }
  if (f.size() != sum_.size()) throw std::invalid_argument("FieldAverage: fields on different grids");
  for (size_t k = 0; k < f.size(); ++k) {
    particles_[k] += f.weight[k];
    if (!f.valid[k]) continue;
    sum_.vx[k] += f.vx[k];
    sum_.vz[k] += f.vz[k];
    sum_.weight[k] += 1;
  }
  ++fields_;
}

void FieldAverage::merge(const FieldAverage& other) {
  if (other.fields_ == 0) return;
  if (fields_ == 0) {
    *this = other;
    return;
  }
  if (other.sum_.size() != sum_.size()) throw std::invalid_argument("FieldAverage: fields on different grids");
  for (size_t k = 0; k < sum_.size(); ++k) {
    sum_.vx[k] += other.sum_.vx[k];
    sum_.vz[k] += other.sum_.vz[k];
    sum_.weight[k] += other.sum_.weight[k];
    particles_[k] += other.particles_[k];
  }
  fields_ += other.fields_;
}

VelocityGrid FieldAverage::mean() const {
  VelocityGrid m = sum_;
  for (size_t k = 0; k < m.size(); ++k) {
    m.valid[k] = m.weight[k] > 0;
    if (m.valid[k]) m.vx[k] /= m.weight[k], m.vz[k] /= m.weight[k];
  }
  return m;
}

std::vector<double> FieldAverage::meanWeight() const {
  std::vector<double> w = particles_;
  for (double& v : w) v /= std::max(1, fields_);
  return w;
}

VelocityGrid difference(const VelocityGrid& a, const VelocityGrid& b) {
  if (a.size() != b.size()) throw std::invalid_argument("difference: fields on different grids");
  VelocityGrid d = a;
  for (size_t k = 0; k < d.size(); ++k) {
    d.valid[k] = a.valid[k] && b.valid[k];
    d.vx[k] = d.valid[k] ? a.vx[k] - b.vx[k] : 0.0;
    d.vz[k] = d.valid[k] ? a.vz[k] - b.vz[k] : 0.0;
  }
  return d;
}

double splitHalfNoise(const VelocityGrid& a, const VelocityGrid& b, const std::vector<uint8_t>& mask) {
  const VelocityGrid d = difference(a, b);
  if (mask.size() != d.size()) throw std::invalid_argument("splitHalfNoise: mask on a different grid");
  std::vector<uint8_t> both = mask;
  int count = 0;
  for (size_t k = 0; k < both.size(); ++k) count += both[k] = both[k] && d.valid[k];
  return count > 0 ? 0.5 * spatialRms(d.vx, d.vz, &both) : -1.0;
}

JackknifeRms jackknifeRms(const std::vector<FieldAverage>& blocks, const std::vector<uint8_t>& mask, int groups) {
  JackknifeRms r;
  const std::vector<FieldAverage> group = mergeIntoGroups(blocks, groups);
  const int g = int(group.size());
  if (g < 2) return r;
  FieldAverage all;
  for (const FieldAverage& x : group) all.merge(x);
  std::vector<VelocityGrid> without(g);
  for (int i = 0; i < g; ++i) {
    FieldAverage rest;
    for (int j = 0; j < g; ++j)
      if (j != i) rest.merge(group[j]);
    without[i] = rest.mean();
  }
  const VelocityGrid whole = all.mean();
  std::vector<uint8_t> common = mask;
  const int windows = keepWindowsValidInAll(common, whole, without, "jackknifeRms");
  if (windows == 0) return r;
  std::vector<double> partial(g);
  double mean = 0;
  for (int i = 0; i < g; ++i) mean += partial[i] = spatialRms(without[i].vx, without[i].vz, &common);
  mean /= g;
  double spread = 0;
  for (double p : partial) spread += (p - mean) * (p - mean);
  r.rms = spatialRms(whole.vx, whole.vz, &common);
  r.error = std::sqrt((g - 1.0) / g * spread);
  r.debiased = g * r.rms - (g - 1.0) * mean;
  r.groups = g;
  r.windows = windows;
  return r;
}

SubsampleError deleteHalfJackknife(const std::vector<FieldAverage>& blocks, const std::vector<uint8_t>& mask, int groups,
                                   FieldStatistic statistic) {
  SubsampleError r;
  std::vector<FieldAverage> group = mergeIntoGroups(blocks, std::min(groups, 16) / 2 * 2);
  if (group.size() % 2 == 1) group = mergeIntoGroups(blocks, int(group.size()) - 1);  // fewer blocks than groups
  const int g = int(group.size()), d = g / 2;
  if (g < 2) return r;
  FieldAverage all;
  std::vector<VelocityGrid> means;
  for (const FieldAverage& x : group) {
    all.merge(x);
    means.push_back(x.mean());
  }
  const VelocityGrid whole = all.mean();
  std::vector<uint8_t> common = mask;
  const int windows = keepWindowsValidInAll(common, whole, means, "deleteHalfJackknife");
  if (windows == 0) return r;
  std::vector<double> stats;
  for (unsigned kept = 0; kept < (1u << g); ++kept) {  // every half: the groups whose bit is set
    if (__builtin_popcount(kept) != g - d) continue;
    FieldAverage half;
    for (int i = 0; i < g; ++i)
      if (kept >> i & 1u) half.merge(group[i]);
    stats.push_back(statistic(half.mean(), common));
  }
  double mean = 0, spread = 0;
  for (double x : stats) mean += x;
  mean /= double(stats.size());
  for (double x : stats) spread += (x - mean) * (x - mean);
  r.value = statistic(whole, common);
  r.error = std::sqrt(double(g - d) / (double(d) * double(stats.size())) * spread);
  r.groups = g;
  r.subsamples = int(stats.size());
  r.windows = windows;
  return r;
}

double vzRange(const VelocityGrid& field, const std::vector<uint8_t>& mask) {
  const CumulativeHistogram h = cumulativeHistogram(field.vz, 1, &mask);
  return h.p90 - h.p10;
}

double fieldRms(const VelocityGrid& field, const std::vector<uint8_t>& mask) { return spatialRms(field.vx, field.vz, &mask); }

std::vector<uint8_t> interiorMask(const VelocityGrid& field, const std::vector<double>& particlesPerWindow,
                                  const Model& model, double margin, int clearanceRows, double fill,
                                  double zPlate) {
  const double full = particlesPerWindow.empty()
                          ? 0.0
                          : *std::max_element(particlesPerWindow.begin(), particlesPerWindow.end());
  std::vector<uint8_t> mask(field.size(), 0);
  if (field.nx == 0) return mask;
  const auto filled = [&](int k) { return full > 0 && particlesPerWindow[k] >= fill * full; };
  for (int k = 0; k < int(field.size()); ++k) {
    const int above = k - clearanceRows * field.nx;
    const bool awayFromWalls = field.x[k] >= margin && field.x[k] <= model.box.size.x - margin &&
                               field.z[k] >= zPlate + margin;
    mask[k] = field.valid[k] && awayFromWalls && filled(k) && above >= 0 && filled(above);
  }
  return mask;
}

void writeRadialProfilesCsv(const std::string& path, const VelocityGrid& f, const std::vector<double>& heights) {
  std::vector<int> rows;
  for (double h : heights) {
    int best = 0;
    for (int j = 0; j < f.ny; ++j)
      if (std::abs(f.z[size_t(j) * f.nx] - h) < std::abs(f.z[size_t(best) * f.nx] - h)) best = j;
    rows.push_back(best);
  }
  std::ofstream out(path + ".tmp");
  out << "x";
  char cell[64];
  for (int j : rows) {
    std::snprintf(cell, sizeof cell, ",vz@%.4g", f.z[size_t(j) * f.nx]);
    out << cell;
  }
  out << "\n";
  for (int i = 0; i < f.nx; ++i) {
    std::snprintf(cell, sizeof cell, "%.6g", f.x[i]);
    out << cell;
    for (int j : rows) {
      const size_t k = size_t(j) * f.nx + i;
      if (f.valid[k]) std::snprintf(cell, sizeof cell, ",%.6g", f.vz[k]);
      else std::snprintf(cell, sizeof cell, ",");
      out << cell;
    }
    out << "\n";
  }
  commit(out, path);
}

void writeVelocityGridCsv(const std::string& path, const VelocityGrid& f) {
  std::ofstream out(path + ".tmp");
  out << "px,py,x,z,vx,vz,weight,valid\n";
  char line[256];
  for (size_t k = 0; k < f.size(); ++k) {
    std::snprintf(line, sizeof line, "%.2f,%.2f,%.6g,%.6g,%.6g,%.6g,%.6g,%d\n", f.px[k], f.py[k], f.x[k], f.z[k],
                  f.vx[k], f.vz[k], f.weight[k], int(f.valid[k]));
    out << line;
  }
  commit(out, path);
}

namespace {

template <class Archive, class G>
void gridArrays(Archive& a, G& g) {
  a.pod(g.nx);
  a.pod(g.ny);
  a.vec(g.px);
  a.vec(g.py);
  a.vec(g.x);
  a.vec(g.z);
  a.vec(g.vx);
  a.vec(g.vz);
  a.vec(g.weight);
  a.vec(g.valid);
}

}  // namespace

void FieldAverage::save(ArchiveWriter& out) const {
  gridArrays(out, sum_);
  out.vec(particles_);
  out.pod(fields_);
}

void FieldAverage::load(ArchiveReader& in) {
  gridArrays(in, sum_);
  in.vec(particles_);
  in.pod(fields_);
}

void saveSnapshot(ArchiveWriter& out, const ParticleSnapshot& s) {
  out.pod(s.time);
  out.pod(s.zShift);
  out.vec(s.position);
  out.vec(s.radius);
}

void loadSnapshot(ArchiveReader& in, ParticleSnapshot& s) {
  in.pod(s.time);
  in.pod(s.zShift);
  in.vec(s.position);
  in.vec(s.radius);
}

}  // namespace vibrobed::sim
