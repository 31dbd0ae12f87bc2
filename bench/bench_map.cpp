// Parameter maps (primer map): the 201 x 201 roll/yaw time-optimal settling-time sweep of the
// issue over x1^0, x3^0 (the seed's Fig. 1.6), on all cores, and its CSV text. The CLI's total
// (`time build/primer map examples/attitude/roll_yaw_time.yaml --grid 'x0[0]=-0.3:0.3:201'
// --grid 'x0[2]=-0.3:0.3:201'`) adds the files and gnuplot; its target is <= 10 s.
#include <benchmark/benchmark.h>

#include "primer/io/map.hpp"

namespace {

namespace io = primer::io;

// examples/attitude/roll_yaw_time.yaml
const io::json& roll_yaw_time() {
  static const io::json doc = io::parse_yaml(
      "problem: attitude\nactuator: jets\naxes: roll_yaw\ncriterion: time\nc: 0.1\n"
      "x0: [0.087, 0.0, 0.099, 0.0]\nmodel: exact\n",
      "roll_yaw_time");
  return doc;
}

void bm_map_roll_yaw_time(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const std::vector<io::grid_axis> axes = {{"x0[0]", -0.3, 0.3, n}, {"x0[2]", -0.3, 0.3, n}};
  for (auto _ : state) benchmark::DoNotOptimize(io::run_map(roll_yaw_time(), axes));
  state.counters["points"] = static_cast<double>(n * n);
}
BENCHMARK(bm_map_roll_yaw_time)->Arg(51)->Arg(201)->Unit(benchmark::kMillisecond)->UseRealTime();

void bm_map_csv(benchmark::State& state) {
  const auto r = io::run_map(roll_yaw_time(), {{"x0[0]", -0.3, 0.3, 201}, {"x0[2]", -0.3, 0.3, 201}});
  for (auto _ : state) benchmark::DoNotOptimize(io::map_csv(r));
}
BENCHMARK(bm_map_csv)->Unit(benchmark::kMillisecond);

}  // namespace
