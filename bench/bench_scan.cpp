// From a surface scan to the meshed, region-tagged model: the time of each step, median of
// 5 runs (and of the closest-point query that gives the signed distance to the scan).
// `bench_scan [scan.stl [resolution...]]` (default: tests/data/scans/sphere_fine.stl,
// the paper's resolution 6 and 20). The scan must be the sphere of tools/make-test-scans
// (R 90 mm, centre 20 mm behind the chest plane y = 0, in mm); `tools/make-test-scans --big
// /tmp/big200k.stl` writes one of 200k triangles.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "components/breast/BreastMeshGenerator.h"
#include "components/scan/ScannedBreast.h"
#include "components/scan/SurfaceDistance.h"
#include "components/scan/SurfaceRays.h"
#include "components/scan/SurfaceReader.h"
#include "components/scan/SurfaceTopology.h"
#include "framework/core/SceneLoader.h"

using namespace sutura;

static double medianSeconds(const std::function<void()>& f) {
  std::vector<double> t;
  for (int r = 0; r < 5; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[2];
}

int main(int argc, char** argv) {
  const std::string file =
      argc > 1 ? argv[1] : std::string(SUTURA_SOURCE_DIR) + "/tests/data/scans/sphere_fine.stl";
  std::vector<int> resolutions;
  for (int a = 2; a < argc; ++a) resolutions.push_back(std::stoi(argv[a]));
  if (resolutions.empty()) resolutions = {6, 20};
  scan::TriangleSurface surface;
  const double read = medianSeconds([&] { surface = scan::readSurface(file); });
  std::printf("%s: %zu triangles, %zu vertices\n", file.c_str(), surface.triangles.size(),
              surface.vertices.size());
  std::printf("  read                  %8.1f ms\n", read * 1e3);
  const double repair = medianSeconds([&] {
    scan::TriangleSurface copy = surface;
    (void)scan::checkAndRepairSurface(copy);
  });
  std::printf("  topology (merge, orient) %5.1f ms\n", repair * 1e3);
  const double loops = medianSeconds([&] { (void)scan::boundaryLoops(surface); });
  std::printf("  boundary loops        %8.1f ms\n", loops * 1e3);
  const double bvh = medianSeconds([&] { scan::SurfaceRays rays(surface.vertices, surface.triangles); });
  std::printf("  bounding-volume tree  %8.1f ms\n", bvh * 1e3);
  {
    scan::SurfaceRays rays(surface.vertices, surface.triangles);
    const int n = 100000;
    const double cast = medianSeconds([&] {
      for (int q = 0; q < n; ++q) {
        const double a = 1.3 * q / n, b = 6.283 * q * 0.618034;
        (void)rays.hits(Vec3(0, -20, 0),
                        Vec3(std::cos(a) * std::sin(b), std::sin(a), std::cos(a) * std::cos(b)), 1e-9);
      }
    });
    std::printf("  ray casting           %8.2f us a ray (all crossings)\n", cast / n * 1e6);
  }
  {
    const double tree = medianSeconds([&] { scan::SurfaceDistance d(surface.vertices, surface.triangles); });
    std::printf("  distance tree         %8.1f ms (with pseudo-normals)\n", tree * 1e3);
    scan::SurfaceDistance distance(surface.vertices, surface.triangles);
    const int n = 100000;
    double sum = 0;
    // Points within 20 mm of the sphere's skin, inside and outside (skin nodes of a solved stage).
    const double query = medianSeconds([&] {
      for (int q = 0; q < n; ++q) {
        const double a = 1.3 * q / n, b = 6.283 * q * 0.618034, r = 70 + 40.0 * ((q * 7919) % 1000) / 1000;
        sum += distance
                   .nearest(Vec3(0, -20, 0) +
                            r * Vec3(std::cos(a) * std::sin(b), std::sin(a), std::cos(a) * std::cos(b)))
                   .signedDistance;
      }
    });
    std::printf("  signed distance       %8.2f us a point (nearest point, pseudo-normal sign)\n",
                query / n * 1e6);
    if (!(sum == sum)) std::printf("NaN\n");
  }
  for (int res : resolutions) {
    const std::string xml = "<Scene><ScannedBreast name=\"breast\" file=\"" + file +
                            "\" scale=\"0.001\" nipple=\"0 70 0\" chestPoint=\"0 0 0\" chestNormal=\"0 1 0\" "
                            "up=\"0 0 1\" resolution=\"" +
                            std::to_string(res) + "\"/></Scene>";
    int tets = 0;
    const double total = medianSeconds([&] {
      auto scene = loadSceneFromString(xml);
      scene->linkAndInit();
      tets = dynamic_cast<ScannedBreast*>(scene->components().front())->mesh().tetCount();
    });
    breast::BreastShape sphere;
    sphere.meridianSubdivisions = res;
    const double plain = medianSeconds([&] { (void)breast::generateBreastMesh(sphere); });
    std::printf("  resolution %3d: %7d tetrahedra: scan to model %8.1f ms (the sphere's own mesh %6.1f ms)\n",
                res, tets, total * 1e3, plain * 1e3);
  }
  return 0;
}
