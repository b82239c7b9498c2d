// Pebble-game rigidity (engine/analysis/rigidity.*): hand-built networks with known answers and
// random networks against the rank and the null space of the rigidity matrix.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include <unistd.h>

#include <filesystem>

#include "engine/analysis/rigidity.h"
#include "engine/io/observable_log.h"
#include "engine/physics/simulation.h"
#include "engine/run/run.h"
#include "test_support.h"

namespace shearlab {
namespace {

RigidityGraph graph(int pebbles, int bodies, std::vector<RigidityGraph::Edge> edges) {
  RigidityGraph g;
  g.pebbles = pebbles;
  g.bodies = bodies;
  g.edges = std::move(edges);
  return g;
}

constexpr int kRoll = 2, kSlide = 1;

TEST(Rigidity, TriangleOfRollingContactsIsRigid) {
  const auto r = playPebbleGame(graph(3, 3, {{0, 1, kRoll}, {1, 2, kRoll}, {0, 2, kRoll}}));
  EXPECT_EQ(r.independent, 6);
  EXPECT_EQ(r.redundant, 0);
  EXPECT_EQ(r.floppyModes, 0);
  ASSERT_EQ(r.clusters.size(), 1u);
  EXPECT_EQ(r.clusters[0], (std::vector<int32_t>{0, 1, 2}));
}

TEST(Rigidity, PairAndOpenChainAreFloppy) {
  const auto pair = playPebbleGame(graph(3, 2, {{0, 1, kRoll}}));
  EXPECT_EQ(pair.floppyModes, 1);  // the two disks roll on each other
  EXPECT_TRUE(pair.clusters.empty());
  const auto chain =
      playPebbleGame(graph(3, 5, {{0, 1, kRoll}, {1, 2, kRoll}, {2, 3, kRoll}, {3, 4, kRoll}}));
  EXPECT_EQ(chain.floppyModes, 15 - 8 - 3);
  EXPECT_TRUE(chain.clusters.empty());
}

TEST(Rigidity, SlidingContactCountsOneConstraint) {
  const auto r = playPebbleGame(graph(3, 3, {{0, 1, kRoll}, {1, 2, kRoll}, {0, 2, kSlide}}));
  EXPECT_EQ(r.independent, 5);
  EXPECT_EQ(r.floppyModes, 1);
  EXPECT_TRUE(r.clusters.empty());
}

TEST(Rigidity, TrianglesSharingADiskAreOneBody) {
  const auto r = playPebbleGame(graph(
      3, 5,
      {{0, 1, kRoll}, {1, 2, kRoll}, {0, 2, kRoll}, {2, 3, kRoll}, {3, 4, kRoll}, {2, 4, kRoll}}));
  EXPECT_EQ(r.floppyModes, 0);
  ASSERT_EQ(r.clusters.size(), 1u);
  EXPECT_EQ(r.clusters[0].size(), 5u);
}

std::vector<RigidityGraph::Edge> twoTriangles() {
  return {{0, 1, kRoll}, {1, 2, kRoll}, {0, 2, kRoll}, {3, 4, kRoll}, {4, 5, kRoll}, {3, 5, kRoll}};
}

TEST(Rigidity, TrianglesJoinedByOneRollingContactStayTwoClusters) {
  auto e = twoTriangles();
  e.push_back({2, 3, kRoll});
  const auto r = playPebbleGame(graph(3, 6, e));
  EXPECT_EQ(r.floppyModes, 1);
  ASSERT_EQ(r.clusters.size(), 2u);
  EXPECT_EQ(r.clusters[0], (std::vector<int32_t>{0, 1, 2}));
  EXPECT_EQ(r.clusters[1], (std::vector<int32_t>{3, 4, 5}));
}

TEST(Rigidity, TrianglesJoinedByRollingAndSlidingOrTwoRollingAreOne) {
  auto e = twoTriangles();
  e.push_back({2, 3, kRoll});
  e.push_back({1, 4, kSlide});
  const auto r = playPebbleGame(graph(3, 6, e));
  EXPECT_EQ(r.floppyModes, 0);
  EXPECT_EQ(r.redundant, 0);  // exactly 3 bars between two rigid bodies
  ASSERT_EQ(r.clusters.size(), 1u);
  EXPECT_EQ(r.clusters[0].size(), 6u);
  EXPECT_EQ(std::count(r.edgeCluster.begin(), r.edgeCluster.end(), 0), 8);

  e.back().bars = kRoll;
  const auto two = playPebbleGame(graph(3, 6, e));
  EXPECT_EQ(two.floppyModes, 0);
  EXPECT_EQ(two.redundant, 1);
  ASSERT_EQ(two.clusters.size(), 1u);
  EXPECT_EQ(two.clusters[0].size(), 6u);
}

TEST(Rigidity, FourCycleIsFloppyByOneAndRigidWithADiagonal) {
  std::vector<RigidityGraph::Edge> e = {{0, 1, kRoll}, {1, 2, kRoll}, {2, 3, kRoll}, {3, 0, kRoll}};
  const auto cycle = playPebbleGame(graph(3, 4, e));
  EXPECT_EQ(cycle.floppyModes, 1);
  EXPECT_TRUE(cycle.clusters.empty());
  e.push_back({0, 2, kRoll});
  const auto braced = playPebbleGame(graph(3, 4, e));
  EXPECT_EQ(braced.floppyModes, 0);
  EXPECT_EQ(braced.redundant, 1);
  ASSERT_EQ(braced.clusters.size(), 1u);
  EXPECT_EQ(braced.clusters[0].size(), 4u);
}

// A rows x cols patch of a triangular lattice (each site joined to its right, upper and
// upper-right neighbours in sheared coordinates).
RigidityGraph triangularPatch(int pebbles, int rows, int cols, int bars) {
  RigidityGraph g;
  g.pebbles = pebbles;
  g.bodies = rows * cols;
  auto id = [&](int r, int c) { return r * cols + c; };
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      if (c + 1 < cols) g.edges.push_back({id(r, c), id(r, c + 1), bars});
      if (r + 1 < rows) g.edges.push_back({id(r, c), id(r + 1, c), bars});
      if (r + 1 < rows && c + 1 < cols) g.edges.push_back({id(r, c), id(r + 1, c + 1), bars});
    }
  return g;
}

TEST(Rigidity, TriangularLatticePatchIsRigid) {
  const auto g = triangularPatch(3, 6, 7, kRoll);
  const auto r = playPebbleGame(g);
  EXPECT_EQ(r.floppyModes, 0);
  EXPECT_EQ(r.independent, 3 * g.bodies - 3);
  ASSERT_EQ(r.clusters.size(), 1u);
  EXPECT_EQ(r.clusters[0].size(), size_t(g.bodies));
  // Sliding everywhere: 1 bar per contact, ~z/2 = 3 per disk against 3 dof, and the boundary
  // has fewer: floppy.
  EXPECT_GT(playPebbleGame(triangularPatch(3, 6, 7, kSlide)).floppyModes, 0);
}

TEST(Rigidity, FrictionlessGameOnPositions) {
  // (2,3): one bar per contact, 2 dof per disk.
  const auto tri = playPebbleGame(graph(2, 3, {{0, 1, 1}, {1, 2, 1}, {0, 2, 1}}));
  EXPECT_EQ(tri.floppyModes, 0);
  ASSERT_EQ(tri.clusters.size(), 1u);
  const auto square = playPebbleGame(graph(2, 4, {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}, {3, 0, 1}}));
  EXPECT_EQ(square.floppyModes, 1);
  EXPECT_EQ(square.clusters.size(), 4u);  // each bar alone is a rigid pair
  // Two triangles sharing a vertex hinge there: two clusters sharing body 2, floppy by one.
  const auto hinge = playPebbleGame(
      graph(2, 5, {{0, 1, 1}, {1, 2, 1}, {0, 2, 1}, {2, 3, 1}, {3, 4, 1}, {2, 4, 1}}));
  EXPECT_EQ(hinge.floppyModes, 1);
  ASSERT_EQ(hinge.clusters.size(), 2u);
  EXPECT_EQ(hinge.clusters[0], (std::vector<int32_t>{0, 1, 2}));
  EXPECT_EQ(hinge.clusters[1], (std::vector<int32_t>{2, 3, 4}));
  const auto patch = playPebbleGame(triangularPatch(2, 6, 7, 1));  // z ~ 6 > 4
  EXPECT_EQ(patch.floppyModes, 0);
  ASSERT_EQ(patch.clusters.size(), 1u);
  // A square lattice patch (z ~ 4 but no diagonals) is floppy with one mode per row and column
  // beyond the first: (rows - 1) + (cols - 1) shears... all in all 2n - bars - 3.
  RigidityGraph sq;
  sq.pebbles = 2;
  sq.bodies = 16;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      if (c < 3) sq.edges.push_back({r * 4 + c, r * 4 + c + 1, 1});
      if (r < 3) sq.edges.push_back({r * 4 + c, r * 4 + c + 4, 1});
    }
  EXPECT_EQ(playPebbleGame(sq).floppyModes, 32 - 24 - 3);
}

// ---- particle level: pruning, walls, sliding flags -------------------------------------------

RigidityInput particles(std::vector<Kind> kinds, std::vector<RigidityContact> contacts,
                        bool friction) {
  RigidityInput in;
  for (Kind k : kinds) in.kind.push_back(uint8_t(k));
  in.contacts = std::move(contacts);
  in.friction = friction;
  return in;
}

TEST(Rigidity, ParticleTriangleWithADanglingDiskAndARattler) {
  const Kind F = Kind::Free;
  // 0-1-2 triangle (rolling), 3 hangs on 2, 4 has no contact.
  const auto r = analyseRigidity(particles(
      {F, F, F, F, F}, {{0, 1, false}, {1, 2, false}, {2, 0, false}, {2, 3, false}}, true));
  EXPECT_EQ(r.excluded, (std::vector<uint8_t>{0, 0, 0, 1, 1}));
  EXPECT_EQ(r.cluster, (std::vector<int32_t>{0, 0, 0, -1, -1}));
  ASSERT_EQ(r.clusters.size(), 1u);
  EXPECT_EQ(r.clusters[0].disks, 3);
  EXPECT_EQ(r.clustersWithAtLeast(3), 1);
  EXPECT_DOUBLE_EQ(r.largestShare(), 3.0 / 5.0);
  EXPECT_FALSE(r.spanning());
  // With one sliding contact the same triangle is floppy.
  const auto s =
      analyseRigidity(particles({F, F, F}, {{0, 1, false}, {1, 2, true}, {2, 0, false}}, true));
  EXPECT_TRUE(s.clusters.empty());
  EXPECT_EQ(s.floppyModes, 1);
}

TEST(Rigidity, WallStripsAreOneBodyAndARigidTriangleSpans) {
  const Kind F = Kind::Free, B = Kind::BottomWall, T = Kind::TopWall;
  // Rolling triangle 0-1-2; 0 rolls on bottom grain 3 and 1 slides on grain 4 (3 bars to the
  // bottom body); 2 rolls on top grain 5 and slides on 6 (3 bars to the top body).
  const std::vector<Kind> kinds = {F, F, F, B, B, T, T};
  std::vector<RigidityContact> c = {{0, 1, false}, {1, 2, false}, {2, 0, false}, {0, 3, false},
                                    {1, 4, true},  {2, 5, false}, {2, 6, true}};
  const auto r = analyseRigidity(particles(kinds, c, true));
  EXPECT_EQ(r.bodies, 5);  // three disks, two walls
  EXPECT_EQ(r.floppyModes, 0);
  EXPECT_EQ(r.redundantBars, 0);
  ASSERT_EQ(r.clusters.size(), 1u);
  EXPECT_TRUE(r.clusters[0].bottom && r.clusters[0].top);
  EXPECT_TRUE(r.spanning());
  EXPECT_EQ(r.cluster, (std::vector<int32_t>(7, 0)));
  // A fourth bar to the top is one too many; one bar fewer (both bottom contacts sliding)
  // lets the triangle turn on the bottom wall: the walls no longer hold each other.
  c[6].sliding = false;
  const auto over = analyseRigidity(particles(kinds, c, true));
  EXPECT_EQ(over.redundantBars, 1);
  EXPECT_EQ(std::count(over.redundant.begin(), over.redundant.end(), 1), 1);
  EXPECT_TRUE(over.spanning());
  c[3].sliding = true;
  const auto loose = analyseRigidity(particles(kinds, c, true));
  EXPECT_FALSE(loose.spanning());
  EXPECT_EQ(loose.floppyModes, 1);
  ASSERT_EQ(loose.clusters.size(), 1u);  // the triangle with the top wall
  EXPECT_TRUE(loose.clusters[0].top);
  EXPECT_EQ(loose.cluster[3], -1);  // the bottom wall is alone
}

TEST(Rigidity, FrictionlessColumnSpansWhenEveryVertexHasTwoBars) {
  const Kind F = Kind::Free, B = Kind::BottomWall, T = Kind::TopWall;
  // Henneberg build-up from the bottom strip {3, 4}: 0 on 3, 4; 1 on 0, 4; 2 on 0, 1; top
  // grain 5 on 1, 2; top grain 6 on 2 (and 5 through the strip).
  const std::vector<Kind> kinds = {F, F, F, B, B, T, T};
  const auto r = analyseRigidity(particles(kinds,
                                           {{0, 3, true},
                                            {0, 4, true},
                                            {1, 0, true},
                                            {1, 4, true},
                                            {2, 0, true},
                                            {2, 1, true},
                                            {2, 5, true},
                                            {1, 5, true},
                                            {2, 6, true}},
                                           false));
  EXPECT_EQ(r.floppyModes, 0);
  EXPECT_EQ(r.redundantBars, 0);
  EXPECT_TRUE(r.spanning());
  EXPECT_EQ(r.cluster, (std::vector<int32_t>(7, 0)));
}

TEST(Rigidity, FrictionlessDiskWithOneContactOnAWallIsNotRigidWithIt) {
  const Kind F = Kind::Free, B = Kind::BottomWall;
  // 0 and 1 each touch one bottom grain and each other: a 4-bar linkage with the strip.
  const auto r = analyseRigidity(
      particles({F, F, B, B, B}, {{0, 2, true}, {1, 3, true}, {0, 1, true}}, false));
  EXPECT_EQ(r.floppyModes, 1);
  EXPECT_EQ(r.clustersWithAtLeast(3), 0);
  EXPECT_FALSE(r.spanning());
  for (const auto& c : r.clusters) EXPECT_TRUE(c.disks == 0 || !c.bottom);
}

// ---- random networks against the rigidity matrix --------------------------------------------

struct Network {
  RigidityGraph g;
  std::vector<Eigen::Vector2d> pos;
};

// Bodies at random points, joined when closer than `range`: a contact-like network with mean
// degree ~ density * pi range^2. Each edge rolls with probability pRoll.
Network randomNetwork(int n, double degree, double pRoll, int pebbles, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  Network net;
  net.g.pebbles = pebbles;
  net.g.bodies = n;
  const double side = std::sqrt(double(n));
  for (int i = 0; i < n; ++i) net.pos.push_back({u(rng) * side, u(rng) * side});
  const double range = std::sqrt(degree / M_PI);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if ((net.pos[i] - net.pos[j]).norm() < range)
        net.g.edges.push_back({i, j, pebbles == 3 && u(rng) < pRoll ? 2 : 1});
  std::shuffle(net.g.edges.begin(), net.g.edges.end(), rng);
  return net;
}

// Rows of the rigidity matrix at a generic realisation. (3,3): body velocities (V, omega); a
// contact at point c with normal n constrains the normal relative velocity of the two bodies'
// material at c and, when rolling, the tangential one: the bars of a contact meet at c, as for
// touching disks, but c and n are random so that the realisation is generic. (2,3): one bar
// along the line of centres.
Eigen::MatrixXd rigidityMatrix(const Network& net, std::mt19937_64& rng) {
  std::normal_distribution<double> gauss(0, 1);
  const int k = net.g.pebbles;
  int rows = 0;
  for (const auto& e : net.g.edges) rows += e.bars;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(rows, k * net.g.bodies);
  int row = 0;
  for (const auto& e : net.g.edges) {
    const Eigen::Vector2d pa = net.pos[e.a], pb = net.pos[e.b];
    if (k == 2) {
      const Eigen::Vector2d d = (pb - pa).normalized();
      M.block<1, 2>(row, 2 * e.b) = d.transpose();
      M.block<1, 2>(row, 2 * e.a) = -d.transpose();
      ++row;
      continue;
    }
    const Eigen::Vector2d c = 0.5 * (pa + pb) + 0.3 * Eigen::Vector2d(gauss(rng), gauss(rng));
    Eigen::Vector2d n(gauss(rng), gauss(rng));
    n.normalize();
    const Eigen::Vector2d t(-n.y(), n.x());
    for (int b = 0; b < e.bars; ++b, ++row) {
      const Eigen::Vector2d d = b == 0 ? n : t;
      // velocity of body q's material at c: V_q + omega_q z x (c - p_q)
      auto put = [&](int q, const Eigen::Vector2d& p, double sign) {
        const Eigen::Vector2d arm(-(c - p).y(), (c - p).x());
        M(row, 3 * q) += sign * d.x();
        M(row, 3 * q + 1) += sign * d.y();
        M(row, 3 * q + 2) += sign * d.dot(arm);
      };
      put(e.b, pb, 1);
      put(e.a, pa, -1);
    }
  }
  return M;
}

// Rigid motions of body b relative to body a that a velocity field must respect when the two
// are mutually rigid, as rows acting on the velocity vector.
Eigen::MatrixXd relativeMotion(const Network& net, int a, int b) {
  const int k = net.g.pebbles;
  if (k == 2) {  // the distance a-b stays fixed
    Eigen::MatrixXd R = Eigen::MatrixXd::Zero(1, 2 * net.g.bodies);
    const Eigen::Vector2d d = net.pos[b] - net.pos[a];
    R.block<1, 2>(0, 2 * b) = d.transpose();
    R.block<1, 2>(0, 2 * a) = -d.transpose();
    return R;
  }
  // omega_b = omega_a and V_b = V_a + omega_a z x (p_b - p_a)
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(3, 3 * net.g.bodies);
  const Eigen::Vector2d r = net.pos[b] - net.pos[a];
  R(0, 3 * b + 2) = 1, R(0, 3 * a + 2) = -1;
  R(1, 3 * b) = 1, R(1, 3 * a) = -1, R(1, 3 * a + 2) = r.y();
  R(2, 3 * b + 1) = 1, R(2, 3 * a + 1) = -1, R(2, 3 * a + 2) = -r.x();
  return R;
}

// Returns the rigid and the floppy pairs checked.
std::pair<int, int> checkAgainstRigidityMatrix(int n, double degree, double pRoll, int pebbles,
                                               uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Network net = randomNetwork(n, degree, pRoll, pebbles, rng);
  const auto game = playPebbleGame(net.g);
  const Eigen::MatrixXd M = rigidityMatrix(net, rng);
  Eigen::BDCSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  // Generic rank: singular values of a random realisation are either O(1e-13) of the largest
  // (round-off, cols ~ 600) or well above 1e-7 of it; demand that gap, then count.
  const double smax = s.size() ? s(0) : 1.0;
  int rank = 0;
  for (int q = 0; q < s.size(); ++q) {
    if (s(q) > 1e-7 * smax) {
      ++rank;
    } else {
      EXPECT_LT(s(q), 1e-10 * smax) << "no clear gap in the singular values";
    }
  }
  SCOPED_TRACE("n " + std::to_string(n) + " degree " + std::to_string(degree) + " pebbles " +
               std::to_string(pebbles));
  EXPECT_EQ(game.independent, rank);
  int64_t bars = 0;
  for (const auto& e : net.g.edges) bars += e.bars;
  EXPECT_EQ(game.independent + game.redundant, bars);

  // Connected components for the trivial motions.
  std::vector<int> comp(n, -1);
  int comps = 0;
  std::vector<std::vector<int>> adj(n);
  for (const auto& e : net.g.edges) adj[e.a].push_back(e.b), adj[e.b].push_back(e.a);
  std::vector<int> sizes;
  for (int i = 0; i < n; ++i) {
    if (comp[i] >= 0) continue;
    std::vector<int> st = {i};
    comp[i] = comps;
    int size = 0;
    while (!st.empty()) {
      const int a = st.back();
      st.pop_back();
      ++size;
      for (int b : adj[a])
        if (comp[b] < 0) comp[b] = comps, st.push_back(b);
    }
    sizes.push_back(size);
    ++comps;
  }
  int64_t trivial = 0;
  for (int sz : sizes) trivial += std::min(3, pebbles * sz);
  EXPECT_EQ(game.floppyModes, int64_t(pebbles) * n - rank - trivial);

  // Clusters: a, b are mutually rigid iff every velocity field in the null space moves them
  // as one rigid body. Checked for every pair joined by an edge and for random pairs.
  const Eigen::MatrixXd null = svd.matrixV().rightCols(M.cols() - rank);
  std::vector<std::set<int>> clustersOf(n);
  for (size_t c = 0; c < game.clusters.size(); ++c)
    for (int b : game.clusters[c]) clustersOf[b].insert(int(c));
  auto together = [&](int a, int b) {
    for (int c : clustersOf[a])
      if (clustersOf[b].count(c)) return true;
    return false;
  };
  std::vector<std::pair<int, int>> pairs;
  for (const auto& e : net.g.edges) pairs.push_back({e.a, e.b});
  std::uniform_int_distribution<int> pick(0, n - 1);
  for (int q = 0; q < 300; ++q) pairs.push_back({pick(rng), pick(rng)});
  int rigidPairs = 0, floppyPairs = 0;
  for (auto [a, b] : pairs) {
    if (a == b) continue;
    const double moved = (relativeMotion(net, a, b) * null).cwiseAbs().maxCoeff();
    const bool rigid = null.cols() == 0 || moved < 1e-7;
    (rigid ? rigidPairs : floppyPairs)++;
    EXPECT_EQ(together(a, b), rigid) << "bodies " << a << ", " << b << " moved " << moved;
  }
  return {rigidPairs, floppyPairs};
}

TEST(Rigidity, RandomFrictionalNetworksMatchTheRigidityMatrix) {
  // From floppy (few, mostly sliding contacts) to rigid (many rolling ones).
  uint64_t seed = 1;
  int rigid = 0, floppy = 0;
  struct Case {
    int n;
    double degree, pRoll;
  };
  std::vector<Case> cases = {{200, 3.5, 0.9}, {200, 5.0, 0.3}};  // a dense SVD each: ~1 s
  for (int n : {30, 100})
    for (double degree : {2.5, 3.5, 5.0})
      for (double pRoll : {0.3, 0.9}) cases.push_back({n, degree, pRoll});
  for (const auto& c : cases) {
    const auto [r, f] = checkAgainstRigidityMatrix(c.n, c.degree, c.pRoll, 3, seed++);
    rigid += r, floppy += f;
  }
  // Both answers occur often, so the cluster check is not vacuous.
  EXPECT_GT(rigid, 200);
  EXPECT_GT(floppy, 200);
}

TEST(Rigidity, RandomFrictionlessNetworksMatchTheRigidityMatrix) {
  uint64_t seed = 100;
  int rigid = 0, floppy = 0;
  for (int n : {30, 120, 200})
    for (double degree : {3.0, 4.0, 5.5}) {
      const auto [r, f] = checkAgainstRigidityMatrix(n, degree, 0, 2, seed++);
      rigid += r, floppy += f;
    }
  EXPECT_GT(rigid, 200);
  EXPECT_GT(floppy, 200);
}

// ---- in a simulation ------------------------------------------------------------------------

TEST(Rigidity, SampleKeysOnlyWhereTheSceneAsksAndEqualToTheSnapshotAnalysis) {
  Scene sc = testing::quickScene(150, 0.5, 0.01, 0.4);
  sc.rigidity_every = 0.1;
  Simulation sim(sc);
  sim.finishPreparation();
  int analysed = 0;
  while (!sim.done()) {
    sim.step();
    if (!sim.sampleDue()) continue;
    const Sample& s = sim.takeSample();
    const long k = std::lround(s.strain / sc.sample_every);  // sample number along the shear
    if (k % 2 != 0) {  // 0.05, 0.15, ...: no multiple of 0.1 crossed
      EXPECT_TRUE(std::isnan(s.rigid_clusters)) << s.strain;
      continue;
    }
    ++analysed;
    // The engine analyses its own neighbour list; the renderer the snapshot: same answer.
    const RigidityResult r = analyseRigidity(rigidityInput(*sim.snapshot()));
    EXPECT_EQ(s.rigid_clusters, double(r.clustersWithAtLeast(3)));
    EXPECT_DOUBLE_EQ(s.rigid_largest_share, r.largestShare());
    EXPECT_EQ(s.rigid_spanning, r.spanning() ? 1.0 : 0.0);
    const auto snap = sim.snapshot();
    const double turn = rigidRotation(
        r, {snap->x, snap->y, snap->vx, snap->vy, snap->kind, snap->Lx}, sc.gammaDot());
    if (std::isnan(turn))
      EXPECT_TRUE(std::isnan(s.rigid_rotation));
    else
      EXPECT_NEAR(s.rigid_rotation, turn, 1e-9) << "engine order and snapshot order agree";
    EXPECT_EQ(r.freeDisks, 150);
    EXPECT_EQ(r.independent + r.redundantBars, [&] {
      int64_t bars = 0;  // every kept contact's bars are either independent or redundant
      const auto snap = sim.snapshot();
      for (const auto& c : snap->contacts)
        if (!r.excluded[c.i] && !r.excluded[c.j]) bars += c.sliding ? 1 : 2;
      return bars;
    }());
  }
  EXPECT_EQ(analysed, 4);

  sc.rigidity_every = 0;  // the default: never
  Simulation off(sc);
  off.finishPreparation();
  off.advance(off.shearSteps());
  for (const Sample& s : off.samples()) EXPECT_TRUE(std::isnan(s.rigid_spanning));
}

// ---- cluster kinematics and sizes ----------------------------------------------------------

// A result with the given cluster of each particle (-1: none), all particles free disks.
RigidityResult withClusters(const std::vector<int32_t>& cluster) {
  RigidityResult r;
  r.cluster = cluster;
  int32_t count = 0;
  for (int32_t c : cluster) count = std::max(count, c + 1);
  r.clusters.resize(count);
  for (int32_t c : cluster)
    if (c >= 0) ++r.clusters[c].disks;
  r.excluded.assign(cluster.size(), 0);
  return r;
}

TEST(Rigidity, ABlockTurningAtOmegaIsMeasuredAgainstTheAffineSpinAcrossTheSeam) {
  const double Lx = 10, gammaDot = 0.4, omega = 0.3, Vx = 1.5, Vy = -0.2;
  std::vector<double> x, y, vx, vy;
  std::vector<int32_t> cluster;
  for (int a = 0; a < 4; ++a)  // a 4 x 3 block whose x straddles the seam at 0 = Lx
    for (int b = 0; b < 3; ++b) {
      const double px = -1.5 + a, py = 2.0 + b;  // relative to the block's centre (0, 3)
      x.push_back(px < 0 ? px + Lx : px);
      y.push_back(py);
      vx.push_back(Vx - omega * (py - 3.0));
      vy.push_back(Vy + omega * px);
      cluster.push_back(0);
    }
  for (int a = 0; a < 5; ++a) {  // a small cluster that spins wildly: below the size cut
    x.push_back(5 + a);
    y.push_back(7);
    vx.push_back(0);
    vy.push_back(100.0 * a);
    cluster.push_back(1);
  }
  const std::vector<uint8_t> kind(x.size(), uint8_t(Kind::Free));
  const RigidityResult r = withClusters(cluster);
  EXPECT_NEAR(rigidRotation(r, {x, y, vx, vy, kind, Lx}, gammaDot, 10),
              (omega + gammaDot / 2) / gammaDot, 1e-12);
  EXPECT_TRUE(std::isnan(rigidRotation(r, {x, y, vx, vy, kind, Lx}, gammaDot, 20)))
      << "no cluster is large enough";
  // Turning with the flow's vorticity reads 0.
  for (size_t i = 0; i < 12; ++i) {
    const double px = std::remainder(x[i] - 0.0, Lx) + 0.0, py = y[i] - 3.0;
    vx[i] = Vx + (gammaDot / 2) * py;
    vy[i] = Vy - (gammaDot / 2) * px;
  }
  EXPECT_NEAR(rigidRotation(r, {x, y, vx, vy, kind, Lx}, gammaDot, 10), 0.0, 1e-12);
}

TEST(Rigidity, ClusterSizesAreCountedInBinsOfPowersOfTwo) {
  std::vector<int32_t> cluster;
  int id = 0;
  for (int size : {40, 9, 5, 3, 3, 2}) {
    for (int k = 0; k < size; ++k) cluster.push_back(id);
    ++id;
  }
  cluster.push_back(-1);  // a floppy disk
  std::vector<int64_t> lower;
  const std::vector<int64_t> counts = clusterSizeHistogram(withClusters(cluster), lower);
  EXPECT_EQ(lower, (std::vector<int64_t>{3, 4, 8, 16, 32}));
  EXPECT_EQ(counts, (std::vector<int64_t>{2, 1, 1, 0, 1}));
}

TEST(Rigidity, TheLogCarriesASizeHistogramWithEachAnalysedSample) {
  Scene sc = testing::quickScene(150, 0.5, 0.01, 0.4);
  sc.rigidity_every = 0.1;
  RunStart start;
  start.folder = (std::filesystem::temp_directory_path() /
                  ("shearlab_rigid_log_" + std::to_string(::getpid())))
                     .string();
  start.force = true;
  start.threads = 1;
  auto run = Run::create(sc, start);
  while (!run->advance(1 << 20).done) {
  }
  run->checkpoint();
  const LogContents log = readObservableLog(run->path("observables.jsonl"));
  int histograms = 0;
  for (const auto& e : log.events) {
    if (e.value("event", "") != "rigid_sizes") continue;
    ++histograms;
    int64_t total = 0;
    for (int64_t c : e.at("counts").get<std::vector<int64_t>>()) total += c;
    const auto same = std::find_if(log.samples.begin(), log.samples.end(), [&](const Sample& s) {
      return s.step == e.at("step").get<int64_t>();
    });
    ASSERT_NE(same, log.samples.end());
    EXPECT_EQ(double(total), same->rigid_clusters) << "the histogram counts the sample's clusters";
  }
  EXPECT_EQ(histograms, 4);
}

}  // namespace
}  // namespace shearlab
