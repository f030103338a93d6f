// Cross-correlation of one pair of interrogation windows by FFT (thesis eq. 3.1, §3.2.2): zero
// padding to 2N x 2N so the correlation is linear, normalisation by the overlap area.
#pragma once
#include <vector>

namespace vibrobed::sim {

// Precomputed plans and buffers for N x N windows; one per thread, no allocation per call.
class CorrelationKernel {
 public:
  explicit CorrelationKernel(int windowSize);
  int windowSize() const { return n_; }
  int radius() const { return n_ / 2; }
  int planeWidth() const { return n_ + 1; }  // displacements -N/2 .. N/2 per axis

  // a and b are mean-subtracted N x N windows (row-major) with Euclidean norms normA, normB.
  // Writes the normalised correlation rho(s) = R(s) / (|a| |b|), times N^2 / ((N-|sx|)(N-|sy|))
  // with the overlap correction, for s in [-N/2, N/2]^2 into plane (planeWidth()^2, row sy).
  void correlate(const float* a, const float* b, float normA, float normB, bool overlapCorrection,
                 float* plane);

 private:
  int n_, m_;
  std::vector<float> twRe_, twIm_;  // exp(-2 pi i k / M), k < M / 2
  std::vector<int> negative_;       // bit-reversed position of frequency -k, given that of k
  std::vector<float> re_, im_, re2_, im2_;  // (M * M) work planes
  std::vector<float> areaFactor_;   // N^2 / overlap area over the plane (planeWidth()^2)
};

}  // namespace vibrobed::sim
