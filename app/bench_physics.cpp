// `vibrobed bench accuracy | stiffness | gas | piv` (issue 7): what each speed knob costs in error,
// measured against the analytic or known answer beside its wall time — steps per contact K_N
// (C1 pair), spring stiffness k_n (S1-small h_rel(t), thesis §4.2), gas DT and grid (G1, P1), PIV
// window size (synthetic images).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "app/bench.h"
#include "app/scene_files.h"
#include "sim/analysis/bed_stats.h"
#include "sim/analysis/piv.h"
#include "sim/analysis/synthetic_piv.h"
#include "sim/errors.h"
#include "sim/step.h"
#include "sim/verification/gas_cases.h"
#include "sim/verification/head_on.h"

namespace vibrobed::app {

namespace {

template <class T>
const T& pick(BenchSize s, const T& tiny, const T& quick, const T& full) {
  return s == BenchSize::Tiny ? tiny : s == BenchSize::Quick ? quick : full;
}
using Doubles = std::vector<double>;

}  // namespace

void benchAccuracy(const BenchOptions& o) {
  const Doubles kns = pick<Doubles>(o.size, {5, 10, 50}, {5, 7, 10, 14, 20, 30, 50, 70, 100},
                                    {5, 6, 7, 8, 10, 12, 14, 17, 20, 25, 30, 40, 50, 60, 70, 85, 100});
  const int onsets = pick(o.size, 2, 4, 8);
  const double minSeconds = pick(o.size, 0.005, 0.03, 0.2);
  BenchTable t{"accuracy", {"scheme", "K_N", "e_n", "abs_error", "rms_error_onsets", "max_abs_error_onsets",
                            "steps_in_contact",
                            "wall_s_per_impact"}, {}};
  render::PlotPanel error{"abs(e - e_n) against K_N (C1 pair)", "K_N = t_contact / dt", "abs(e - e_n)", true, true, {}};
  render::PlotPanel cost{"Wall time per impact", "K_N", "s per impact", true, true, {}};
  render::PlotPanel tradeoff{"Error against cost", "s per impact", "abs(e - e_n)", true, true, {}};
  int colour = 0;
  for (bool verlet : {false, true}) {
    const std::string scheme = verlet ? "verlet" : "first-order";
    Doubles err, worst, wall;
    for (double kn : kns) {
      sim::ImpactSetup s;
      s.stepsPerContact = kn;
      s.verlet = verlet;
      const sim::Impact c1 = sim::runImpact(s);  // the C1 set-up: gap 0.2 R
      // where inside a step the contact begins changes the error: spread the onset over one step
      double maxErr = std::fabs(c1.en - 0.97), sq = maxErr * maxErr;
      for (int j = 1; j < onsets; ++j) {
        sim::ImpactSetup shifted = s;
        shifted.gapFraction += double(j) / onsets * s.normalVelocity * c1.dt / sim::kImpactRadius;
        const double e = std::fabs(sim::runImpact(shifted).en - 0.97);
        maxErr = std::max(maxErr, e);
        sq += e * e;
      }
      double seconds = c1.stepSeconds;
      int reps = 1;
      while (seconds < minSeconds && reps < 400) seconds += sim::runImpact(s).stepSeconds, ++reps;
      t.add(scheme, {kn, c1.en, std::fabs(c1.en - 0.97), std::sqrt(sq / onsets), maxErr, c1.contactTime / c1.dt, seconds / reps});
      err.push_back(std::fabs(c1.en - 0.97));
      worst.push_back(maxErr);
      wall.push_back(seconds / reps);
    }
    error.series.push_back(series(scheme + " (C1 onset)", kns, err, colour));
    render::PlotSeries w = series(scheme + " (worst onset)", kns, worst, colour + 2);
    w.line = false;
    error.series.push_back(w);
    cost.series.push_back(series(scheme, kns, wall, colour));
    tradeoff.series.push_back(series(scheme, wall, err, colour));
    colour += 1;
  }
  writeTable(o, t);
  writePlot(o, "accuracy", {error, cost, tradeoff});
}

void benchStiffness(const BenchOptions& o) {
  const Doubles stiffness{20, 200, 2000};
  std::vector<std::string> sets = pick<std::vector<std::string>>(
      o.size, {"species[0].count=60", "species[1].count=180", "packing.settle_time=0.005"},
      {"species[0].count=150", "species[1].count=450", "packing.settle_time=0.01"}, {});
  const double T = o.stiffnessTime > 0 ? o.stiffnessTime : pick(o.size, 0.004, 0.02, 0.6);
  BenchTable t{"stiffness", {"k_n", "dt_s", "particles", "particle_steps", "wall_s", "particle_steps_per_s",
                             "cost_relative_to_kn20", "final_h_rel_mm", "mean_h_rel_last_third_mm",
                             "rms_diff_vs_kn20_mm", "max_abs_diff_vs_kn20_mm"}, {}};
  std::vector<Doubles> curves;
  Doubles times, walls;
  for (double kn : stiffness) {
    std::vector<std::string> s = sets;
    s.push_back("contact.normal_stiffness=" + std::to_string(kn));
    sim::Compiled c = loadAndCompile("bronze-glass-small", s);
    sim::Workspace w;
    sim::prepareWorkspace(c.model, c.state, w, o.threads);
    // h_rel averaged over each vibration cycle (sampled every gas step), so the curve is free of
    // the in-cycle breathing; the short CI sizes average over an eighth of their run instead
    const double window = o.size == BenchSize::Full ? 1.0 / c.model.vibration.frequency : T / 8;
    Doubles h;
    double sum = 0, end = window;
    int samples = 0;
    const double t0 = secondsSince(0);
    while (c.state.time < T - 1e-12) {
      sim::step(c.model, c.state, w);
      if (c.state.time < 0) continue;
      sum += sim::computeBedStats(c.model, c.state, false).hRel, ++samples;
      if (c.state.time >= end - 1e-12) {
        h.push_back(1e3 * sum / samples);
        if (curves.empty()) times.push_back(end - 0.5 * window);
        sum = 0, samples = 0, end += window;
      }
    }
    const double wall = secondsSince(t0);
    std::fprintf(stderr, "stiffness: k_n = %g N/m, dt = %.3g s, %lld particle steps, %.1f s\n", kn, c.model.particleTimeStep,
                 w.profile.steps, wall);
    curves.push_back(h);
    walls.push_back(wall);
    const Doubles& ref = curves.front();
    const size_t n = std::min(ref.size(), h.size());
    double sq = 0, maxDiff = 0, last = 0;
    int lastCount = 0;
    for (size_t k = 0; k < n; ++k) {
      sq += (h[k] - ref[k]) * (h[k] - ref[k]);
      maxDiff = std::max(maxDiff, std::fabs(h[k] - ref[k]));
      if (3 * k >= 2 * n) last += h[k], ++lastCount;
    }
    t.add({kn, c.model.particleTimeStep, double(c.state.nParticles), double(w.profile.steps), wall,
           w.profile.steps * double(c.state.nParticles) / wall, wall / walls.front(), h.back(), last / std::max(1, lastCount),
           std::sqrt(sq / std::max<size_t>(1, n)), maxDiff});
  }
  writeTable(o, t);
  BenchTable curve{"stiffness_curves", {"t_s", "h_rel_kn20_mm", "h_rel_kn200_mm", "h_rel_kn2000_mm"}, {}};
  size_t n = times.size();
  for (const Doubles& c : curves) n = std::min(n, c.size());
  for (size_t k = 0; k < n; ++k) curve.add({times[k], curves[0][k], curves[1][k], curves[2][k]});
  writeTable(o, curve);
  render::PlotPanel panel{"S1-small: cycle-averaged h_rel(t), three k_n", "t [s]", "h_rel [mm]", false, false, {}};
  for (size_t k = 0; k < stiffness.size(); ++k) {
    render::PlotSeries s = series("k_n = " + std::to_string(int(stiffness[k])) + " N/m", times, curves[k], int(k));
    s.markers = false;
    panel.series.push_back(s);
  }
  render::PlotPanel cost{"Wall time", "k_n [N/m]", "wall s", true, true, {series("S1-small", stiffness, walls, 3)}};
  writePlot(o, "stiffness", {panel, cost}, 2);
}

void benchGas(const BenchOptions& o) {
  const Doubles g1Steps = pick<Doubles>(o.size, {2.5e-5, 1e-4}, {1e-5, 2.5e-5, 1e-4}, {5e-6, 1e-5, 2.5e-5, 5e-5, 1e-4});
  const std::vector<int> g1Cells = pick<std::vector<int>>(o.size, {5, 10}, {10, 25, 50}, {5, 10, 25, 50, 100});
  const double periods = pick(o.size, 0.1, 0.5, 2.0);
  const int g1DefaultCells = o.size == BenchSize::Tiny ? 10 : 25;
  BenchTable g1{"gas_g1", {"sweep", "DT_s", "cells", "cell_size_m", "uz_max_rel_error", "dpdz_max_rel_error",
                           "uz_fraction_within_2pc", "dpdz_fraction_within_2pc", "wall_s"}, {}};
  Doubles dtX, dtUz, dtDp, hX, hUz, hDp;
  auto runG1 = [&](const std::string& sweep, double DT, int cells) {
    const double t0 = secondsSince(0);
    const sim::CaseResult r = sim::verifyClosedColumn("G1", 1.0, 1.8e-5, DT, periods, false, cells);
    const double wall = secondsSince(t0);
    const double uz = r.figures.at("uz_max_rel_error"), dp = r.figures.at("dpdz_max_rel_error");
    g1.add(sweep, {DT, double(cells), 8.25e-3 / cells, uz, dp, r.figures.at("uz_fraction_within_2pc"),
                   r.figures.at("dpdz_fraction_within_2pc"), wall});
    (sweep == "DT" ? dtX : hX).push_back(sweep == "DT" ? DT : 8.25e-3 / cells);
    (sweep == "DT" ? dtUz : hUz).push_back(uz);
    (sweep == "DT" ? dtDp : hDp).push_back(dp);
  };
  for (double DT : g1Steps) runG1("DT", DT, g1DefaultCells);
  for (int cells : g1Cells) runG1("grid", 2.5e-5, cells);
  writeTable(o, g1);

  const std::vector<double> shifts = pick<Doubles>(o.size, {0.0}, {0.0, 0.5}, {0.0, 0.25, 0.5, 0.75});
  const Doubles p1Steps = pick<Doubles>(o.size, {2.5e-5}, {1e-5, 2.5e-5, 1e-4}, {5e-6, 1e-5, 2.5e-5, 5e-5, 1e-4});
  const std::vector<int> p1Cells = pick<std::vector<int>>(o.size, {20, 25}, {20, 25, 50}, {10, 20, 25, 40, 50, 100});
  BenchTable p1{"gas_p1", {"sweep", "DT_s", "cells_z", "cell_size_m", "max_rel_error", "faces_checked", "wall_s"}, {}};
  Doubles pdtX, pdtE, phX, phE;
  auto runP1 = [&](const std::string& sweep, double DT, int cellsZ) {
    const double t0 = secondsSince(0);
    const sim::CaseResult r = sim::verifyPackedBed(1, shifts, 4000, 0, false, DT, cellsZ);
    const double wall = secondsSince(t0), e = r.figures.at("max_rel_error");
    p1.add(sweep, {DT, double(cellsZ), 0.2 / cellsZ, e, r.figures.at("faces_checked"), wall});
    (sweep == "DT" ? pdtX : phX).push_back(sweep == "DT" ? DT : 0.2 / cellsZ);
    (sweep == "DT" ? pdtE : phE).push_back(e);
  };
  for (double DT : p1Steps) runP1("DT", DT, 25);
  for (int cells : p1Cells) runP1("grid", 2.5e-5, cells);
  writeTable(o, p1);

  writePlot(o, "gas",
            {{"G1 closed column: error vs DT", "DT [s]", "max rel error", true, true,
              {series("u_z", dtX, dtUz, 0), series("dp/dz", dtX, dtDp, 1)}},
             {"G1: error vs cell size (DT 2.5e-5 s)", "cell size [m]", "max rel error", true, true,
              {series("u_z", hX, hUz, 0), series("dp/dz", hX, hDp, 1)}},
             {"P1 packed bed vs Ergun: DT", "DT [s]", "max rel error", true, true, {series("dp/dz", pdtX, pdtE, 2)}},
             {"P1: cell size (DT 2.5e-5 s)", "DZ [m]", "max rel error", true, true, {series("dp/dz", phX, phE, 2)}}},
            2);
}

void benchPiv(const BenchOptions& o) {
  const std::vector<int> windows = pick<std::vector<int>>(o.size, {16, 32}, {16, 32, 64}, {16, 32, 64, 128});
  const int size = pick(o.size, 128, 256, 512), pairs = pick(o.size, 1, 2, 4);
  BenchTable t{"piv", {"seeding", "window_px", "image_px", "vectors", "rms_error_px", "outlier_fraction", "seconds",
                       "windows_per_s"}, {}};
  render::PlotPanel error{"PIV: RMS error vs window", "window N [px]", "RMS error [px]", true, true, {}};
  render::PlotPanel speed{"PIV: windows/s vs window", "window N [px]", "windows/s", true, true, {}};
  render::PlotPanel tradeoff{"PIV: error against speed", "windows/s", "RMS error [px]", true, true, {}};
  omp_set_num_threads(o.threads);
  int colour = 0;
  for (sim::Seeding seeding : {sim::Seeding::Small, sim::Seeding::Beads}) {
    const std::string name = seeding == sim::Seeding::Small ? "small-2-3px" : "beads-8px";
    Doubles x, rms, rate;
    for (int window : windows) {
      if (window > size / 2) continue;
      sim::PivOptions p;
      p.windowSize = window;
      p.overlap = 0.75;
      p.passes = 2;
      p.windowShift = seeding == sim::Seeding::Small ? sim::WindowShift::Integer : sim::WindowShift::Deform;
      sim::PivErrorStats s;
      double sq = 0, seconds = 0;
      for (int k = 0; k < pairs; ++k) {
        const sim::Displacement u = sim::uniformDisplacement(0.37 + 7.1 * k / pairs, 2.9 - 1.3 * k / pairs);
        const sim::SyntheticPair pair = sim::makeSyntheticPair(seeding, size, size, u, 100 + k);
        const double t0 = secondsSince(0);
        const sim::PivField f = sim::computePiv(pair.a, pair.b, p);
        seconds += secondsSince(t0);
        sim::accumulatePivErrors(f, u, s, sq);
      }
      sim::finishPivErrors(s, sq);
      t.add(name, {double(window), double(size), double(s.vectors), s.rms, s.outlierFraction(), seconds, s.vectors / seconds});
      x.push_back(window);
      rms.push_back(s.rms);
      rate.push_back(s.vectors / seconds);
    }
    error.series.push_back(series(name, x, rms, colour));
    speed.series.push_back(series(name, x, rate, colour));
    tradeoff.series.push_back(series(name, rate, rms, colour));
    ++colour;
  }
  omp_set_num_threads(omp_get_num_procs());
  writeTable(o, t);
  writePlot(o, "piv", {error, speed, tradeoff});
}

}  // namespace vibrobed::app
