// Void depth and void collapse behind an intruder (thesis ch. 6 §6.4, tables 6.1-6.2, eq. 6.3).
#include "sim/analysis/void_collapse.h"

#include <algorithm>
#include <cmath>

namespace vibrobed::sim {

std::vector<double> columnSolidsFraction(const Model& model, const State& state, double xCentre, double width,
                                         double binHeight) {
  const int nBins = std::max(1, static_cast<int>(std::ceil(model.box.size.z / binHeight)));
  std::vector<double> v(nBins, 0.0);
  for (int i = 0; i < state.nParticles; ++i) {
    if (model.isIntruder(state.species[i])) continue;
    const Vec3& p = state.position[i];
    if (std::fabs(p.x - xCentre) >= 0.5 * width || p.z < 0) continue;
    const int k = static_cast<int>(p.z / binHeight);
    if (k >= nBins) continue;
    const double r = state.radius[i];
    v[k] += 4.0 / 3.0 * M_PI * r * r * r;
  }
  const double binVolume = width * model.box.size.y * binHeight;
  for (double& x : v) x /= binVolume;
  return v;
}

VoidState measureVoid(const std::vector<double>& f, double h, double intruderTop, double surface, double threshold) {
  VoidState s;
  s.below = intruderTop < surface;
  if (!s.below) return s;
  const int n = static_cast<int>(f.size());
  const int k0 = std::max(0, static_cast<int>(std::ceil(intruderTop / h - 1e-9)));
  s.cavityBottom = k0 * h;
  s.depth = surface - s.cavityBottom;
  int k = k0;
  while (k < n && f[k] < threshold) ++k;
  // the lid counts only with its top more than one bin below the surface
  if (k >= n || (k + 1) * h >= surface - h) {
    s.open = true;
    return s;
  }
  if (k > k0) {
    s.closed = true;
    s.lidZ = (k + 0.5) * h;
  }
  return s;
}

void VoidCollapseTracker::add(double t, double z, double radius, const VoidState& v) {
  times_.push_back(t);
  heights_.push_back(z);
  if (std::isnan(impactTime_) && z - radius <= surface_) impactTime_ = t;
  if (collapsed_) return;
  if (v.below) maxDepth_ = std::max(maxDepth_, v.depth);
  if (v.below && v.depth >= 2 * bin_) deepEnough_ = true;
  if (!deepEnough_ || !v.closed) {
    closedRun_ = 0;
    return;
  }
  if (closedRun_++ == 0) {
    firstClosedT_ = t;
    firstClosedLid_ = v.lidZ;
    return;
  }
  // two successive closed samples: the walls met at the first one
  collapsed_ = true;
  zc_ = surface_ - firstClosedLid_;
  tc_ = firstClosedT_ - impactTime_;
  // t_pass(z_c): the intruder centre crossed the lid height (linear between samples)
  for (size_t k = 1; k < times_.size(); ++k)
    if (heights_[k - 1] >= firstClosedLid_ && heights_[k] < firstClosedLid_) {
      const double a = (heights_[k - 1] - firstClosedLid_) / (heights_[k - 1] - heights_[k]);
      tClose_ = firstClosedT_ - (times_[k - 1] + a * (times_[k] - times_[k - 1]));
      break;
    }
}

void VoidCollapseTracker::save(ArchiveWriter& out) const {
  for (double v : {surface_, bin_, impactTime_, zc_, tc_, tClose_, maxDepth_, firstClosedT_, firstClosedLid_}) out.pod(v);
  out.pod(collapsed_);
  out.pod(deepEnough_);
  out.pod(closedRun_);
  out.vec(times_);
  out.vec(heights_);
}

void VoidCollapseTracker::load(ArchiveReader& in) {
  for (double* v : {&surface_, &bin_, &impactTime_, &zc_, &tc_, &tClose_, &maxDepth_, &firstClosedT_, &firstClosedLid_}) in.pod(*v);
  in.pod(collapsed_);
  in.pod(deepEnough_);
  in.pod(closedRun_);
  in.vec(times_);
  in.vec(heights_);
}

}  // namespace vibrobed::sim
