// Particle image velocimetry (thesis chapter 3 §3.2, chapter 5 §5.4): mean-subtracted FFT
// cross-correlation (eq. 3.1) with zero padding and in-plane-loss correction, Gaussian sub-pixel
// peak fit, multi-pass symmetric window shifting, normalised median test, time averaging.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/analysis/image.h"

namespace vibrobed::sim {

// How passes after the first place the window pair: by the previous pass's integer displacement
// (symmetric), by its sub-pixel value at the window centre (B-spline image interpolation), or by
// the previous field interpolated over the window (deformation, for strong gradients).
enum class WindowShift { Integer, SubPixel, Deform };

// Sub-pixel estimate of the correlation peak: the 3-point Gaussian fit (the thesis's, §3.2.2), or
// the centroid of the plane over a square of half-width centroidRadius that is moved until it is
// centred on its own centroid. The fit finds the maximum of the plane; for the cone-shaped peaks of
// hard-edged particle images with a spread of displacements in the window that is their median,
// while the self-centred centroid is their (image-weighted) mean, which eqs. 3.4-3.5 average.
// Gaussian2D fits a 2-D Gaussian to the 3 x 3 neighbourhood by least squares on ln R (Nobach &
// Honkanen 2005): the separable 3-point fits read along the row and column through the integer
// peak, so a peak whose axes are tilted (the lit spheres of render/) couples the shift in one
// direction into the estimate of the other; the 2-D fit has a cross term and does not.
enum class PeakFit { Gaussian, Gaussian2D, Centroid };

struct PivOptions {
  int windowSize = 32;             // N [px], interrogation window N x N, power of two in [16, 128]
  double overlap = 0.75;           // fraction of N shared by neighbouring windows, [0, 1)
  int passes = 2;                  // >= 1; pass k > 1 shifts the windows by pass k-1's result
  int backgroundThreshold = -1;    // [grey] pixels below it are set to 0 before correlating; -1 off
  bool overlapCorrection = true;   // divide R(s) by the overlap area (N-|sx|)(N-|sy|) (§3.2.2)
  double medianThreshold = 2.0;    // normalised median test threshold (Westerweel), <= 0 off
  double medianEpsilon = 0.1;      // [px] noise level in the normalised median test
  bool replaceOutliers = false;    // replace flagged vectors of the final pass by the median
  WindowShift windowShift = WindowShift::Integer;  // placement of the windows in passes > 1
  PeakFit peakFit = PeakFit::Gaussian;  // sub-pixel peak estimate of every pass
  double centroidRadius = 2.5;          // [px] half-width of the centroid square, [1, N/4]
};

// One vector field on the window grid, index k = j * nx + i (i along x, j along y).
struct PivField {
  int nx = 0, ny = 0;
  int windowSize = 0;               // N [px]
  int step = 0;                     // [px] distance between neighbouring window origins
  int originX = 0, originY = 0;     // [px] top-left pixel of window (0, 0) before shifting
  std::vector<double> x, y;         // [px] centre of the window pair (pixel centres at integers)
  std::vector<double> dx, dy;       // [px] displacement from image A to image B
  std::vector<uint8_t> valid;       // 1 = passed the median test of the final pass
  std::vector<double> snr;          // peak ratio: highest over second-highest correlation peak
  std::vector<double> peak;         // normalised correlation at the peak (about -1..1)
  std::vector<int> shiftX, shiftY;  // [px] integer offset of window B from window A, final pass
  std::vector<double> predictX, predictY;  // [px] predictor of the final pass (SubPixel, Deform)

  int index(int i, int j) const { return j * nx + i; }
  size_t size() const { return size_t(nx) * ny; }
  void resize(int nx_, int ny_);
};

// Correlation plane of one window, displacements s in [-N/2, N/2]^2 around the window shift.
struct CorrelationPlane {
  int radius = 0;        // N/2; the plane is (2 radius + 1)^2, index (sy + r) * (2r + 1) + (sx + r)
  FloatImage values;     // normalised correlation
  double peakX = 0, peakY = 0;  // [px] sub-pixel peak relative to the plane centre (residual)
  int shiftX = 0, shiftY = 0;   // [px] window offset B - A used
};

// Throws std::invalid_argument with a readable message for unusable inputs or options.
void checkPivInput(const GreyImage& a, const GreyImage& b, const PivOptions& options);

// Runs all passes and the final median test on the image pair A -> B. Deterministic for any
// number of OpenMP threads.
PivField computePiv(const GreyImage& a, const GreyImage& b, const PivOptions& options);

// The final-pass correlation planes of the windows with the given indices (k = j * nx + i) of a
// field computed from the same images with the same options; std::invalid_argument if out of range.
std::vector<CorrelationPlane> correlationPlanes(const GreyImage& a, const GreyImage& b,
                                                const PivField& field, const PivOptions& options,
                                                const std::vector<int>& windows);

// Normalised median test over the 3 x 3 neighbourhood (Westerweel & Scarano 2005); neighbours
// missing at the border are extrapolated linearly from inside, so a linear field passes everywhere. Sets valid and returns the number of flagged vectors.
int applyMedianTest(PivField& field, double threshold, double epsilon);
// Replaces every invalid vector by the median of its valid (or extrapolated) 3 x 3 neighbours;
// the vector stays marked invalid.
void replaceInvalid(PivField& field);

// Time average of fields on the same grid, skipping invalid vectors (§3.4.2); a vector is valid
// if at least one field contributed. snr holds the number of contributing fields.
PivField averageFields(const std::vector<PivField>& fields);

}  // namespace vibrobed::sim
