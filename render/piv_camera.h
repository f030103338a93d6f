// The PIV camera (thesis ch. 3 §3.2-3.3): an orthographic front view of the bed with light glass,
// a fraction of dark tracer beads and a dark background, rendered to 8-bit grey images whose
// pixel mapping the particle-average fields share (sim/analysis/particle_field.h).
#pragma once
#include <memory>

#include "render/camera.h"
#include "render/draw_list.h"
#include "render/gl_context.h"
#include "render/renderer.h"
#include "sim/analysis/image.h"
#include "sim/analysis/particle_field.h"

namespace vibrobed::render {

struct PivCameraOptions {
  double pixelsPerDiameter = 8;  // [px] per mean diameter of the first species (~8 in the thesis)
  bool labFrame = false;         // false: camera fixed to the box (box frame)
  float darkFraction = 0.25f;    // dark beads per species [-], chosen from the particle id
  int supersample = 4;           // rendered at this many times the size and box-averaged (anti-aliasing)
};

struct PivCamera {
  sim::PixelMapping mapping;     // image <-> camera frame, x in [0, L_x], z from 0 up the box
  ViewOptions view;
  Camera camera;
};

// Image size from L_x and L_z (+ 2 A in the lab frame) at the requested pixel scale.
PivCamera makePivCamera(const sim::Model& model, const PivCameraOptions& options);
// buildDrawList with the tracer colours, framed exactly on the mapping's rectangle.
DrawList buildPivDrawList(const sim::Model& model, const sim::State& state, const PivCamera& camera);
// Rec. 601 luma of an RGBA image, averaged over factor x factor pixel blocks.
sim::GreyImage toGrey(const RgbaImage& image, int factor = 1);

// An OSMesa context and renderer sized for the PIV camera.
class PivImager {
 public:
  PivImager(const sim::Model& model, const PivCameraOptions& options);  // throws when OSMesa fails
  sim::GreyImage render(const sim::Model& model, const sim::State& state);
  const PivCamera& camera() const { return camera_; }

 private:
  PivCamera camera_;
  int supersample_ = 1;
  OsmesaContext context_;
  std::unique_ptr<Renderer> renderer_;
};

}  // namespace vibrobed::render
