#include "bench_states.h"

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace shearlab::bench {

Scene benchScene(int64_t N, double mu, double aspect) {
  Scene s;
  s.aspect = aspect;
  s.name = "bench";
  s.N = N;
  s.mu_p = mu;
  s.J = 0.01;
  s.Delta = 1e-3;
  s.strain = 1e3;  // never reached
  // No start-up pre-shear: the benchmarks time the step that fills a run's steady window (the
  // pre-shear's barostat takes another path through the step; at 2,000 steps a run never
  // leaves it).
  s.preshear_strain = 0;
  s.preparation = Preparation::Direct;
  s.initial_phi = 0.8;
  s.sample_every = 1.0;
  s.seed = 1;
  return s;
}

std::unique_ptr<Simulation> shearedState(int64_t N, double mu, int threads, double aspect) {
  static std::map<std::tuple<int64_t, double, double>, std::vector<char>> cache;
  const Scene scene = benchScene(N, mu, aspect);
  auto& saved = cache[{N, mu, aspect}];
  // SHEARLAB_BENCH_CACHE=DIR keeps prepared states on disk (e.g. to skip preparation when
  // counting instructions under valgrind).
  const char* dir = std::getenv("SHEARLAB_BENCH_CACHE");
  // "_shear": states without the pre-shear (c66369e); earlier files were in it.
  const std::string file = dir ? std::string(dir) + "/state_" + std::to_string(N) + "_" +
                                     std::to_string(static_cast<int>(mu * 100)) + "_" +
                                     std::to_string(static_cast<int>(aspect * 1000)) + "_shear.bin"
                               : "";
  if (saved.empty() && dir) {
    std::ifstream f(file, std::ios::binary);
    if (f) saved.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  if (saved.empty()) {
    Simulation sim(scene, 2);
    sim.finishPreparation();
    for (int k = 0; k < 2000; ++k) sim.step();  // a sheared contact network
    BinaryWriter w;
    sim.save(w);
    saved = w.bytes();
    if (dir) std::ofstream(file, std::ios::binary).write(saved.data(), saved.size());
  }
  BinaryReader in(saved.data(), saved.size());
  return Simulation::restore(scene, in, threads);
}

std::unique_ptr<Simulation> shearedBulkState(int64_t N, double mu, int threads) {
  static std::map<std::pair<int64_t, double>, std::vector<char>> cache;
  Scene scene = benchScene(N, mu);
  scene.boundary = BoundaryKind::LeesEdwards;
  auto& saved = cache[{N, mu}];
  if (saved.empty()) {
    Simulation sim(scene, 2);
    sim.finishPreparation();
    for (int k = 0; k < 2000; ++k) sim.step();
    BinaryWriter w;
    sim.save(w);
    saved = w.bytes();
  }
  BinaryReader in(saved.data(), saved.size());
  return Simulation::restore(scene, in, threads);
}

std::unique_ptr<Simulation> restoredAs(const Simulation& prepared, const Scene& scene,
                                       int threads) {
  BinaryWriter saved;
  prepared.save(saved);
  BinaryReader in(saved.bytes().data(), saved.bytes().size());
  return Simulation::restore(scene, in, threads);
}

}  // namespace shearlab::bench
