// Synthetic PIV image pairs with known displacements (VALIDATION.md §5, V1 and V2): Gaussian
// particle images of 2-3 px and 8 px, a dense two-tone bead mode; the error statistics against the
// known field. Shared by tests/sim/piv_test.cpp and `vibrobed bench piv`.
#pragma once
#include <functional>

#include "sim/analysis/image.h"
#include "sim/analysis/piv.h"

namespace vibrobed::sim {

// the displacement field u(x, y) [px] from image A to image B
using Displacement = std::function<void(double x, double y, double* u, double* v)>;

enum class Seeding { Small, Large, Beads };  // 2-3 px particles, 8 px particles, dense beads

const char* seedingName(Seeding s);

struct SyntheticPair {
  GreyImage a, b;
};

// image A has each tracer at p - u(p)/2, image B at p + u(p)/2; reproducible for a seed
SyntheticPair makeSyntheticPair(Seeding seeding, int w, int h, const Displacement& u, unsigned seed);
Displacement uniformDisplacement(double dx, double dy);

struct PivErrorStats {
  int vectors = 0, outliers = 0;
  double rms = 0, biasX = 0, biasY = 0;  // over inliers (error <= 0.5 px) [px]
  double outlierFraction() const { return vectors ? double(outliers) / vectors : 0; }
};

// adds the vectors of f against u (sq: running sum of squared inlier errors); finish divides
void accumulatePivErrors(const PivField& f, const Displacement& u, PivErrorStats& s, double& sq);
void finishPivErrors(PivErrorStats& s, double sq);

}  // namespace vibrobed::sim
