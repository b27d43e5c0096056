// Symmetry: the symmetric case (matching left/right meshes, perturbation 0) mirrored
// x -> -x onto itself. Rest nodes are paired with the node at their mirrored position; the
// error of a node is the distance between its solved position and the mirror image of its
// partner's solved position.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "tools/study/Studies.h"
#include "tools/study/StudyRun.h"
#include "tools/study/StudyTables.h"

namespace sutura::study {
namespace {

constexpr double kMatchTolerance = 1e-9;  // m

Vec3 mirrored(const Vec3& p) { return Vec3(-p.x(), p.y(), p.z()); }

// partner[i] = node at the mirror image of node i's rest position, or -1.
std::vector<int> mirrorPartners(const TetMesh& mesh) {
  const int n = mesh.nodeCount();
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  // Sorted by z then y: candidates of a mirrored point share z and y.
  auto key = [&](int i) { return std::make_pair(mesh.points(2, i), mesh.points(1, i)); };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
  std::vector<int> partner(n, -1);
  for (int i = 0; i < n; ++i) {
    const Vec3 m = mirrored(mesh.points.col(i));
    auto lo = std::lower_bound(order.begin(), order.end(), m.z() - kMatchTolerance,
                               [&](int a, double z) { return mesh.points(2, a) < z; });
    double best = kMatchTolerance;
    for (auto it = lo; it != order.end() && mesh.points(2, *it) <= m.z() + kMatchTolerance; ++it) {
      const double d = (Vec3(mesh.points.col(*it)) - m).norm();
      if (d <= best) {
        best = d;
        partner[i] = *it;
      }
    }
  }
  return partner;
}

}  // namespace

int runSymmetryStudy(const StudyOptions& options, const std::string& command) {
  const std::string scene =
      options.scenes.empty() ? sourcePath("scenes/reduction_symmetric.xml") : options.scenes.front();
  const std::string out = options.out.empty() ? defaultReport("symmetry") : options.out;
  RunRequest request{scene, options.overrides, options.solverElement, {}};
  request.overrides.insert(request.overrides.begin(), "breast.perturbation=0");
  const RunResult run = runStudyScene(request, "symmetry " + scene);

  std::string md =
      "# Symmetry\n\nProduced by\n\n```\n" + command +
      "\n```\n\n(`tools/study/SymmetryStudy.cpp`). The scene `" + scene +
      "` with `breast.perturbation=0` (matching left and right meshes) is mirrored x → −x onto itself. "
      "Each rest node i is paired with the node j at its mirrored rest position (within 1e-9 m); the "
      "error of node i is |x_i − M x_j| with M the mirror. A perfectly symmetric solution gives 0 "
      "(up to the solver tolerance).\n\n";
  if (!run.loaded) {
    md += "The run failed: " + run.error + "\n";
    writeFile(out, md);
    return 1;
  }
  const std::vector<int> partner = mirrorPartners(run.originalMesh);
  const int matched =
      static_cast<int>(std::count_if(partner.begin(), partner.end(), [](int p) { return p >= 0; }));
  int selfPartners = 0;
  for (int i = 0; i < static_cast<int>(partner.size()); ++i) selfPartners += partner[i] == i;
  md += "Rest nodes matched: **" + std::to_string(matched) + " of " +
        std::to_string(run.originalMesh.nodeCount()) + "** (" + std::to_string(selfPartners) +
        " on the plane x = 0 are their own mirror image).\n\n";

  // Is the mesh itself mirror-symmetric (not only its nodes)? A tetrahedron split that is
  // not mirrored makes the discrete problem itself asymmetric.
  {
    std::set<std::array<int, 4>> tets;
    for (auto t : run.originalMesh.tets) {
      std::sort(t.begin(), t.end());
      tets.insert(t);
    }
    int mirroredTets = 0;
    for (const auto& t : run.originalMesh.tets) {
      std::array<int, 4> m{};
      bool ok = true;
      for (int k = 0; k < 4; ++k) {
        m[k] = partner[t[k]];
        ok = ok && m[k] >= 0;
      }
      std::sort(m.begin(), m.end());
      mirroredTets += ok && tets.count(m);
    }
    md += "Tetrahedra whose mirror image is a tetrahedron of the mesh: **" + std::to_string(mirroredTets) +
          " of " + std::to_string(run.originalMesh.tetCount()) + "**.\n\n";
  }
  auto regionsOf = [&](int node) {
    std::string names;
    for (const auto& [name, region] : run.originalMesh.regions)
      if (std::binary_search(region.nodes.begin(), region.nodes.end(), node))
        names += (names.empty() ? "" : ", ") + name;
    return names.empty() ? std::string("interior") : names;
  };
  std::vector<std::vector<std::string>> rows;
  for (const StageNumbers& s : run.stages) {
    double maxError = 0, sumSquares = 0, maxDisplacement = 0;
    int worst = -1, count = 0;
    for (int i = 0; i < static_cast<int>(partner.size()); ++i) {
      maxDisplacement = std::max(maxDisplacement,
                                 (s.positions.segment<3>(3 * i) - s.restPositions.segment<3>(3 * i)).norm());
      if (partner[i] < 0) continue;
      const double e =
          (Vec3(s.positions.segment<3>(3 * i)) - mirrored(s.positions.segment<3>(3 * partner[i]))).norm();
      sumSquares += e * e;
      ++count;
      if (e > maxError) {
        maxError = e;
        worst = i;
      }
    }
    const double apexX = s.hasApex ? s.apex.x() : NAN;
    rows.push_back(
        {s.name, s.converged ? "yes" : "**NO**", fmt("%.3e", maxError),
         fmt("%.3e", count ? std::sqrt(sumSquares / count) : 0.0),
         worst >= 0 ? std::to_string(worst) + " at (" + fmt("%.1f", 1e3 * run.originalMesh.points(0, worst)) +
                          ", " + fmt("%.1f", 1e3 * run.originalMesh.points(1, worst)) + ", " +
                          fmt("%.1f", 1e3 * run.originalMesh.points(2, worst)) + ") mm; " + regionsOf(worst)
                    : "-",
         fmt("%.3e", maxDisplacement), fmt("%.2e", maxDisplacement > 0 ? maxError / maxDisplacement : 0.0),
         fmt("%.3e", apexX),
         s.sutureLeft && s.sutureRight ? fmt("%.3e", std::abs(s.sutureLeft->length - s.sutureRight->length))
                                       : "n/a"});
  }
  md += markdownTable(
      {"stage", "converged", "max error m", "RMS error m", "worst node (rest position; regions)",
       "max displacement m", "max error / max displacement", "apex x m", "abs(L_left − L_right) m"},
      rows);
  md += "\n";
  writeFile(out, md);
  std::fprintf(stderr, "sutura-study: wrote %s\n", out.c_str());
  return run.converged() ? 0 : 1;
}

}  // namespace sutura::study
