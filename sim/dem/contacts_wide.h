// The pair contacts eight at a time in AVX-512 lanes (sim/dem/contacts_avx512.cpp), chosen at run
// time when the CPU has AVX-512F and DQ: the touching test over the list entries (pass 1) and the
// contact law on the touching pairs (pass 2). Pass 2 applies the one law of
// sim/dem/contact_law.h with the same IEEE operations in the same order as the two-lane pass of
// sim/dem/contacts.cpp (no fused multiply-add), and sums the forces contact by contact in list
// order, so the forces are bit-identical to the two-lane pass.
//
// The interface is raw arrays: the AVX-512 translation unit uses no inline function shared with
// the rest of the library (the linker could otherwise keep its AVX-512 copy for everyone).
#pragma once
#include <cstdint>

#include "sim/model.h"

namespace vibrobed::sim {

struct PairPassArrays {
  const double* position;         // (x, y, z) per particle
  const double* velocity;
  const double* angularVelocity;
  const double* radius;
  const std::int32_t* species;
  const std::int32_t* partner;     // neighbor list: partner j of entry k
  const double* sqrtReducedMass;   // per entry
  double* history;                 // (x, y, z) per entry; null without tangential history
  const std::int32_t* entry;       // the touching entries of pass 1, ascending
  const std::int32_t* owner;       // their owners i
  int nTouch = 0;
  double dt = 0;
  int nSpecies = 1;
  const PairParameters* pairs;     // nSpecies x nSpecies
  bool onePair = false;            // every species pair has the same parameters
  double* force;                   // (x, y, z) per particle, accumulated
  double* torque;
};

// Pass 1 over the list entries [begin, end): which pairs touch (|x_j - x_i| < R_i + R_j, the same
// test in the same IEEE operations as the scalar pass). Writes their entries and owners, ascending,
// to entry / ownerOut (room for end - begin + 16), updates touched and releases the springs of
// broken contacts as the scalar pass does; returns how many touch.
struct TouchPassArrays {
  const double* position;       // (x, y, z) per particle
  const std::int32_t* partner;  // per entry
  const std::int32_t* owner;    // per entry (NeighborList::owner)
  const double* touchDistance2; // per entry (NeighborList::touchDistance2)
  std::uint8_t* touched;        // per entry; null without tangential history
  double* history;              // (x, y, z) per entry; null without tangential history
  int begin = 0, end = 0;
  std::int32_t* entry;          // out
  std::int32_t* ownerOut;       // out
};
int touchPassAvx512(const TouchPassArrays& a);

// The wall contacts (eq. 2.10) of entries [begin, end) of the wall list, both passes eight at a
// time, as wallLoop in sim/dem/contacts.cpp: the same touching test, the same law on the touching
// entries, and the forces added particle by particle in list order. Returns the largest overlap / d.
struct WallPassArrays {
  const double* position;         // (x, y, z) per particle
  const double* velocity;
  const double* angularVelocity;
  const double* radius;
  const std::int32_t* species;
  const std::int32_t* particle;   // wall list, per entry
  const std::int32_t* plane;
  const double* sqrtMass;
  std::uint8_t* touched;          // per entry; null without tangential history
  double* history;                // (x, y, z) per entry; null without tangential history
  std::int32_t* touching;         // scratch from begin: room for end - begin entries
  int begin = 0, end = 0;
  const double* planes;           // per plane: normal (x, y, z), offset, velocity (x, y, z), 0
  bool moving = false;            // the planes' velocities enter the relative velocity
  const PairParameters* wallPairs;  // per species
  bool onePair = false;           // every species has the same wall parameters
  double dt = 0;
  double* force;                  // (x, y, z) per particle, accumulated
  double* torque;
  double* planeForce;             // (x, y, z) per plane, accumulated
};
double wallPassAvx512(const WallPassArrays& a);
constexpr int kWallPlaneStride = 8;  // doubles per plane in WallPassArrays::planes

// true when this CPU runs the AVX-512 pass and VIBROBED_SIMD is not "sse2"
bool wideContactsAvailable();
// the AVX-512 pass; returns the largest overlap / d of the contacts
double pairPassAvx512(const PairPassArrays& a);

}  // namespace vibrobed::sim
