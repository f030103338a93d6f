// Evolving gas fields on the staggered grid (thesis fig. 2.3). Empty when the gas is disabled.
#pragma once
#include <vector>

namespace vibrobed::sim {

struct GasState {
  std::vector<double> voidFraction;  // epsilon [-] (cells) computeVoidFraction
  std::vector<double> pressure;      // p [Pa] (cells) solveGas
};

}  // namespace vibrobed::sim
