// Wear evolution of the Table 1 case (cases/chen2021.toml) to N = 1e6 at default [wear]
// settings, on one core. Target: <= 1 s for the evolution.
//   build/bench/bench_wear --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "analytic/wear_evolution.h"
#include "case_model/case_file.h"
#include "case_model/wear_case.h"

namespace {

using namespace gearval;

Case table1() { return load_case(GEARVAL_SOURCE_DIR "/cases/chen2021.toml"); }

// The Fig. 7 loop: profile updates with worn TVMS and load sharing recomputed each time.
void BM_WearEvolution_1e6(benchmark::State& state) {
  const Case c = table1();
  const analytic::GearPair pair = make_gear_pair(c);
  const analytic::WearEvolution ev(pair, c.stiffness, operating_point(c), lubricant(c), c.wear);
  long long updates = 0;
  for (auto _ : state) {
    auto snaps = ev.run();
    updates = snaps.back().steps;
    benchmark::DoNotOptimize(snaps);
  }
  state.counters["updates"] = static_cast<double>(updates);
}
BENCHMARK(BM_WearEvolution_1e6)->Unit(benchmark::kMillisecond);

// What `gearval wear` computes beyond the loop: the Delta-N halving rerun and the per-output
// worn TVMS summaries (tvms.points_per_period positions).
void BM_WearEvolution_1e6_with_convergence_check(benchmark::State& state) {
  const Case c = table1();
  const analytic::GearPair pair = make_gear_pair(c);
  const analytic::WearEvolution ev(pair, c.stiffness, operating_point(c), lubricant(c), c.wear);
  for (auto _ : state) {
    auto snaps = ev.run();
    auto report = ev.check_convergence(snaps, c.tvms.points_per_period);
    benchmark::DoNotOptimize(report);
  }
}
BENCHMARK(BM_WearEvolution_1e6_with_convergence_check)->Unit(benchmark::kMillisecond);

// One profile update: worn tooth tables, load sharing and Archard along the path.
void BM_WearPathSample(benchmark::State& state) {
  const Case c = table1();
  const analytic::GearPair pair = make_gear_pair(c);
  const analytic::WearEvolution ev(pair, c.stiffness, operating_point(c), lubricant(c), c.wear);
  const analytic::WearState worn = ev.state_at(2.25e5).state;
  for (auto _ : state) benchmark::DoNotOptimize(ev.sample_path(worn));
}
BENCHMARK(BM_WearPathSample)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
