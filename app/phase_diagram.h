// The sweep's phase diagram: one symbol per point by segregation class, axes f and Gamma
// (thesis fig. 4.1: triangles bronze on top, squares sandwich, asterisks no segregation).
#pragma once
#include <string>
#include <vector>

namespace vibrobed::app {

struct DiagramPoint {
  double frequency = 0;   // f [Hz]
  double gamma = 0;       // Gamma [-], eq. 2.24
  std::string label;      // "top" | "middle" | "bottom" | "mixed" | "refused" (by the guard) | "unstable" | anything else: not classified
};

// Writes a PNG (atomically); throws std::runtime_error when it cannot.
void writePhaseDiagram(const std::string& path, const std::vector<DiagramPoint>& points, const std::string& title);

}  // namespace vibrobed::app
