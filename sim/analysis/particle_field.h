// Particle-average velocity fields on the PIV window grid (thesis eqs. 3.4-3.5, §5.4): the mean
// displacement over Δt = 1/f of the front-layer (or all) particles per interrogation window, the
// solids flux ε_s·v, their time averages, interior masks and radial v_z profiles (fig. 3.19).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "sim/analysis/piv.h"
#include "sim/archive.h"
#include "sim/model.h"
#include "sim/state.h"

namespace vibrobed::sim {

// Box (or lab) frame (x, z) <-> pixels of the front camera: pixel centres at integers, (0, 0)
// the top-left pixel, x right, y down. Column c covers x in [xLeft + c/s, xLeft + (c+1)/s].
struct PixelMapping {
  double pixelsPerMeter = 0;  // s [px/m]
  double xLeft = 0;           // [m] x at the left image edge
  double zTop = 0;            // [m] z at the top image edge
  int width = 0, height = 0;  // [px]
  double pixelX(double x) const { return (x - xLeft) * pixelsPerMeter - 0.5; }
  double pixelY(double z) const { return (zTop - z) * pixelsPerMeter - 0.5; }
  double worldX(double px) const { return xLeft + (px + 0.5) / pixelsPerMeter; }
  double worldZ(double py) const { return zTop - (py + 0.5) / pixelsPerMeter; }
};

// The window grid computePiv uses on an image of this size (same nx, ny, step, origin).
PivField pivWindowGrid(int width, int height, const PivOptions& options);

// Mobile particle positions by persistent id at one instant; zShift is added to z (the box
// position in the lab frame, 0 for a camera fixed to the box).
struct ParticleSnapshot {
  double time = 0;                 // [s]
  double zShift = 0;               // [m]
  std::vector<Vec3> position;      // [m] (max id + 1) box frame
  std::vector<double> radius;      // [m] (max id + 1), 0 = no mobile particle with this id
};
ParticleSnapshot takeSnapshot(const State& state, double zShift = 0);
void saveSnapshot(ArchiveWriter& out, const ParticleSnapshot& snapshot);  // checkpoint (sim/checkpoint.h)
void loadSnapshot(ArchiveReader& in, ParticleSnapshot& snapshot);

// Front: centre within one diameter of y = 0 (eqs. 3.4-3.5, the thesis's comparison); Depth: all;
// Visible: every particle weighted by the pixels of the window where the front camera sees its
// surface first (at snapshot a; mobile particles only, glued wall beads are not in the snapshot),
// i.e. the particle average of what the PIV images show, second-layer beads in gaps included.
enum class ParticleLayer { Front, Depth, Visible };

// One velocity field on the window grid in SI units; k = j * nx + i as in PivField.
struct VelocityGrid {
  int nx = 0, ny = 0;
  std::vector<double> px, py;    // [px] window centre in the image
  std::vector<double> x, z;      // [m] window centre, camera frame
  std::vector<double> vx, vz;    // [m/s] (flux fields: ε_s v [m/s])
  std::vector<double> weight;    // particles per window (instantaneous) or fields averaged
  std::vector<uint8_t> valid;
  size_t size() const { return vx.size(); }
};

// Where a particle is placed in the windows: halfway between the two snapshots (a motion over Δt),
// or at the first (b - a is a velocity at a, as for instantaneous samples).
enum class WindowChoice { Halfway, AtFirst };

// Eqs. 3.4-3.5 between two snapshots: the mean displacement / Δt of the particles whose centre
// lies in each window (the Front layer chosen at the same place); with flux, ε_s v (ε_s =
// particle volume / (window area · L_y)).
VelocityGrid particleField(const Model& model, const ParticleSnapshot& a, const ParticleSnapshot& b,
                           const PixelMapping& mapping, const PivField& grid, ParticleLayer layer,
                           bool flux = false, WindowChoice choice = WindowChoice::Halfway);

// A time-averaged PIV field (displacements in px over dt) in SI units on the same grid.
VelocityGrid pivVelocity(const PivField& field, const PixelMapping& mapping, double dt);

// Running time average of instantaneous fields, skipping invalid windows (§3.4.2).
class FieldAverage {
 public:
  void add(const VelocityGrid& field);
  void merge(const FieldAverage& other);  // as if other's fields had been added here
  VelocityGrid mean() const;  // weight = number of fields that contributed
  std::vector<double> meanWeight() const;  // mean instantaneous weight (particles per window)
  int fields() const { return fields_; }
  void save(ArchiveWriter& out) const;  // checkpoint (sim/checkpoint.h)
  void load(ArchiveReader& in);

 private:
  VelocityGrid sum_;
  std::vector<double> particles_;
  int fields_ = 0;
};

// a - b where both are valid.
VelocityGrid difference(const VelocityGrid& a, const VelocityGrid& b);

// The sampling noise of a time average from the averages of its two halves a and b: half the
// spatial RMS of a - b over the windows in mask valid in both (the halves differ by twice the
// noise of the whole); -1 when no window qualifies.
double splitHalfNoise(const VelocityGrid& a, const VelocityGrid& b, const std::vector<uint8_t>& mask);

// The sampling error of the spatial RMS (eq. 5.2) of a time average made of consecutive blocks of
// samples, by the delete-one-group jackknife (Efron & Stein 1981; the blocks are merged into
// `groups` runs of neighbouring blocks so that samples correlated in time stay in one group, as in
// Flyvbjerg & Petersen 1989). On the windows of mask valid in every leave-one-out average:
//   rms      the RMS of the whole average,
//   error    sqrt((G-1)/G sum_i (rms_(i) - mean rms_(.))^2), its standard error,
//   debiased G rms - (G-1) mean rms_(.), which removes the upward bias of a finite average
//            (|v + n|^2 averages to |v|^2 + |n|^2, the noise term falling as 1 / samples).
// All -1 (groups 0) with fewer than two blocks or no window left.
struct JackknifeRms {
  double rms = -1, error = -1, debiased = -1;
  int groups = 0, windows = 0;
};
JackknifeRms jackknifeRms(const std::vector<FieldAverage>& blocks, const std::vector<uint8_t>& mask, int groups);

// The sampling error of any statistic of such a time average, percentiles included (where the
// delete-one jackknife is inconsistent), by the delete-d jackknife with d = G/2 (Shao & Wu 1989):
// the statistic of every average of half of the `groups` groups, on the windows of mask valid in
// every group; error^2 = (G - d) / (d C(G, d)) sum_s (stat_s - mean stat)^2. Each half holds as
// many groups as the next, so the noise each statistic carries is the same in all of them (a
// bootstrap with replacement varies it with the repeats it draws, and reads high by that).
// groups is rounded down to an even number, at most 16; all -1 (groups 0) with fewer than two
// blocks or no window left.
struct SubsampleError {
  double value = -1, error = -1;  // the statistic of the whole average on those windows, its error
  int groups = 0, subsamples = 0, windows = 0;
};
using FieldStatistic = double (*)(const VelocityGrid& field, const std::vector<uint8_t>& mask);
SubsampleError deleteHalfJackknife(const std::vector<FieldAverage>& blocks, const std::vector<uint8_t>& mask, int groups,
                                   FieldStatistic statistic);
// statistics for it: the 10-90 % range of v_z (table 3.1) and the RMS of eq. 5.2
double vzRange(const VelocityGrid& field, const std::vector<uint8_t>& mask);
double fieldRms(const VelocityGrid& field, const std::vector<uint8_t>& mask);

// Windows of the bed interior (thesis §3.4.1: PIV fails near the walls and at the expanding top):
// centre at least `margin` [m] from the side walls x = 0 and x = L_x and from the plate z = 0
// (z = zPlate in the lab frame), and this window and the one
// `clearanceRows` rows above it holding at least `fill` times the largest mean front-layer
// particle count per window.
std::vector<uint8_t> interiorMask(const VelocityGrid& field, const std::vector<double>& particlesPerWindow,
                                  const Model& model, double margin, int clearanceRows, double fill = 0.75,
                                  double zPlate = 0);

// v_z against x of the window row nearest each height (fig. 3.19): "x,vz@<z>..." CSV.
void writeRadialProfilesCsv(const std::string& path, const VelocityGrid& field,
                            const std::vector<double>& heights);
// "px,py,x,z,vx,vz,weight,valid" rows, written atomically.
void writeVelocityGridCsv(const std::string& path, const VelocityGrid& field);

}  // namespace vibrobed::sim
