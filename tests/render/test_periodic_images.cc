#include <gtest/gtest.h>

#include "render/periodic_images.h"

namespace shearlab {
namespace {

TEST(PeriodicImages, DiskNearAnEdgeGetsOneImage) {
  std::vector<DiskInstance> out;
  addDisk(out, {0.2f, 1, 0.5f, 0, 0}, 10);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[1].x, 10.2f, 1e-5);
  out.clear();
  addDisk(out, {9.8f, 1, 0.5f, 0, 0}, 10);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[1].x, -0.2f, 1e-5);
  out.clear();
  addDisk(out, {5, 1, 0.5f, 0, 0}, 10);
  EXPECT_EQ(out.size(), 1u);
}

TEST(PeriodicImages, ContactUsesTheMinimumImageAndIsDrawnFromBothSides) {
  std::vector<SegmentInstance> out;
  addContactSegment(out, {0.3f, 1, 9.6f, 1, 0.05f, 0}, 10);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[0].x1, -0.4f, 1e-5);  // not across the box
  EXPECT_NEAR(out[1].x0, 10.3f, 1e-5);
  EXPECT_NEAR(out[1].x1, 9.6f, 1e-5);
  out.clear();
  addContactSegment(out, {4, 1, 5, 1, 0.05f, 0}, 10);
  EXPECT_EQ(out.size(), 1u);
}

TEST(PeriodicImages, LeesEdwardsAddsTheShearedCopyAcrossTheYSeam) {
  const XImages box = XImages(10).sheared(0, 8, 3);  // image one box up shifted by 3
  std::vector<DiskInstance> out;
  addDisk(out, {5, 7.8f, 0.5f, 0, 0}, box);  // near the top: copy below at x - 3
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[1].x, 2, 1e-5);
  EXPECT_NEAR(out[1].y, -0.2f, 1e-5);
  out.clear();
  addDisk(out, {9, 0.2f, 0.5f, 0, 0}, box);  // near the bottom: copy above at x + 3, wrapped
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[1].x, 2, 1e-5);
  EXPECT_NEAR(out[1].y, 8.2f, 1e-5);
  std::vector<SegmentInstance> seg;
  addContactSegment(seg, {5, 7.8f, 2.2f, 0.1f, 0.05f, 0}, box);  // j's image up is at (5.2, 8.1)
  ASSERT_EQ(seg.size(), 2u);
  EXPECT_NEAR(seg[0].x1, 5.2f, 1e-5);
  EXPECT_NEAR(seg[0].y1, 8.1f, 1e-5);
  EXPECT_NEAR(seg[1].x0, 2, 1e-5);  // and drawn again from j's side
  EXPECT_NEAR(seg[1].y0, -0.2f, 1e-5);
}

TEST(PeriodicImages, CoveringTakesEveryCopyThatMeetsTheView) {
  const XImages view = XImages::covering(10, -5, 15);
  std::vector<DiskInstance> out;
  addDisk(out, {1, 1, 0.5f, 0, 0}, view);  // at 1 and 11; -9 is out of view
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[0].x, 1, 1e-5);
  EXPECT_NEAR(out[1].x, 11, 1e-5);
  out.clear();
  addDisk(out, {9.8f, 1, 0.5f, 0, 0}, view);  // at -0.2 and 9.8; 19.8 is out of view
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[0].x, -0.2f, 1e-5);
  EXPECT_NEAR(out[1].x, 9.8f, 1e-5);
  std::vector<SegmentInstance> segments;
  addContactSegment(segments, {0.3f, 1, 9.6f, 1, 0.05f, 0}, view);
  ASSERT_EQ(segments.size(), 2u);  // the minimum image, then one box to the right
  EXPECT_NEAR(segments[0].x1, -0.4f, 1e-5);
  EXPECT_NEAR(segments[1].x0, 10.3f, 1e-5);
  EXPECT_NEAR(segments[1].x1, 9.6f, 1e-5);
}

TEST(PeriodicImages, ArrowHasShaftAndHead) {
  std::vector<SegmentInstance> out;
  addArrow(out, 5, 5, 1, 0, 0.02f, 0, 10);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_FLOAT_EQ(out[0].x1, 6);
  for (int k = 1; k < 3; ++k) EXPECT_LT(out[k].x1, 6);  // head strokes point back
  out.clear();
  addArrow(out, 5, 5, 0, 0, 0.02f, 0, 10);
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace shearlab
