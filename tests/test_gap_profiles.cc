// Gap profiles: the plane stress of a hand-built column is its contact force per length, a
// sheared run's interior stress profile carries the walls' p and sigma, and the series survives
// a checkpoint.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "engine/analysis/gap_profiles.h"
#include "engine/io/profiles_json.h"
#include "engine/physics/drag.h"
#include "test_support.h"

namespace shearlab {
namespace {

// A column between a bottom and a top wall grain in a box of width 10: B - A1 - A2 - T, each
// pair overlapping by ~0.03 and tilted, so that each of the planes y = 0.5, 1.5, 2.5 crosses
// exactly one contact.
struct Column {
  static constexpr double kLx = 10.0, kDt = 0.01, kGammaDot = 0.1;
  State s;
  NeighborList nl;
  ContactLaw law;

  explicit Column(double mu) {
    s = testing::placeDisks({{5.0, 0.0, 0.5, Kind::BottomWall},
                             {5.1, 0.97, 0.5},
                             {4.95, 1.93, 0.5},
                             {5.0, 2.9, 0.5, Kind::TopWall}},
                            kLx);
    s.walls.yBottom = 0.0;
    s.walls.yTop = 2.9;
    law = ContactLaw{1000, 500, mu};
    nl.rebuild(s, 0.2, law.friction());
    testing::forcePass(s, nl, law, kDt, false);  // creates the contacts, springs at zero
  }
  SampleInputs inputs() const {
    return SampleInputs{&s, &nl, law.kn, law.friction(), kGammaDot, kDt, 1.0};
  }
  GapProfile profile() const { return measureGapProfile(inputs(), law.kt); }
  const double& y(int32_t id) const { return s.p.y[testing::indexOf(s, id)]; }
  const double& x(int32_t id) const { return s.p.x[testing::indexOf(s, id)]; }
};

TEST(ProfileStress, FrictionlessPlaneStressIsTheCrossingPairForcePerLength) {
  Column c(0.0);
  const GapProfile g = c.profile();
  ASSERT_EQ(g.bins.size(), 3u);  // ceil(H = 2.9)
  // Plane k crosses the contact of grains (k, k + 1) (ids from the bottom): the force on the
  // upper grain is k_n h n with n pointing up the column.
  for (int32_t k = 0; k < 3; ++k) {
    const double dx = c.x(k + 1) - c.x(k), dy = c.y(k + 1) - c.y(k);
    const double d = std::hypot(dx, dy), h = 1.0 - d;
    ASSERT_GT(h, 0.0);
    const double fx = c.law.kn * h * dx / d, fy = c.law.kn * h * dy / d;
    EXPECT_NEAR(g.bins[k].sigmaYY, fy / Column::kLx, 1e-12) << "plane " << k;
    EXPECT_NEAR(g.bins[k].sigmaXY, -fx / Column::kLx, 1e-12) << "plane " << k;
  }
  // The top plane reads what measureSample takes from the top wall: p = +F_y, sigma = -F_x
  // of the grains on the top wall, per L_x.
  const size_t top = testing::indexOf(c.s, 3);
  EXPECT_NEAR(g.bins[2].sigmaYY, c.s.p.fy[top] / Column::kLx, 1e-12);
  EXPECT_NEAR(g.bins[2].sigmaXY, -c.s.p.fx[top] / Column::kLx, 1e-12);
}

TEST(ProfileStress, FrictionalPlaneStressIsTheForceOnEverythingAbove) {
  // The top grain slides along +x over the column for one step, so every contact carries a
  // tangential spring force. Forces between grains on the same side of a plane cancel, so the
  // crossing force equals the total contact force on the grains above it (the engine's own
  // force assembly, independent of the profile's pair loop).
  Column c(0.5);
  Particles& p = c.s.p;
  p.vx[testing::indexOf(c.s, 3)] = 0.3;
  p.vx[testing::indexOf(c.s, 1)] = 0.05;
  p.vx[testing::indexOf(c.s, 2)] = 0.1;
  testing::forcePass(c.s, c.nl, c.law, Column::kDt, true);
  bool tangential = false;
  for (double xi : c.nl.xi) tangential = tangential || std::abs(xi) > 0;
  ASSERT_TRUE(tangential);

  const GapProfile g = c.profile();
  ASSERT_EQ(g.bins.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    const double plane = g.bins[k].y;  // y_b = 0
    double fx = 0, fy = 0;
    for (size_t i = 0; i < p.size(); ++i)
      if (p.y[i] > plane) fx += p.fx[i], fy += p.fy[i];
    EXPECT_NEAR(g.bins[k].sigmaYY, fy / Column::kLx, 1e-12) << "plane " << k;
    EXPECT_NEAR(g.bins[k].sigmaXY, -fx / Column::kLx, 1e-12) << "plane " << k;
  }
  // The column resists the top grain's motion: the tangential forces push it back along -x,
  // which raises sigma_xy on the top plane above its normal-force part (kt = 0 drops f_T).
  const GapProfile normalOnly = measureGapProfile(c.inputs(), 0.0);
  EXPECT_GT(g.bins[2].sigmaXY, normalOnly.bins[2].sigmaXY + 0.01);

  // Velocities and packing fraction: A1 (y 0.97) is in bin 0, A2 (y 1.93) in bin 1, bin 2 has
  // no centre; each disk lies inside [0, 3], so its whole area is shared out among the bins.
  EXPECT_DOUBLE_EQ(g.bins[0].vx, 0.05);
  EXPECT_DOUBLE_EQ(g.bins[1].vx, 0.1);
  EXPECT_TRUE(std::isnan(g.bins[2].vx));
  EXPECT_EQ(g.bins[2].disks, 0.0);
  double area = 0;
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(g.bins[k].vxAffine, Column::kGammaDot * (k + 0.5));
    area += g.bins[k].phi * Column::kLx;
  }
  EXPECT_NEAR(area, 2 * M_PI * 0.25, 1e-12);
  EXPECT_NEAR(g.bins[0].phi * Column::kLx, diskAreaInSlab(0.97, 0.5, 0, 1), 1e-12);

  // Drag terms: -F^v_x / L_x = c_d (V_x - gamma_dot y) / L_x summed over the free disks above
  // each plane (A1 and A2 above plane 0, A2 above plane 1, none above plane 2); V_y = 0.
  const double cd = translationalDrag(), gd = Column::kGammaDot;
  const double dragA1 = cd * (0.05 - gd * c.y(1)), dragA2 = cd * (0.1 - gd * c.y(2));
  EXPECT_NEAR(g.bins[0].dragXY, (dragA1 + dragA2) / Column::kLx, 1e-12);
  EXPECT_NEAR(g.bins[1].dragXY, dragA2 / Column::kLx, 1e-12);
  EXPECT_EQ(g.bins[2].dragXY, 0.0);
  for (const auto& b : g.bins) EXPECT_EQ(b.dragYY, 0.0);

  // The integrator advances positions (the top wall's height too) after the forces: the profile
  // takes them back by v dt, so advancing changes nothing.
  for (size_t i = 0; i < p.size(); ++i) p.vy[i] = 0.2 * (i + 1), p.y[i] += p.vy[i] * Column::kDt;
  c.s.walls.topVy = p.vy[testing::indexOf(c.s, 3)];
  c.s.walls.yTop += c.s.walls.topVy * Column::kDt;
  const GapProfile moved = c.profile();
  ASSERT_EQ(moved.bins.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(moved.bins[k].sigmaYY, g.bins[k].sigmaYY, 1e-12);
    EXPECT_NEAR(moved.bins[k].phi, g.bins[k].phi, 1e-12);
    EXPECT_EQ(moved.bins[k].disks, g.bins[k].disks);
  }
}

TEST(ProfileRun, StressProfileCarriesTheWallStressesAndTheFlowIsSheared) {
  Scene sc = testing::quickScene(200, 0.5, 0.01, 4.0);
  Simulation sim(sc);
  sim.finishPreparation();
  // At every sample's step, the grains above a plane between the walls' grains are the free
  // disks (contact force = -drag on each) and the top wall: contact + drag on the plane is the
  // force of the grains on the top wall in that very step, up to rounding.
  double worst = 0;
  size_t planes = 0;
  while (!sim.done()) {
    sim.step();
    if (!sim.sampleDue()) continue;
    // The pre-shear's drag is relative to a dilating flow the profile does not subtract.
    if (sim.takeSample().preshear != 0) continue;
    const State& s = sim.state();
    const GapProfile& g = sim.profiles().profiles().back();
    const WallForces& wall = sim.lastStep().walls;
    const double bottomHighest = s.p.heightRange(Kind::BottomWall)->second;
    const double topLowest = s.p.heightRange(Kind::TopWall)->first - s.walls.topVy * sim.dt();
    for (const GapProfileBin& b : g.bins) {
      const double plane = s.walls.yBottom + b.y;
      if (plane <= bottomHighest || plane >= topLowest) continue;
      ++planes;
      worst = std::max(worst, std::abs(b.sigmaXY + b.dragXY + wall.topX / s.Lx));
      worst = std::max(worst, std::abs(b.sigmaYY + b.dragYY - wall.topY / s.Lx));
    }
  }
  EXPECT_GT(planes, 100u);
  EXPECT_LT(worst, 1e-9);  // rounding of sums of a few hundred O(1) forces

  const auto& samples = sim.samples();
  ASSERT_EQ(sim.profiles().size(), samples.size());
  // The second half: past most of the start-up dilation (see Walls.TopWallHoldsThe...).
  const double from = 0.5 * sc.strain, to = samples.back().strain;
  const GapProfile avg = sim.profiles().average(from, to);
  double p = 0, sigma = 0;
  size_t n = 0;
  for (const Sample& s : samples)
    if (s.strain > from + 1e-9) p += s.p, sigma += s.sigma, ++n;
  ASSERT_EQ(avg.samples, n);
  ASSERT_GT(n, 10u);
  p /= n, sigma /= n;

  // Interior: bins every sample has, two bins away from either wall (the walls' grains and the
  // layering next to them are not bulk).
  size_t common = 0;
  while (common < avg.bins.size() && avg.bins[common].samples == avg.samples) ++common;
  ASSERT_GE(common, 8u);
  double syy = 0, sxy = 0;
  size_t m = 0;
  for (size_t k = 2; k + 2 < common; ++k) {
    syy += avg.bins[k].sigmaYY + avg.bins[k].dragYY;
    sxy += avg.bins[k].sigmaXY + avg.bins[k].dragXY;
    ++m;
    // Packing of a dense flowing polydisperse packing, away from the wall layering.
    EXPECT_GT(avg.bins[k].phi, 0.5) << "bin " << k;
    EXPECT_LT(avg.bins[k].phi, 0.9) << "bin " << k;
  }
  syy /= m, sxy /= m;
  // 10%: the profiles are snapshots of single steps while the samples' p and sigma are means
  // over each interval (the identity above holds per step). The contact part alone does not
  // pass: while the gap still dilates and wherever the mean flow above a plane is not affine,
  // the drag term is a sizeable part (here up to ~10% of p and ~1/3 of sigma at mid-gap).
  EXPECT_NEAR(syy, p, 0.1 * p);
  EXPECT_NEAR(sxy, sigma, 0.1 * sigma);

  // Sheared: the highest bin with disks moves faster than the lowest one (the bottom bin, half
  // filled by the wall's grains, may hold no free centre at all).
  size_t low = 0, high = avg.bins.size() - 1;
  while (low < high && !(avg.bins[low].disks > 0)) ++low;
  while (high > low && !(avg.bins[high].disks > 0)) --high;
  ASSERT_LT(low, high);
  EXPECT_GT(avg.bins[high].vx, avg.bins[low].vx);

  // A checkpoint carries the series, bit for bit.
  BinaryWriter saved;
  sim.save(saved);
  BinaryReader in(saved.bytes().data(), saved.bytes().size());
  auto restored = Simulation::restore(sc, in, 1);
  ASSERT_EQ(restored->profiles().size(), sim.profiles().size());
  EXPECT_EQ(restored->profiles().strains(), sim.profiles().strains());
  const GapProfile again = restored->profiles().average(from, to);
  ASSERT_EQ(again.bins.size(), avg.bins.size());
  for (size_t k = 0; k < avg.bins.size(); ++k)
    EXPECT_EQ(std::memcmp(&again.bins[k], &avg.bins[k], sizeof(GapProfileBin)), 0);
}

GapProfile syntheticProfile(size_t bins, double value) {
  GapProfile g;
  g.samples = 1;
  for (size_t k = 0; k < bins; ++k) {
    GapProfileBin b;
    b.y = k + 0.5;
    b.vx = value * (k + 1);
    b.vxAffine = 0.1 * b.y;
    b.phi = 0.1 * value;
    b.sigmaXY = -value;
    b.sigmaYY = 2 * value;
    b.disks = value;
    g.bins.push_back(b);
  }
  return g;
}

TEST(ProfileSeries, AveragesBinByBinOverTheSamplesThatHaveTheBin) {
  GapProfileSeries series;
  series.append(0.5, syntheticProfile(3, 9.0));  // before the window
  series.append(1.0, syntheticProfile(3, 1.0));  // window (1, 2]: excluded, closes 1
  series.append(1.5, syntheticProfile(3, 1.0));
  series.append(2.0, syntheticProfile(4, 3.0));
  const GapProfile avg = series.average(1.0, 2.0);
  EXPECT_EQ(avg.samples, 2u);
  ASSERT_EQ(avg.bins.size(), 4u);
  EXPECT_DOUBLE_EQ(avg.bins[0].sigmaYY, 4.0);  // (2 + 6) / 2
  EXPECT_DOUBLE_EQ(avg.bins[3].sigmaYY, 6.0);  // only the second sample has bin 3
  EXPECT_EQ(avg.bins[0].samples, 2.0);
  EXPECT_EQ(avg.bins[3].samples, 1.0);
  // vx weighted by the disks: bin 1, (1 * 2 + 3 * 6) / (1 + 3).
  EXPECT_DOUBLE_EQ(avg.bins[1].vx, 5.0);
  EXPECT_DOUBLE_EQ(avg.bins[1].disks, 2.0);
  EXPECT_DOUBLE_EQ(avg.bins[2].y, 2.5);
  EXPECT_EQ(series.average(5.0, 6.0).bins.size(), 0u);
}

TEST(ProfileSeries, SaveLoadRoundTripAndTruncation) {
  GapProfileSeries series;
  series.append(0.05, syntheticProfile(3, 1.0));
  series.append(0.10, syntheticProfile(4, 2.0));
  GapProfile empty = syntheticProfile(2, 0.0);  // empty bins have vx = NaN
  for (auto& b : empty.bins) b.vx = std::numeric_limits<double>::quiet_NaN();
  series.append(0.15, empty);
  BinaryWriter w;
  series.save(w);
  BinaryReader r(w.bytes().data(), w.bytes().size());
  GapProfileSeries back;
  back.load(r);
  EXPECT_TRUE(r.atEnd());
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back.strains(), series.strains());
  for (size_t q = 0; q < 3; ++q) {
    const auto& a = series.profiles()[q];
    const auto& b = back.profiles()[q];
    ASSERT_EQ(a.bins.size(), b.bins.size());
    EXPECT_EQ(a.samples, b.samples);
    for (size_t k = 0; k < a.bins.size(); ++k)  // bytes equal (NaN included)
      EXPECT_EQ(std::memcmp(&a.bins[k], &b.bins[k], sizeof(GapProfileBin)), 0);
  }
  for (size_t cut : {size_t{0}, size_t{3}, w.bytes().size() / 2, w.bytes().size() - 1}) {
    BinaryReader t(w.bytes().data(), cut);
    GapProfileSeries bad;
    EXPECT_THROW(bad.load(t), CheckpointError) << "cut at " << cut;
  }
}

TEST(ProfileJson, ColumnsOfTheAverageWithNullForEmptyBins) {
  GapProfileSeries series;
  GapProfile g = syntheticProfile(3, 1.0);
  g.bins[2].vx = std::numeric_limits<double>::quiet_NaN();
  g.bins[2].disks = 0;
  series.append(1.0, g);
  const auto j = profilesJson(series, 0.0, 1.0);
  EXPECT_EQ(j.at("bin_width"), 1);
  EXPECT_EQ(j.at("samples"), 1);
  EXPECT_EQ(j.at("y").size(), 3u);
  EXPECT_DOUBLE_EQ(j.at("y")[1].get<double>(), 1.5);
  EXPECT_TRUE(j.at("vx")[2].is_null());
  EXPECT_DOUBLE_EQ(j.at("sigma_yy")[0].get<double>(), 2.0);
  for (const char* key : {"vx_affine", "phi", "sigma_xy", "from_strain", "to_strain"})
    EXPECT_TRUE(j.contains(key)) << key;
}

}  // namespace
}  // namespace shearlab
