// `vibrobed piv A.png B.png --out DIR`: PIV on any image pair (thesis chapter 3 §3.2) writing
// vectors.csv, vectors.png, correlation_mosaic.png and correlation/I_J.png for --show I,J.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/piv_pictures.h"
#include "render/canvas.h"
#include "render/image_io.h"
#include "sim/analysis/piv.h"

namespace vibrobed::app {
namespace {

struct PivArgs {
  std::string imageA, imageB, out;
  sim::PivOptions options;
  std::string shift = "integer";
  std::string peak = "gaussian";
  double dt = 0, scale = 0;
  std::vector<std::string> show;
};

void writeVectors(const std::string& path, const sim::PivField& f, double dt, double scale) {
  std::ofstream csv(path + ".tmp");
  csv << "x,y,dx,dy,valid,snr";
  if (dt > 0) csv << (scale > 0 ? ",vx_m_s,vy_m_s" : ",vx_px_s,vy_px_s");
  csv << "\n";
  const double factor = dt > 0 ? (scale > 0 ? scale : 1.0) / dt : 0;
  char line[256];
  for (size_t k = 0; k < f.size(); ++k) {
    std::snprintf(line, sizeof line, "%.2f,%.2f,%.5f,%.5f,%d,%.4g", f.x[k], f.y[k], f.dx[k], f.dy[k],
                  int(f.valid[k]), f.snr[k]);
    csv << line;
    if (dt > 0) {
      std::snprintf(line, sizeof line, ",%.6g,%.6g", f.dx[k] * factor, f.dy[k] * factor);
      csv << line;
    }
    csv << "\n";
  }
  csv.close();
  if (!csv) throw std::runtime_error("cannot write '" + path + "'");
  std::filesystem::rename(path + ".tmp", path);
}

void drawWindow(const std::string& path, const sim::CorrelationPlane& p) {
  const int w = p.values.width, zoom = std::max(1, 320 / w);
  float lo = 0, hi = 0;
  for (float x : p.values.pixels) hi = std::max(hi, x), lo = std::min(lo, x);
  render::Canvas canvas(w * zoom, w * zoom);
  canvas.drawField(p.values, 0, 0, lo, hi, zoom);
  const double cx = (p.radius + p.peakX + 0.5) * zoom, cy = (p.radius + p.peakY + 0.5) * zoom;
  canvas.drawCross(cx, cy, 2 * zoom, render::Rgb{255, 40, 40});
  render::writeRgbPng(path, canvas.image());
}

int runPiv(const PivArgs& args) {
  sim::PivOptions o = args.options;
  if (args.shift == "integer") o.windowShift = sim::WindowShift::Integer;
  else if (args.shift == "subpixel") o.windowShift = sim::WindowShift::SubPixel;
  else if (args.shift == "deform") o.windowShift = sim::WindowShift::Deform;
  else throw UsageError("piv: --shift must be integer, subpixel or deform");
  if (args.peak == "centroid") o.peakFit = sim::PeakFit::Centroid;
  else if (args.peak == "gaussian2d") o.peakFit = sim::PeakFit::Gaussian2D;
  else if (args.peak != "gaussian") throw UsageError("piv: --peak must be gaussian, gaussian2d or centroid");
  const sim::GreyImage a = render::readGreyImage(args.imageA);
  const sim::GreyImage b = render::readGreyImage(args.imageB);
  sim::checkPivInput(a, b, o);
  std::vector<std::pair<int, int>> show;
  for (const std::string& s : args.show) {
    int i = -1, j = -1;
    if (std::sscanf(s.c_str(), "%d,%d", &i, &j) != 2)
      throw UsageError("piv: --show expects I,J (window column, row), got '" + s + "'");
    show.emplace_back(i, j);
  }
  const sim::PivField field = sim::computePiv(a, b, o);
  for (auto [i, j] : show)
    if (i < 0 || j < 0 || i >= field.nx || j >= field.ny)
      throw UsageError("piv: --show " + std::to_string(i) + "," + std::to_string(j) +
                                  " is outside the " + std::to_string(field.nx) + "x" +
                                  std::to_string(field.ny) + " window grid");
  namespace fs = std::filesystem;
  fs::create_directories(fs::path(args.out) / "correlation");
  writeVectors((fs::path(args.out) / "vectors.csv").string(), field, args.dt, args.scale);
  const double gain = drawVectors((fs::path(args.out) / "vectors.png").string(), a, field);
  drawMosaic((fs::path(args.out) / "correlation_mosaic.png").string(), a, b, field, o);
  std::vector<int> windows;
  for (auto [i, j] : show) windows.push_back(field.index(i, j));
  const std::vector<sim::CorrelationPlane> planes = sim::correlationPlanes(a, b, field, o, windows);
  for (size_t q = 0; q < show.size(); ++q) {
    const std::string name = std::to_string(show[q].first) + "_" + std::to_string(show[q].second);
    drawWindow((fs::path(args.out) / "correlation" / (name + ".png")).string(), planes[q]);
  }
  int invalid = 0;
  for (uint8_t v : field.valid) invalid += !v;
  std::printf("piv: %dx%d windows of %d px (step %d), %d outliers; arrows drawn x%.1f; wrote %s\n",
              field.nx, field.ny, field.windowSize, field.step, invalid, gain, args.out.c_str());
  return 0;
}

}  // namespace

void registerPivCommand(CLI::App& root, int& exitCode) {
  auto args = std::make_shared<PivArgs>();
  CLI::App* cmd = root.add_subcommand("piv", "PIV cross-correlation of an image pair (thesis §3.2)");
  cmd->add_option("A", args->imageA, "first image (PNG, converted to grey)")->required();
  cmd->add_option("B", args->imageB, "second image, same size")->required();
  cmd->add_option("--out", args->out, "output folder")->required();
  cmd->add_option("--window", args->options.windowSize, "interrogation window N [px], 16..128")
      ->capture_default_str();
  cmd->add_option("--overlap", args->options.overlap, "window overlap fraction [0, 1)")
      ->capture_default_str();
  cmd->add_option("--passes", args->options.passes, "correlation passes (window shifting)")
      ->capture_default_str();
  cmd->add_option("--shift", args->shift, "window placement in passes > 1: integer, subpixel, deform")
      ->capture_default_str();
  cmd->add_option("--peak", args->peak, "sub-pixel peak: gaussian (3-point fits), gaussian2d (9-point 2-D fit) or centroid (self-centred)")
      ->capture_default_str();
  cmd->add_option("--centroid-radius", args->options.centroidRadius, "half-width of the centroid square [px]")
      ->capture_default_str();
  cmd->add_option("--threshold", args->options.backgroundThreshold,
                  "background grey level; darker pixels are set to 0");
  cmd->add_option("--median-threshold", args->options.medianThreshold,
                  "normalised median test threshold (0 = off)")
      ->capture_default_str();
  cmd->add_flag("--replace", args->options.replaceOutliers, "replace outliers by the median");
  cmd->add_option("--dt", args->dt, "time between the images [s]; adds velocity columns");
  cmd->add_option("--scale", args->scale, "image scale [m/px] for the velocity columns");
  cmd->add_option("--show", args->show, "write correlation/I_J.png for window I,J")->take_all();
  cmd->callback([args, &exitCode]() { exitCode = runPiv(*args); });
}

}  // namespace vibrobed::app
