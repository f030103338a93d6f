// Pictures of PIV results shared by `vibrobed piv` and `vibrobed run --piv`: arrows over the
// first image and the mosaic of every window's correlation plane (thesis figs. 3.1, 3.4-3.7).
#pragma once
#include <string>

#include "sim/analysis/piv.h"

namespace vibrobed::app {

// Arrows over image A (outliers red), scaled so the longest valid vector spans 1.5 window steps
// at most; returns the drawing gain.
double drawVectors(const std::string& path, const sim::GreyImage& a, const sim::PivField& f);
// Every window's final-pass correlation plane in the window grid, each tile scaled to its peak.
void drawMosaic(const std::string& path, const sim::GreyImage& a, const sim::GreyImage& b,
                const sim::PivField& f, const sim::PivOptions& o);

}  // namespace vibrobed::app
