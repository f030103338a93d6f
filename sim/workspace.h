// Data that can always be rebuilt from Model + State (STYLE.md §1): cell and neighbor lists,
// tangential-spring history attached to the list, per-thread force buffers, solver scratch.
#pragma once
#include <cstdint>
#include <vector>

#include "sim/dem/integrate_wide.h"
#include "sim/gas/gas_workspace.h"
#include "sim/profile.h"
#include "sim/vec3.h"

namespace vibrobed::sim {

// the wall planes at the current step, in the particle frame (sim/particle_frame.h)
struct PlaneMotions {
  std::vector<double> offset;   // [m] (planes)
  std::vector<Vec3> velocity;   // [m/s] (planes)
};

// Half Verlet list in CSR form: owner i holds partners j > i, ascending (eq. 2.21).
struct NeighborList {
  std::vector<std::int32_t> start;    // (nParticles + 1) offsets into partner
  std::vector<std::int32_t> partner;  // (nEntries) j
  std::vector<std::int32_t> owner;    // (nEntries) i, for the AVX-512 touching pass only (else empty)
  std::vector<double> touchDistance2; // (nEntries) (R_i + R_j)^2 [m^2], for the same pass (else empty)
  std::vector<Vec3> history;          // tangential spring xi [m] (nEntries), empty when mu == 0
  std::vector<std::uint8_t> touched;  // (nEntries, with history) 1: touched at the last contact pass or
                                      // carries a spring over the rebuild; history != 0 only where 1
  std::vector<double> sqrtReducedMass;  // sqrt(m_eff) [sqrt(kg)] (nEntries), eq. 2.9, set at build
  std::vector<Vec3> positionAtBuild;  // [m] (nParticles) for the half-skin rebuild criterion
  std::vector<int> threadBegin;       // owner ranges per thread, balanced on entries (nThreads + 1)
  long long builds = 0;
  bool valid = false;
  // displacements since the build, measured by the last integration: pairs only see relative
  // motion, so the lists stay valid while every displacement is within skin/2 of the centre of
  // their bounding box (a bed moving as a whole does not force rebuilds)
  double pairDisplacement2 = 0;          // [m^2] bound on |d - c|^2 for all d = x - positionAtBuild (one c)
  bool displacementFresh = false;        // pairDisplacement2 and walls.maxDisplacement2 are up to date
};

// Particles near a plane: candidate wall contacts, with their tangential history.
struct WallList {
  std::vector<Vec3> positionAtBuild;   // [m] (nParticles) walls are fixed: absolute displacement counts
  double maxDisplacement2 = 0;         // [m^2] since the wall-list build, by the last integration
  long long builds = 0;
  std::vector<std::int32_t> particle;  // (nEntries)
  std::vector<std::int32_t> plane;     // (nEntries)
  std::vector<double> sqrtMass;        // sqrt(m) [sqrt(kg)] (nEntries): m_eff of a wall contact, eq. 2.10
  std::vector<Vec3> history;           // [m] (nEntries), empty when mu == 0
  std::vector<std::uint8_t> touched;   // (nEntries, with history) as NeighborList::touched
  std::vector<std::int32_t> touching;  // scratch of the wall pass: the entries in contact this step
};

// The intruder's partners (Model::intruder), found through the cell grid over the cells its sphere
// covers; rebuilt with the pair list and whenever it moved more than moveSkin since.
struct IntruderList {
  int index = -1;                      // current particle index of the intruder, -1 = none
  std::vector<std::int32_t> partner;   // (nEntries) ascending
  std::vector<Vec3> history;           // tangential spring xi [m] (nEntries), empty when mu == 0
  std::vector<Vec3> wallHistory;       // [m] (planes) the intruder's wall springs
  Vec3 positionAtBuild;                // [m]
  double reach = 0;                    // [m] partners within R + r_j + reach at the build
  long long builds = 0;
  bool valid = false;
};

struct CellGrid {
  int nx = 0, ny = 0, nz = 0;
  double cellSize = 0;                 // [m] >= 2 R_max + skin
  Vec3 origin;                         // [m]
  std::vector<std::int32_t> cellStart; // (nCells + 1)
  std::vector<std::int32_t> items;     // particle indices sorted by cell
  std::vector<std::int32_t> cellOf;    // (nParticles)
};

// One thread's touching pairs of the last contact pass (sim/dem/contacts.cpp), reused every step.
struct ContactScratch {
  std::vector<std::int32_t> entry;  // neighbor-list entry k of each touching pair, ascending
  std::vector<std::int32_t> owner;  // its owner i
};

struct Workspace {
  NeighborList neighbors;
  WallList walls;
  CellGrid cells;
  IntruderList intruder;
  int nThreads = 1;
  std::vector<std::vector<Vec3>> threadForce;   // per-thread force accumulators (nThreads x nParticles)
  std::vector<std::vector<Vec3>> threadTorque;
  std::vector<ContactScratch> contactScratch;   // (nThreads)
  std::vector<Vec3> planeForce;                 // [N] force of the particles on each plane, last pass
  std::vector<double> wallPlanes;               // the planes for the AVX-512 wall pass (kWallPlaneStride per plane)
  std::vector<Vec3> threadPlaneForce;           // per-thread plane forces of the wall pass (nThreads x rows)
  std::vector<double> threadRatio;              // per-thread max overlap / d of a contact or wall pass
  std::vector<WideBounds> threadBounds;         // per-thread displacement bounds of the AVX-512 integration
  std::vector<std::vector<std::int32_t>> buildPartners, buildCounts;  // per-thread scratch of the pair-list build
  std::vector<int> buildChunks;                 // (nThreads + 1) owner chunks of the pair-list build
  std::vector<std::int32_t> previousStart, previousPartner;  // the list before a rebuild without re-sort
  std::vector<Vec3> previousHistory;            // (its springs, carried owner by owner)
  PlaneMotions planeMotion;                     // moving planes only (Model::movingPlanes): this step's
  double speedLimit = 0;                        // [m/s] checkState's energy blow-up bound, set by prepareWorkspace
  bool forcesValid = false;                     // velocity Verlet: force holds F(t)
  bool wideContacts = false;                    // pair pass 2 in AVX-512 lanes (sim/dem/contacts_wide.h), set by prepareWorkspace
  double maxOverlapRatio = 0;                   // max delta / d of the last contact pass [-]
  double peakOverlapRatio = 0;                  // max delta / d since the last checkState in step() [-]
  Profile profile;
  GasWorkspace gas;                             // gas solver scratch (empty when the gas is off)
};

}  // namespace vibrobed::sim
