// The renderer's view of the gas fields: a GasGrid over State::gas with lab-frame cell velocities.
#pragma once
#include <vector>

#include "render/draw_list.h"

namespace vibrobed::render {

// Holds the cell-centred lab-frame velocities; grid() is valid until the next update().
class GasView {
 public:
  // refreshes from the state; returns nullptr when the scene has no gas (vacuum)
  const GasGrid* update(const sim::Model& model, const sim::State& state);

 private:
  GasGrid grid_;
  std::vector<sim::Vec3> velocity_;
};

}  // namespace vibrobed::render
