#include "objscan/inspect/ghosting.h"

#include <gtest/gtest.h>

#include "mesh_fixtures.h"
#include "objscan/core/error.h"
#include "objscan/inspect/surface_samples.h"

namespace objscan::inspect {
namespace {

using testing::grid;
using testing::merged;

// Two 20 x 20 cm sheets of 5 mm cells, the second `gap` above the first with normals `second_normal`.
double share_for(float gap, float second_normal) {
  const TriangleMesh m = merged(grid(40, 0.005f, 0.0f, 1.0f), grid(40, 0.005f, gap, second_normal));
  const auto samples = sample_vertices(m, 5000);
  return measure_ghosting(m, samples).share();
}

TEST(Ghosting, OneSheetIsNotDoubled) {
  const TriangleMesh m = grid(40, 0.005f);
  EXPECT_EQ(measure_ghosting(m, sample_vertices(m, 5000)).doubled, 0u);
}

TEST(Ghosting, ParallelSheetFacingTheSameWayIsDoubled) {
  EXPECT_GT(share_for(0.03f, 1.0f), 0.95);
  EXPECT_GT(share_for(0.02f, 1.0f), 0.95);
}

TEST(Ghosting, ThinPartFacingAwayIsNot) {
  // The two sides of a 3 cm board: parallel, but opposite normals.
  EXPECT_EQ(share_for(0.03f, -1.0f), 0.0);
}

TEST(Ghosting, SheetsTooNearOrTooFarAreNot) {
  EXPECT_EQ(share_for(0.008f, 1.0f), 0.0);  // within the blur of one sheet
  EXPECT_EQ(share_for(0.10f, 1.0f), 0.0);   // another surface (a shelf above a table)
}

TEST(Ghosting, MeshWithoutNormalsGivesNoSamples) {
  TriangleMesh m = grid(10, 0.005f);
  m.normals.clear();
  EXPECT_EQ(measure_ghosting(m, sample_vertices(m, 100)).samples, 0u);
}

TEST(Ghosting, OptionsAreChecked) {
  GhostingOptions o;
  o.max_offset_m = 0.001;
  EXPECT_THROW(o.check(), InvalidArgument);
}

}  // namespace
}  // namespace objscan::inspect
