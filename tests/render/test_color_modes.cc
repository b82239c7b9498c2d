// Colour modes without GL: what colour each disk and contact gets, and what the legend says.
#include <gtest/gtest.h>

#include <cmath>

#include "render/builtin_modes.h"
#include "render/color_mode_registry.h"
#include "render/headless.h"
#include "render/mode_support.h"

namespace shearlab {
namespace {

Snapshot chain(double gammaDot) {
  Snapshot s;
  s.Lx = 20, s.gammaDot = gammaDot, s.yBottom = 0, s.yTop = 5;
  for (int i = 0; i < 6; ++i) {
    s.x.push_back(1 + i), s.y.push_back(2), s.R.push_back(0.5), s.kind.push_back(0);
    s.vx.push_back(gammaDot * 2), s.vy.push_back(0), s.w.push_back(-gammaDot / 2);
    s.theta.push_back(0);
  }
  return s;
}

bool mentions(const Legend& l, const std::string& text) {
  std::string all = l.title;
  if (l.bar) all += " " + l.bar->title;
  for (const auto& n : l.notes) all += " " + n;
  for (const auto& e : l.entries) all += " " + e.label;
  return all.find(text) != std::string::npos;
}

TEST(ColorModes, RegistryKnowsTheBuiltInsAndAcceptsNewModes) {
  const auto names = colorModeNames();
  for (const char* n : {"contacts", "nonaffine", "rotation", "clusters", "rigidity", "plain"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  EXPECT_EQ(makeColorMode("no-such-mode"), nullptr);
  registerColorMode("test-mode", "for the test", makePlainMode);
  ASSERT_NE(makeColorMode("test-mode"), nullptr);
  EXPECT_NE(checkFrameSettings({64, 64, "no-such-mode"}).find("contacts"), std::string::npos);
  EXPECT_EQ(checkFrameSettings({64, 64, "rotation"}), "");
}

TEST(ColorModes, NonaffineIsZeroForAffineMotionAndScalesWithGammaDot) {
  Snapshot s = chain(0.01);
  s.vx[3] += 0.03;  // |V - V^a| = 3 gamma_dot D
  ColorModeOptions o;
  o.range = 3;
  const FrameColors c = makeNonaffineMode()->colorize(s, o);
  EXPECT_EQ(c.disk[0], sampleColormap(Colormap::Viridis, 0));
  EXPECT_EQ(c.disk[3], sampleColormap(Colormap::Viridis, 1));
  ASSERT_TRUE(c.legend.bar);
  EXPECT_DOUBLE_EQ(c.legend.bar->hi, 3);
  EXPECT_TRUE(mentions(c.legend, "gamma_dot D"));
  EXPECT_TRUE(c.arrows.empty());
  o.arrows = true;
  EXPECT_EQ(makeNonaffineMode()->colorize(s, o).arrows.size(), s.size());
}

TEST(ColorModes, AutomaticRangeIsANiceNumberAboveMostValues) {
  Snapshot s = chain(0.01);
  for (size_t i = 0; i < s.size(); ++i) s.vx[i] += 0.01 * 0.3 * double(i);  // 0 .. 1.5
  const FrameColors c = makeNonaffineMode()->colorize(s, {});
  EXPECT_DOUBLE_EQ(c.legend.bar->hi, 2.0);
  EXPECT_DOUBLE_EQ(niceCeil(0.31), 0.5);
  EXPECT_DOUBLE_EQ(niceCeil(2.2), 2.5);
  EXPECT_DOUBLE_EQ(niceCeil(0), 1);
}

TEST(ColorModes, PreparationIsNormalisedByOneAndSaysSo) {
  Snapshot s = chain(0.0);
  s.vx[2] = 0.5;
  ColorModeOptions o;
  o.range = 0.5;
  const FrameColors c = makeNonaffineMode()->colorize(s, o);
  EXPECT_EQ(c.disk[2], sampleColormap(Colormap::Viridis, 1));  // 0.5 / 1, not / 0
  EXPECT_TRUE(mentions(c.legend, "normalised by 1"));
  EXPECT_TRUE(mentions(makeRotationMode()->colorize(s, {}).legend, "normalised by 1"));
}

TEST(ColorModes, RotationIsCentredOnTheAffineSpin) {
  Snapshot s = chain(0.01);
  s.w[1] = -0.005 + 0.01;  // +1 gamma_dot: counter-clockwise relative to the flow
  s.w[2] = -0.005 - 0.01;
  ColorModeOptions o;
  o.range = 1;
  const FrameColors c = makeRotationMode()->colorize(s, o);
  EXPECT_EQ(c.disk[0], sampleColormap(Colormap::CoolWarm, 0.5));
  EXPECT_EQ(c.disk[1], sampleColormap(Colormap::CoolWarm, 1.0));
  EXPECT_EQ(c.disk[2], sampleColormap(Colormap::CoolWarm, 0.0));
  EXPECT_GT(c.disk[1].r, c.disk[1].b);  // red side
  EXPECT_DOUBLE_EQ(c.legend.bar->lo, -1);
}

TEST(ColorModes, ContactsAreColouredByStateWithWidthProportionalToForce) {
  Snapshot s = chain(0.01);
  s.contacts = {{0, 1, 1.0, 0.5, 1, 0, true}, {1, 2, 3.0, 0.1, 1, 0, false}};
  const FrameColors c = makeContactsMode()->colorize(s, {});
  EXPECT_EQ(c.contact[0].color, palette::kSliding);
  EXPECT_EQ(c.contact[1].color, palette::kRolling);
  EXPECT_NEAR(c.contact[1].width / c.contact[0].width, 3.0, 1e-12);
  EXPECT_FALSE(palette::kSliding == palette::kRolling);
  EXPECT_TRUE(mentions(c.legend, "sliding"));
  EXPECT_TRUE(mentions(c.legend, "rolling"));
}

TEST(ColorModes, RollingClustersAreComponentsOfRollingContactsAmongFreeDisks) {
  Snapshot s = chain(0.01);
  s.kind[5] = 1;  // a wall grain: never in a cluster
  s.contacts = {{0, 1, 1, 0, 1, 0, false},
                {1, 2, 1, 0, 1, 0, false},
                {2, 3, 1, 0, 1, 0, true},
                {3, 4, 1, 0, 1, 0, false},
                {4, 5, 1, 0, 1, 0, false}};
  const ClusterLabels c = rollingContactClusters(s);
  ASSERT_EQ(c.sizes, (std::vector<int>{3, 2}));
  EXPECT_EQ(c.label, (std::vector<int>{0, 0, 0, 1, 1, -1}));

  const FrameColors colors = makeRollingClustersMode()->colorize(s, {});
  EXPECT_EQ(colors.disk[0], colors.disk[2]);
  EXPECT_FALSE(colors.disk[2] == colors.disk[3]) << "touching clusters share a colour";
  EXPECT_EQ(colors.disk[5], palette::kWall);
  EXPECT_TRUE(mentions(colors.legend, "rolling-contact clusters"));
  EXPECT_TRUE(mentions(colors.legend, "--color rigidity"));
}

// Disks 0, 1, 2 touch pairwise (a triangle); 3, 4, 5 are a chain beside it.
Snapshot triangleAndChain() {
  Snapshot s = chain(0.01);
  s.mu_p = 0.5;
  s.x[2] = 1.5, s.y[2] = 2 + std::sqrt(0.75);
  s.contacts = {{0, 1, 1, 0, 1, 0, false},
                {1, 2, 1, 0, -0.5, 0.87, false},
                {0, 2, 1, 0, 0.5, 0.87, false},
                {3, 4, 1, 0, 1, 0, false},
                {4, 5, 1, 0, 1, 0, false}};
  return s;
}

TEST(ColorModes, RigidityColoursTheRigidTriangleAndLeavesTheChainGrey) {
  Snapshot s = triangleAndChain();
  const auto mode = makeColorMode("rigidity");
  ASSERT_NE(mode, nullptr);
  const FrameColors c = mode->colorize(s, {});
  EXPECT_EQ(c.disk[0], c.disk[1]);
  EXPECT_EQ(c.disk[0], c.disk[2]);
  EXPECT_FALSE(c.disk[0] == palette::kNeutral);
  for (int i : {3, 4, 5}) EXPECT_EQ(c.disk[i], palette::kNeutral) << i;
  for (const auto& style : c.contact) EXPECT_EQ(style.width, 0.0) << "no slip, no redundancy";
  EXPECT_TRUE(mentions(c.legend, "1 of >= 3 disks"));
  EXPECT_TRUE(mentions(c.legend, "largest: 3 (50%)"));
  // The chain is pruned (its ends have one contact, then its middle none): no floppy modes left.
  EXPECT_TRUE(mentions(c.legend, "6 indep. + 0 redundant bars; floppy 0"));
  const Rgba largest = c.disk[0];

  // One sliding contact unlocks the triangle; the slip is drawn in the sliding colour.
  s.contacts[1].sliding = true;
  const FrameColors loose = mode->colorize(s, {});
  for (int i : {0, 1, 2}) EXPECT_EQ(loose.disk[i], palette::kNeutral) << i;
  EXPECT_EQ(loose.contact[1].color, palette::kSliding);
  EXPECT_GT(loose.contact[1].width, 0.0);
  EXPECT_TRUE(mentions(loose.legend, "0 of >= 3 disks"));

  // Closing the chain onto the triangle with rolling contacts 2-3 and 1-3 (one too many bars:
  // 3 to a rigid body already) and 3-4, 4-2: one block; the largest keeps its colour.
  s.contacts[1].sliding = false;
  s.contacts.push_back({2, 3, 1, 0, 1, 0, false});
  s.contacts.push_back({1, 3, 1, 0, 1, 0, false});
  s.contacts.push_back({2, 4, 1, 0, 1, 0, false});
  const FrameColors merged = mode->colorize(s, {});
  for (int i : {0, 1, 2, 3, 4}) EXPECT_EQ(merged.disk[i], largest) << i;
  EXPECT_EQ(merged.disk[5], palette::kNeutral);  // one contact: a rattler
  int marked = 0;
  for (const auto& style : merged.contact) marked += style.width > 0;
  EXPECT_GE(marked, 1) << "the overconstrained contact is not marked";
  EXPECT_TRUE(mentions(merged.legend, "overconstrained"));

  // Frictionless (every contact "slides"): the (2,3) game, no slip lines.
  s.mu_p = 0;
  for (auto& ct : s.contacts) ct.sliding = true;
  const FrameColors smooth = mode->colorize(s, {});
  EXPECT_TRUE(mentions(smooth.legend, "(2,3)"));
  EXPECT_EQ(smooth.disk[0], largest);
  for (size_t q = 0; q < s.contacts.size(); ++q)
    EXPECT_FALSE(smooth.contact[q].color == palette::kSliding && smooth.contact[q].width > 0);
}

TEST(ColorModes, EveryLegendFitsItsBand) {
  // The legend band holds a title, two rows of entries or a colour bar, and two notes.
  Snapshot s = chain(0.01);
  s.contacts = {{0, 1, 1, 0, 1, 0, false}, {2, 3, 1, 0, 1, 0, true}};
  // Characters as drawn: a combining mark (the dot of the Greek gamma_dot) takes no room.
  auto drawnLength = [](const std::string& text) {
    size_t n = 0;
    forEachCodepoint(text, [&](unsigned c) { n += c < 0x0300 || c > 0x036F; });
    return n;
  };
  for (const auto& name : colorModeNames()) {
    for (bool arrows : {false, true})
      for (Glyphs glyphs : {Glyphs::Ascii, Glyphs::Unicode}) {
        ColorModeOptions o;
        o.arrows = arrows;
        o.glyphs = glyphs;
        const Legend l = makeColorMode(name)->colorize(s, o).legend;
        EXPECT_LE(l.notes.size(), 2u) << name;
        EXPECT_FALSE(l.title.empty()) << name;
        for (const auto& n : l.notes) EXPECT_LE(drawnLength(n), 54u) << name << ": " << n;
      }
  }
}

TEST(FrameSettings, SizesAreParsedStrictly) {
  int w = 0, h = 0;
  EXPECT_TRUE(parseFrameSize("1024x768", w, h));
  EXPECT_EQ(w, 1024);
  EXPECT_EQ(h, 768);
  for (const char* bad : {"1024", "1024x", "x768", "10x10", "1024x768px", "99999x100", "-5x10"})
    EXPECT_FALSE(parseFrameSize(bad, w, h)) << bad;
}

}  // namespace
}  // namespace shearlab
