// Runtime checks after every gas step: NaN, overlap above the limit, particles escaping the box,
// speeds no vibrated bed can reach (energy blow-up), gas mass of a closed box.
#include "sim/check.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sim/errors.h"
#include "sim/gas/flow_solver.h"
#include "sim/particle_frame.h"

namespace vibrobed::sim {

namespace {
// no "nan" or "inf" in a diagnosis: it goes into summary.json
std::string particleWhere(const State& s, int i) {
  std::ostringstream o;
  const Vec3& x = s.position[i];
  o << "particle " << s.id[i];
  if (std::isfinite(x.x + x.y + x.z)) o << " at (" << x.x << ", " << x.y << ", " << x.z << ") m";
  else o << " at a non-finite position";
  return o.str();
}
// the pair with the largest overlap / d, found only when the check has failed
std::string worstContact(const State& s, const Workspace& work) {
  const NeighborList& nl = work.neighbors;
  double worst = -1;
  int wi = -1, wj = -1;
  for (int i = 0; i + 1 < static_cast<int>(nl.start.size()); ++i)
    for (int k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const int j = nl.partner[k];
      const double r = (s.radius[i] + s.radius[j] - norm(s.position[j] - s.position[i])) / (2 * std::min(s.radius[i], s.radius[j]));
      if (r > worst) worst = r, wi = i, wj = j;
    }
  if (wi < 0) return "a wall contact";
  std::ostringstream o;
  o << particleWhere(s, wi) << " and particle " << s.id[wj];
  return o.str();
}

bool closedGasBox(const GasModel& gas) {
  for (const GasFaceCondition& c : gas.boundary)
    if (c.type == GasBoundary::Inflow || c.type == GasBoundary::Pressure) return false;
  return true;
}

}  // namespace

void checkState(const Model& model, const State& state, const Workspace& work) {
  // a closed box keeps its gas mass to round-off (flow_solver.cpp step 3); a drift means a bug or NaN
  if (model.gas.enabled && closedGasBox(model.gas) && state.gas.initialMass > 0) {
    const double change = gasMass(model, state) / state.gas.initialMass - 1;
    if (!(std::fabs(change) <= kGasMassTolerance)) {
      std::ostringstream o;
      o << "gas mass of the closed box changed by " << change << " (limit " << kGasMassTolerance << ")";
      throw Instability("gas_mass", "the whole box", state.time, o.str());
    }
  }
  // the peak since the last check: an overlap between two checks is not missed
  const double overlap = std::max(work.maxOverlapRatio, work.peakOverlapRatio);
  if (overlap > model.maxOverlapLimit) {
    std::ostringstream o;
    o << "max overlap " << overlap << " d exceeds the limit " << model.maxOverlapLimit
      << " d (stiffer springs or a smaller time step needed)";
    const std::string where = work.maxOverlapRatio > model.maxOverlapLimit
                                  ? worstContact(state, work)
                                  : "a contact between the last two checks (separated since; worst now: " + worstContact(state, work) + ")";
    throw Instability("overlap", where, state.time, o.str());
  }
  const double vMax = work.speedLimit;
  std::vector<double> offset;  // the planes where they are now (moving planes: sim/particle_frame.h)
  for (const Plane& p : model.planes) offset.push_back(planeOffsetAt(model, p, state.time));
  for (int i = 0; i < state.nParticles; ++i) {
    const Vec3& x = state.position[i];
    const Vec3& v = state.velocity[i];
    if (!std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z))
      throw Instability("finite", particleWhere(state, i), state.time, "position or velocity is not finite");
    if (norm2(v) > vMax * vMax) {
      std::ostringstream o;
      o << "speed " << norm(v) << " m/s exceeds the bound " << vMax << " m/s (energy blow-up)";
      throw Instability("energy", particleWhere(state, i), state.time, o.str());
    }
    for (size_t k = 0; k < model.planes.size(); ++k)
      if (dot(model.planes[k].normal, x) - offset[k] < -state.radius[i])
        throw Instability("escape", particleWhere(state, i), state.time, "particle passed through wall " + model.planes[k].name);
  }
}

}  // namespace vibrobed::sim
