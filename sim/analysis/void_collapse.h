// The void behind an intruder and its collapse (thesis ch. 6, table 6.2): the solids fraction in
// a column of bins along the intruder's path, the cavity above it, the depth z_c where it pinches off.
#pragma once
#include <vector>

#include "sim/archive.h"
#include "sim/model.h"
#include "sim/state.h"

namespace vibrobed::sim {

// Solids fraction of bins [k h, (k+1) h) of the column |x - xCentre| < width / 2 (full depth),
// each bed particle's volume counted in the bin of its centre; the intruder is left out.
std::vector<double> columnSolidsFraction(const Model& model, const State& state, double xCentre, double width,
                                         double binHeight);

// The void in one column profile. Bins with a solids fraction below `threshold` are empty. The
// cavity is the run of empty bins from the first bin wholly above the intruder's top upward; its
// lid is the first filled bin above it. The channel is open when the run reaches the bed surface
// (a lid with its top within one bin of the surface or above does not count: crater rim, splash).
struct VoidState {
  bool below = false;        // the intruder's top is below the surface
  bool open = false;         // empty from the intruder up to the surface
  bool closed = false;       // a lid below the surface with at least one empty bin under it
  double cavityBottom = 0;   // [m] lower edge of the first bin above the intruder
  double lidZ = 0;           // [m] centre of the lid bin (closed only)
  double depth = 0;          // [m] surface - cavityBottom: depth of the void (0 when not below)
};
VoidState measureVoid(const std::vector<double>& fraction, double binHeight, double intruderTop, double surface,
                      double threshold);

// Follows the void over the samples of a run and records the first collapse: two successive
// closed samples after the void reached two bins deep. z_c = surface - lid, t_c from the impact.
class VoidCollapseTracker {
 public:
  VoidCollapseTracker(double surface, double binHeight) : surface_(surface), bin_(binHeight) {}
  // t [s], intruder centre z and bottom-of-sphere contact with the surface decide t_impact
  void add(double t, double intruderZ, double intruderRadius, const VoidState& v);
  bool collapsed() const { return collapsed_; }
  double impactTime() const { return impactTime_; }   // [s] intruder bottom reached the surface (NaN: never)
  double collapseDepth() const { return zc_; }        // z_c [m] below the surface
  double collapseTime() const { return tc_; }         // [s] since the impact
  double closeTime() const { return tClose_; }        // t_c,close [s]: since the intruder centre passed z_c (eq. 6.3)
  double maxVoidDepth() const { return maxDepth_; }   // [m]
  void save(ArchiveWriter& out) const;                // checkpoint (sim/checkpoint.h)
  void load(ArchiveReader& in);

 private:
  double surface_, bin_;
  double impactTime_ = 0.0 / 0.0, zc_ = 0.0 / 0.0, tc_ = 0.0 / 0.0, tClose_ = 0.0 / 0.0, maxDepth_ = 0;
  bool collapsed_ = false, deepEnough_ = false;
  int closedRun_ = 0;
  double firstClosedT_ = 0, firstClosedLid_ = 0;
  std::vector<double> times_, heights_;  // intruder centre trajectory, for t_pass(z)
};

}  // namespace vibrobed::sim
