// The PIV camera: exact pixel framing of the front view, tracer shading, grey read-back.
#include "render/piv_camera.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/vibration.h"

namespace vibrobed::render {

PivCamera makePivCamera(const sim::Model& model, const PivCameraOptions& o) {
  if (o.pixelsPerDiameter <= 0) throw std::invalid_argument("piv camera: pixels per diameter must be > 0");
  PivCamera c;
  const double diameter = 2 * model.species.at(0).radius;
  sim::PixelMapping& m = c.mapping;
  m.pixelsPerMeter = o.pixelsPerDiameter / diameter;
  const double height = model.box.size.z + (o.labFrame ? 2 * model.vibration.amplitude : 0.0);
  m.width = int(std::ceil(model.box.size.x * m.pixelsPerMeter - 1e-6));
  m.height = int(std::ceil(height * m.pixelsPerMeter - 1e-6));
  if (m.width > 8192 || m.height > 8192) throw std::invalid_argument("piv camera: image larger than 8192 px");
  m.xLeft = 0;
  m.zTop = m.height / m.pixelsPerMeter;  // the image's lower edge is the plate (box frame) or its lowest point
  c.view.color = ColorMode::Tracers;
  c.view.walls = false;
  c.view.boxFrame = !o.labFrame;
  c.view.darkFraction.fill(o.darkFraction);
  c.camera.mode = CameraMode::Front;
  c.camera.margin = 0;
  return c;
}

DrawList buildPivDrawList(const sim::Model& model, const sim::State& state, const PivCamera& c) {
  DrawList list = buildDrawList(model, state, c.view);
  const sim::PixelMapping& m = c.mapping;
  list.boundsLo = {float(m.xLeft), 0.f, float(m.zTop - m.height / m.pixelsPerMeter)};
  list.boundsHi = {float(m.xLeft + m.width / m.pixelsPerMeter), float(model.box.size.y), float(m.zTop)};
  return list;
}

sim::GreyImage toGrey(const RgbaImage& image, int factor) {
  sim::GreyImage g(image.width / factor, image.height / factor);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      double sum = 0;
      for (int v = 0; v < factor; ++v)
        for (int u = 0; u < factor; ++u) {
          const std::uint8_t* c = image.at(x * factor + u, y * factor + v);
          sum += 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2];
        }
      g.at(x, y) = std::uint8_t(std::lround(sum / (factor * factor)));
    }
  return g;
}

PivImager::PivImager(const sim::Model& model, const PivCameraOptions& options)
    : camera_(makePivCamera(model, options)),
      supersample_(std::max(1, options.supersample)),
      context_(camera_.mapping.width * supersample_, camera_.mapping.height * supersample_) {
  context_.makeCurrent();
  renderer_ = std::make_unique<Renderer>();
  renderer_->style.background = {0.03f, 0.03f, 0.03f};
  renderer_->style.legendBar = false;
}

sim::GreyImage PivImager::render(const sim::Model& model, const sim::State& state) {
  context_.makeCurrent();
  renderer_->draw(buildPivDrawList(model, state, camera_), camera_.camera, camera_.mapping.width * supersample_,
                  camera_.mapping.height * supersample_);
  return toGrey(context_.read(), supersample_);
}

}  // namespace vibrobed::render
