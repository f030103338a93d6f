// A small frictional bronze/glass bed in air (2-D gas) for the checkpoint and saved-state tests:
// gas, tangential springs and the vibration all carry over a save.
#pragma once
#include <string>

namespace vibrobed::test {

inline std::string frictionalBedInAir(const std::string& name, const std::string& settleTime) {
  return "[scene]\nname = \"" + name + "\"\n" + R"(
[box]
size = [1.1e-3, 0.65e-3, 4e-3]
[[species]]
name = "bronze"
density = 8900
radius = 55e-6
radius_sigma = 5e-6
count = 100
[[species]]
name = "glass"
density = 2525
radius = 55e-6
radius_sigma = 5e-6
count = 300
[contact]
friction = 0.2
[vibration]
frequency = 55
gamma = 4
[gas]
pressure = 101325
cells = [4, 1, 12]
time_step = 2.5e-5
[packing]
settle_time = )" + settleTime + R"(
[time]
end = 0.03
)";
}

}  // namespace vibrobed::test
