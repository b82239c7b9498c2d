#include "rigidity.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace shearlab {
namespace {

constexpr int kTrivial = 3;  // l: rigid motions in the plane

// The (k, 3) pebble game on a multigraph. Accepted bars are arcs out of the body whose pebble
// covers them; a search moves a free pebble to its start by reversing the arcs of its path.
class PebbleGame {
 public:
  PebbleGame(int32_t n, int k)
      : k_(k), peb_(n, k), pinned_(n, 0), out_(n), seen_(n, 0), parent_(n, -1) {}

  // Plays one bar u-v; true when it is independent.
  bool addBar(int32_t u, int32_t v) {
    pinned_[u] = pinned_[v] = k_;  // searches may not take u's or v's pebbles
    bool ok = true;
    while (peb_[u] + peb_[v] < kTrivial + 1)
      if (!gather(u) && !gather(v)) {
        ok = false;
        break;
      }
    pinned_[u] = pinned_[v] = 0;
    if (!ok) return false;
    const int32_t from = peb_[u] > 0 ? u : v;
    --peb_[from];
    out_[from].push_back(from == u ? v : u);
    return true;
  }

  // Moves one free, unpinned pebble of another body to x; false when there is none within
  // x's reach (visited() then holds that reach).
  bool gather(int32_t x) {
    ++stamp_;
    visited_.clear();
    stack_.clear();
    stack_.push_back(x);
    seen_[x] = stamp_;
    parent_[x] = -1;
    while (!stack_.empty()) {
      const int32_t a = stack_.back();
      stack_.pop_back();
      visited_.push_back(a);
      if (a != x && peb_[a] > pinned_[a]) {
        moveAlongPath(x, a);
        return true;
      }
      for (int32_t b : out_[a])
        if (seen_[b] != stamp_) {
          seen_[b] = stamp_;
          parent_[b] = a;
          stack_.push_back(b);
        }
    }
    return false;
  }

  int free(int32_t v) const { return peb_[v]; }
  int& pin(int32_t v) { return pinned_[v]; }
  const std::vector<int32_t>& visited() const { return visited_; }

 private:
  void moveAlongPath(int32_t x, int32_t y) {
    --peb_[y];
    ++peb_[x];
    for (int32_t b = y; b != x;) {
      const int32_t a = parent_[b];
      auto& o = out_[a];
      *std::find(o.begin(), o.end(), b) = o.back();
      o.pop_back();
      out_[b].push_back(a);
      b = a;
    }
  }

  int k_;
  std::vector<int> peb_, pinned_;
  std::vector<std::vector<int32_t>> out_;
  std::vector<uint32_t> seen_;
  uint32_t stamp_ = 0;
  std::vector<int32_t> parent_, stack_, visited_;
};

struct Adjacency {
  std::vector<int32_t> start;
  std::vector<std::pair<int32_t, int32_t>> nbr;  // (body, edge)
  Adjacency(const RigidityGraph& g) : start(g.bodies + 1, 0), nbr(2 * g.edges.size()) {
    for (const auto& e : g.edges) ++start[e.a + 1], ++start[e.b + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<int32_t> fill(start.begin(), start.end() - 1);
    for (size_t q = 0; q < g.edges.size(); ++q) {
      const auto& e = g.edges[q];
      nbr[fill[e.a]++] = {e.b, int32_t(q)};
      nbr[fill[e.b]++] = {e.a, int32_t(q)};
    }
  }
};

int32_t findRoot(std::vector<int32_t>& up, int32_t a) {
  while (up[a] != a) a = up[a] = up[up[a]];
  return a;
}

}  // namespace

PebbleGameResult playPebbleGame(const RigidityGraph& g) {
  if (g.pebbles != 2 && g.pebbles != 3) throw std::invalid_argument("pebbles must be 2 or 3");
  const int32_t n = g.bodies;
  const int k = g.pebbles;
  PebbleGameResult r;
  PebbleGame game(n, k);
  r.independentBars.assign(g.edges.size(), 0);
  for (size_t q = 0; q < g.edges.size(); ++q) {
    const auto& e = g.edges[q];
    // A second bar between the same bodies is redundant whenever the first one was.
    for (int b = 0; b < e.bars; ++b) {
      if (!game.addBar(e.a, e.b)) break;
      ++r.independentBars[q];
    }
    r.independent += r.independentBars[q];
    r.redundant += e.bars - r.independentBars[q];
  }

  std::vector<int32_t> up(n);
  std::iota(up.begin(), up.end(), 0);
  for (const auto& e : g.edges) up[findRoot(up, e.a)] = findRoot(up, e.b);
  std::vector<int64_t> componentSize(n, 0);
  for (int32_t v = 0; v < n; ++v) ++componentSize[findRoot(up, v)];
  int64_t trivial = 0;
  for (int32_t v = 0; v < n; ++v)
    if (componentSize[v] > 0) trivial += std::min<int64_t>(kTrivial, k * componentSize[v]);
  r.floppyModes = int64_t(k) * n - r.independent - trivial;

  // Rigid components by pinning l pebbles on a tight seed and growing over neighbours.
  const Adjacency adj(g);
  r.edgeCluster.assign(g.edges.size(), -1);
  std::vector<int32_t> member(n, -1), tested(n, -1);  // round stamps
  std::vector<int32_t> done(n, 0);  // (3,3): body already placed (components partition)
  std::vector<int32_t> members, queue;
  int32_t round = 0;
  auto grow = [&](const std::vector<int32_t>& seed) {
    members.assign(seed.begin(), seed.end());
    queue = members;
    for (int32_t s : seed) member[s] = round;
    while (!queue.empty()) {
      const int32_t x = queue.back();
      queue.pop_back();
      for (int32_t q = adj.start[x]; q < adj.start[x + 1]; ++q) {
        const int32_t w = adj.nbr[q].first;
        if (member[w] == round || tested[w] == round || done[w]) continue;
        tested[w] = round;
        if (game.free(w) > game.pin(w) || game.gather(w)) continue;  // w moves: floppy
        for (int32_t y : game.visited())  // the failed region is tight: all rigid with the seed
          if (member[y] != round) member[y] = round, members.push_back(y), queue.push_back(y);
      }
    }
  };
  if (k == 3) {
    for (int32_t s = 0; s < n; ++s) {
      if (done[s] || adj.start[s] == adj.start[s + 1]) continue;
      while (game.free(s) < kTrivial)
        if (!game.gather(s)) throw std::logic_error("pebble game: cannot pin a body");
      game.pin(s) = kTrivial;
      grow({s});
      game.pin(s) = 0;
      for (int32_t y : members) done[y] = 1;
      if (members.size() >= 2) {
        std::sort(members.begin(), members.end());
        r.clusters.push_back(members);
      }
      ++round;
    }
    std::vector<int32_t> bodyCluster(n, -1);
    for (size_t c = 0; c < r.clusters.size(); ++c)
      for (int32_t b : r.clusters[c]) bodyCluster[b] = int32_t(c);
    for (size_t q = 0; q < g.edges.size(); ++q)
      if (bodyCluster[g.edges[q].a] >= 0 && bodyCluster[g.edges[q].a] == bodyCluster[g.edges[q].b])
        r.edgeCluster[q] = bodyCluster[g.edges[q].a];
  } else {
    for (size_t e = 0; e < g.edges.size(); ++e) {
      if (r.edgeCluster[e] >= 0) continue;
      const int32_t u = g.edges[e].a, v = g.edges[e].b;
      while (game.free(u) < 2)
        if (!game.gather(u)) throw std::logic_error("pebble game: cannot pin an edge");
      game.pin(u) = 2;
      while (game.free(v) < 1)
        if (!game.gather(v)) throw std::logic_error("pebble game: cannot pin an edge");
      game.pin(v) = 1;
      grow({u, v});
      game.pin(u) = game.pin(v) = 0;
      const int32_t id = int32_t(r.clusters.size());
      for (int32_t x : members)
        for (int32_t q = adj.start[x]; q < adj.start[x + 1]; ++q)
          if (member[adj.nbr[q].first] == round) r.edgeCluster[adj.nbr[q].second] = id;
      std::sort(members.begin(), members.end());
      r.clusters.push_back(members);
      ++round;
    }
  }
  return r;
}

RigidityInput rigidityInput(const Snapshot& s) {
  RigidityInput in;
  in.kind = s.kind;
  in.friction = s.mu_p > 0;
  in.contacts.reserve(s.contacts.size());
  // Every snapshot contact, so indices match Snapshot::contacts (snapshot() lists fn > 0 only).
  for (const auto& c : s.contacts) in.contacts.push_back({c.i, c.j, c.sliding});
  return in;
}

RigidityInput rigidityInput(const State& s, const NeighborList& nl, bool friction) {
  RigidityInput in;
  in.kind = s.p.kind;
  in.friction = friction;
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int32_t q = nl.start[i]; q < nl.start[i + 1]; ++q) {
      const PairState& ps = nl.pairs[q];
      if (ps.fn > 0) in.contacts.push_back({int32_t(i), ps.partner, ps.sliding != 0});
    }
  return in;
}

int64_t RigidityResult::clustersWithAtLeast(int32_t disks) const {
  return std::count_if(clusters.begin(), clusters.end(),
                       [&](const RigidClusterInfo& c) { return c.disks >= disks; });
}

double RigidityResult::largestShare() const {
  if (freeDisks == 0 || clusters.empty()) return 0;
  return double(clusters.front().disks) / double(freeDisks);
}

bool RigidityResult::spanning() const {
  return std::any_of(clusters.begin(), clusters.end(),
                     [](const RigidClusterInfo& c) { return c.bottom && c.top; });
}

RigidityResult analyseRigidity(const RigidityInput& in) {
  const size_t n = in.kind.size();
  auto isFree = [&](int32_t i) { return in.kind[i] == uint8_t(Kind::Free); };
  RigidityResult r;
  r.friction = in.friction;
  r.cluster.assign(n, -1);
  r.excluded.assign(n, 0);
  r.redundant.assign(in.contacts.size(), 0);

  // Disks with fewer than 2 contacts can never be rigid with anything and never make anything
  // else rigid; removing them (repeatedly) changes no cluster and keeps the game small.
  std::vector<int32_t> degree(n, 0), cstart(n + 1, 0), cnbr;
  for (const auto& c : in.contacts) ++degree[c.i], ++degree[c.j];
  for (size_t i = 0; i < n; ++i) cstart[i + 1] = cstart[i] + degree[i];
  cnbr.resize(cstart[n]);
  {
    std::vector<int32_t> fill(cstart.begin(), cstart.end() - 1);
    for (const auto& c : in.contacts) cnbr[fill[c.i]++] = c.j, cnbr[fill[c.j]++] = c.i;
  }
  std::vector<int32_t> prune;
  for (size_t i = 0; i < n; ++i)
    if (isFree(int32_t(i))) {
      ++r.freeDisks;
      if (degree[i] < 2) r.excluded[i] = 1, prune.push_back(int32_t(i));
    }
  while (!prune.empty()) {
    const int32_t i = prune.back();
    prune.pop_back();
    for (int32_t q = cstart[i]; q < cstart[i + 1]; ++q) {
      const int32_t j = cnbr[q];
      if (isFree(j) && !r.excluded[j] && --degree[j] < 2) r.excluded[j] = 1, prune.push_back(j);
    }
  }

  // Bodies: included free disks; walls as one body each (3,3) or as their touched grains (2,3).
  RigidityGraph g;
  g.pebbles = in.friction ? 3 : 2;
  std::vector<int32_t> body(n, -1);
  std::vector<uint8_t> bodyIsDisk;
  auto newBody = [&](bool disk) {
    bodyIsDisk.push_back(disk);
    return g.bodies++;
  };
  for (size_t i = 0; i < n; ++i)
    if (isFree(int32_t(i)) && !r.excluded[i]) body[i] = newBody(true), ++r.includedDisks;
  int32_t wallBody[3] = {-1, -1, -1};  // by Kind
  std::vector<int32_t> wallGrains[3];
  std::vector<int32_t> edgeContact;
  auto bodyOf = [&](int32_t i) {
    if (body[i] >= 0) return body[i];
    const int w = in.kind[i];
    if (in.friction) {
      if (wallBody[w] < 0) wallBody[w] = newBody(false);
      return body[i] = wallBody[w];
    }
    wallGrains[w].push_back(i);
    return body[i] = newBody(false);
  };
  std::vector<RigidityGraph::Edge> contactEdges;
  for (size_t c = 0; c < in.contacts.size(); ++c) {
    const auto& ct = in.contacts[c];
    if (r.excluded[ct.i] || r.excluded[ct.j]) continue;
    if (!isFree(ct.i) && !isFree(ct.j)) continue;  // walls do not constrain each other
    const int32_t a = bodyOf(ct.i), b = bodyOf(ct.j);
    if (a == b) continue;
    contactEdges.push_back({a, b, in.friction && !ct.sliding ? 2 : 1});
    edgeContact.push_back(int32_t(c));
  }
  // (2,3): each new wall grain joins the previous two by bars, which makes the strip rigid
  // (Henneberg steps); played first so that redundancy falls on the contacts.
  int32_t wallEdge[3] = {-1, -1, -1};
  for (int w = 1; w <= 2; ++w) {
    const auto& gr = wallGrains[w];
    for (size_t q = 1; q < gr.size(); ++q) {
      if (wallEdge[w] < 0) wallEdge[w] = int32_t(g.edges.size());
      g.edges.push_back({body[gr[q]], body[gr[q - 1]], 1});
      if (q >= 2) g.edges.push_back({body[gr[q]], body[gr[q - 2]], 1});
    }
  }
  const size_t firstContactEdge = g.edges.size();
  g.edges.insert(g.edges.end(), contactEdges.begin(), contactEdges.end());

  const PebbleGameResult game = playPebbleGame(g);
  r.bodies = g.bodies;
  r.floppyModes = game.floppyModes;
  for (size_t q = firstContactEdge; q < g.edges.size(); ++q) {
    const int32_t c = edgeContact[q - firstContactEdge];
    r.independent += game.independentBars[q];
    r.redundantBars += g.edges[q].bars - game.independentBars[q];
    r.redundant[c] = game.independentBars[q] < g.edges[q].bars;
  }

  // The component that is each wall: its body (3,3), or that of its triangulation (2,3).
  std::vector<int32_t> bodyCluster(g.bodies, -1);
  for (size_t c = 0; c < game.clusters.size(); ++c)
    for (int32_t b : game.clusters[c])
      if (bodyCluster[b] < 0 || game.clusters[c].size() > game.clusters[bodyCluster[b]].size())
        bodyCluster[b] = int32_t(c);
  int32_t wallCluster[3] = {-1, -1, -1};
  for (int w = 1; w <= 2; ++w)
    wallCluster[w] = in.friction ? (wallBody[w] >= 0 ? bodyCluster[wallBody[w]] : -1)
                                 : (wallEdge[w] >= 0 ? game.edgeCluster[wallEdge[w]] : -1);

  std::vector<RigidClusterInfo> info(game.clusters.size());
  for (size_t c = 0; c < game.clusters.size(); ++c) {
    for (int32_t b : game.clusters[c]) info[c].disks += bodyIsDisk[b];
    info[c].bottom = wallCluster[1] == int32_t(c);
    info[c].top = wallCluster[2] == int32_t(c);
  }
  std::vector<int32_t> order(info.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
    if (info[a].disks != info[b].disks) return info[a].disks > info[b].disks;
    return game.clusters[a].size() > game.clusters[b].size();
  });
  std::vector<int32_t> rank(info.size());
  for (size_t q = 0; q < order.size(); ++q)
    rank[order[q]] = int32_t(q), r.clusters.push_back(info[order[q]]);

  // A free disk in several (2,3) components takes the highest ranked (most disks).
  std::vector<int32_t> best(g.bodies, -1);
  for (size_t c = 0; c < game.clusters.size(); ++c)
    for (int32_t b : game.clusters[c])
      if (best[b] < 0 || rank[c] < best[b]) best[b] = rank[c];
  for (size_t i = 0; i < n; ++i) {
    if (isFree(int32_t(i))) {
      if (body[i] >= 0) r.cluster[i] = best[body[i]];
    } else if (in.kind[i] <= 2 && wallCluster[in.kind[i]] >= 0) {
      r.cluster[i] = rank[wallCluster[in.kind[i]]];
    }
  }
  return r;
}

double rigidRotation(const RigidityResult& r, const Kinematics& k, double gammaDot,
                     int32_t minDisks) {
  if (!(gammaDot != 0)) return NAN;
  const size_t n = r.cluster.size();
  std::vector<std::vector<size_t>> members(r.clusters.size());
  for (size_t i = 0; i < n; ++i)
    if (r.cluster[i] >= 0 && k.kind[i] == uint8_t(Kind::Free) &&
        r.clusters[r.cluster[i]].disks >= minDisks)
      members[r.cluster[i]].push_back(i);
  double weighted = 0, weights = 0;
  for (const auto& m : members) {
    if (m.size() < static_cast<size_t>(std::max(minDisks, 2))) continue;
    // Positions relative to the first member by the minimum image, then about their centre.
    const double x0 = k.x[m[0]], y0 = k.y[m[0]];
    std::vector<double> dx(m.size()), dy(m.size());
    double cx = 0, cy = 0, cvx = 0, cvy = 0;
    for (size_t a = 0; a < m.size(); ++a) {
      double d = k.x[m[a]] - x0;
      if (k.Lx > 0) d -= k.Lx * std::round(d / k.Lx);
      dx[a] = d;
      dy[a] = k.y[m[a]] - y0;
      cx += dx[a];
      cy += dy[a];
      cvx += k.vx[m[a]];
      cvy += k.vy[m[a]];
    }
    const double count = double(m.size());
    cx /= count, cy /= count, cvx /= count, cvy /= count;
    double num = 0, den = 0;
    for (size_t a = 0; a < m.size(); ++a) {
      const double rx = dx[a] - cx, ry = dy[a] - cy;
      num += rx * (k.vy[m[a]] - cvy) - ry * (k.vx[m[a]] - cvx);
      den += rx * rx + ry * ry;
    }
    if (!(den > 0)) continue;
    weighted += count * (num / den + gammaDot / 2) / gammaDot;
    weights += count;
  }
  return weights > 0 ? weighted / weights : NAN;
}

std::vector<int64_t> clusterSizeHistogram(const RigidityResult& r, std::vector<int64_t>& lower) {
  int32_t largest = 0;
  for (const RigidClusterInfo& c : r.clusters) largest = std::max(largest, c.disks);
  lower.clear();
  for (int64_t edge = 3; edge <= std::max(largest, 3); edge = edge == 3 ? 4 : 2 * edge)
    lower.push_back(edge);
  std::vector<int64_t> counts(lower.size(), 0);
  for (const RigidClusterInfo& c : r.clusters) {
    if (c.disks < 3) continue;
    size_t bin = 0;
    while (bin + 1 < lower.size() && c.disks >= lower[bin + 1]) ++bin;
    ++counts[bin];
  }
  return counts;
}

}  // namespace shearlab
