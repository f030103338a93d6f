// Colormaps for quantities on particles and gas fields, with the legend range they were drawn with.
#pragma once
#include <array>
#include <string>

namespace vibrobed::render {

enum class Colormap { Viridis, CoolWarm };  // sequential | diverging (v_z)

using Rgb = std::array<float, 3>;  // sRGB [0, 1]

// Colour at t in [0, 1] (clamped): piecewise linear through the map's control points.
Rgb colormap(Colormap map, double t);

// The range a quantity was mapped with, for the legend (value lo -> t = 0, hi -> t = 1).
struct LegendRange {
  bool visible = false;
  std::string label;  // e.g. "speed [m/s]"
  double lo = 0, hi = 1;
  Colormap map = Colormap::Viridis;
  double normalized(double value) const { return hi > lo ? (value - lo) / (hi - lo) : 0.5; }
};

}  // namespace vibrobed::render
