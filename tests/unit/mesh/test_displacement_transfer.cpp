// DisplacementTransfer (framework/mechanics/mesh/DisplacementTransfer.h): what the report
// says of nodes outside the source mesh.
//   - nested boxes share their faces: a fine node on a coarse face is on the boundary, not
//     outside, whatever the rounding of its barycentric coordinates;
//   - a node truly outside is counted, and the note says by how much.
#include <gtest/gtest.h>

#include "framework/mechanics/mesh/BoxMesh.h"
#include "framework/mechanics/mesh/DisplacementTransfer.h"

namespace sutura::mesh {
namespace {

TEST(DisplacementTransfer, NodesOnASharedBoundaryAreInsideNotExtrapolated) {
  const Vec3 size(0.04, 0.04, 0.04);
  const TetMesh coarse = makeBoxMesh(Vec3::Zero(), size, {8, 8, 8});
  const TetMesh fine = makeBoxMesh(Vec3::Zero(), size, {15, 15, 15});
  TransferReport report;
  transferDisplacement(coarse, coarse.positions(), fine, report);
  EXPECT_EQ(report.outsideNodes, 0) << "worst " << report.worstOutside;
  EXPECT_EQ(transferNote(report, fine, "the coarse box"),
            "guess interpolated from the coarse box: every node inside its rest mesh");
}

TEST(DisplacementTransfer, ANodeOutsideIsCountedAndTheNoteSaysByHowMuch) {
  const TetMesh coarse = makeBoxMesh(Vec3::Zero(), Vec3(0.04, 0.04, 0.04), {2, 2, 2});
  // 1 mm wider along x: the nodes of its face x = 41 mm are outside, by 0.05 of a 20 mm cell.
  const TetMesh fine = makeBoxMesh(Vec3::Zero(), Vec3(0.041, 0.04, 0.04), {2, 2, 2});
  TransferReport report;
  transferDisplacement(coarse, coarse.positions(), fine, report);
  EXPECT_EQ(report.outsideNodes, 9);
  EXPECT_NEAR(report.worstOutside, 0.05, 1e-12);
  EXPECT_NE(transferNote(report, fine, "the coarse box").find("9 of 27 nodes outside its rest mesh"),
            std::string::npos);
}

}  // namespace
}  // namespace sutura::mesh
