// Verification cases of VALIDATION.md §2-3 (thesis appendix B, §2.4.1-2.4.2): G1-G4 empty
// columns, P1 packed bed, P2 terminal velocity, P4 closures. Shared by tests and `vibrobed verify`.
#pragma once
#include <map>
#include <string>
#include <vector>

namespace vibrobed::sim {

struct CaseResult {
  std::string name;                  // "G1", "G1-0.01atm", ...
  bool pass = false;
  std::string measured, target;      // printed as measured=... target=...
  std::vector<std::string> details;  // indented lines under the verdict
  std::string csvHeader;             // first CSV line
  std::vector<std::string> csvRows;  // time series / table rows
  std::map<std::string, double> figures;  // the case's error measures by name (for `vibrobed bench gas`)
};

// G1: closed vibrated empty column (cells x 1 x cells, thesis 25, A = 0.9 mm, f = 55 Hz).
// lab = true: the same cases with the grid fixed in the lab and the plates moving through it
// (thesis §2.3; GasModel::frame), cells of the lab grid cut and changed as the plates move.
CaseResult verifyClosedColumn(const std::string& name, double pressureAtm, double viscosity, double timeStep,
                              double periods, bool lab = false, int cells = 25);
CaseResult verifyOpenColumn(double periods, bool lab = false);        // G2: pressure top and bottom, g = 0
CaseResult verifyFluidizedColumn(double periods, bool lab = false);   // G3: inflow 0.20 m/s bottom, pressure top
CaseResult verifyMassConservation(double seconds, bool lab = false);  // G4
// lab frame only: a piston (bottom plate moving under a fixed column, open top) of 25 x 1 x cellsZ
// cells, checked like G3 without inflow; and the stress case of issue 8 (plate turning 1e-3 cells
// under a cell top, amplitude 10 cells): mass change and finiteness over `periods`
CaseResult verifyPiston(const std::string& name, double frequency, double amplitude, int cellsZ, double periods);
CaseResult verifyPlateNearCellTop(double periods);
// P1: packed simple-cubic bed, d = 1 mm, 1 m/s; `columns` of the 8 cell columns (8 = thesis size),
// the lattice raised by shift x DZ. Checked: faces whose two cells, and `guardCells` more on each
// side, lie fully inside the bed (0 = the thesis criterion). The column is 0.2 m tall in cellsZ
// cells (thesis 25: DZ = 8 mm); DT = timeStep. Lab frame: the inflow plate at shift x DZ inside the
// lowest cell, the lattice on it (thesis table 2.1).
CaseResult verifyPackedBed(int columns, const std::vector<double>& shifts, int maxSteps, int guardCells, bool lab = false,
                           double timeStep = 2.5e-5, int cellsZ = 25);
// P2: single sphere settling in still air (position held, velocity integrated).
CaseResult verifyTerminalVelocity(const std::string& name, double density, double diameter, double seconds,
                                  bool lab = false);
// P3: a bed of glass spheres d = 1 mm in a 15 x 5 mm box (5 x 1 x cellsZ cells) fluidized by
// `inflow` (compileScene + step()); time-averaged pressure drop from the distributor to a layer
// above the bed over the last `average` s of `seconds` (the start-up before is not averaged).
struct FluidizedBedCase {
  std::string name;
  int count = 0;            // particles [-]
  double inflow = 0.98;     // superficial velocity [m/s] (thesis ch. 5: 1.5 u_mf)
  double seconds = 0;       // simulated [s]
  double average = 0;       // averaging window at the end [s]
  double friction = 0.1;    // particle-particle and particle-wall [-]
  double boxHeight = 0;     // [m]
  int cellsZ = 0;           // gas cells along z [-]
  int seed = 1;             // packing seed [-]
};
CaseResult verifyFluidizedBed(const FluidizedBedCase& bed);
extern const FluidizedBedCase kFluidizedBed;      // `vibrobed verify P3` and the default suite
extern const FluidizedBedCase kFluidizedBedLong;  // 1 mm cells, 8 s averaged (DragLong)
// P3 without contacts: a bed with held positions in an upward flow, its bottom `bedBottomCells`
// cells above the distributor (0: resting on it); pressure drop = weight / area + gas terms
CaseResult verifyHeldSuspension(const std::string& name, double diameter, double seconds, double bedBottomCells);
CaseResult verifyClosures();                          // P4

// every case by name at the thesis sizes ("all" runs them in this order)
// (lab: the lab-frame set, without P3, whose box does not vibrate)
std::vector<std::string> verifyCaseNames(bool lab = false);
std::vector<CaseResult> runVerifyCase(const std::string& name, bool lab = false);

}  // namespace vibrobed::sim
