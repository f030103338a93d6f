// Two-way gas-particle coupling (thesis eqs. 2.11, 2.29, 2.42-2.43): drag and -V grad p on the
// particles, the reaction on the staggered faces with the same volume weights.
#pragma once
#include "sim/model.h"
#include "sim/state.h"
#include "sim/workspace.h"

namespace vibrobed::sim {

// Once per DT, before solveGas: per particle the drag coefficient c'_i from the local eps, rho,
// u and v_i (closure of model.gas), and on every solved face beta_f = sum W c' / V and
// betaVelocity_f = sum W c' v / V, which solveGas treats implicitly in u.
void mapDragToGrid(const Model& model, State& state, Workspace& work);

// Every particle sub-step: adds F_d = c'_i (u_i - v_i) and -V_i grad p_i, both held over the
// gas step, to state.force of each mobile particle (invMass > 0). See drag.cpp for the scheme.
void addDragForces(const Model& model, State& state, Workspace& work);

// Particle frame -> lab frame (eqs. 2.22-2.23): z + z_box(t), v_z + v_box(t) when the bottom plate
// moves, z + A when it is fixed (sim/particle_frame.h), for the exchange with a lab-frame gas.
void toLabFrame(const Model& model, double t, std::vector<Vec3>& position, std::vector<Vec3>& velocity);

// Allocates the gas fields, eps from the particles, hydrostatic p, drag coefficients. Call after
// the particles exist (compileScene). No-op when the gas is disabled.
void initGasState(const Model& model, State& state);

}  // namespace vibrobed::sim
