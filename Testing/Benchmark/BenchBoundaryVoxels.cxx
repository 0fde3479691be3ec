// Boundary voxel extraction on the large (512x512x108) phantom's label map, on 1 and on all
// threads. Run: build/bin/segrc_bench_boundary
#include <benchmark/benchmark.h>

#include "BoundaryVoxels.h"
#include "Parallel.h"
#include "Phantom.h"

namespace
{
const segrc::LabelMap& LargeLabels()
{
  static const segrc::LabelMap labels = segrc::MakePhantom({ 512, 512, 108 }).labels;
  return labels;
}

void BM_ExtractBoundaryVoxels(benchmark::State& state)
{
  const segrc::LabelMap& labels = LargeLabels();
  segrc::SetThreadCount(static_cast<unsigned>(state.range(0)));
  std::size_t boundary = 0;
  std::size_t bytes = 0;
  for (auto _ : state)
  {
    const segrc::BoundaryVoxels b = segrc::ExtractBoundaryVoxels(labels);
    boundary = b.indices.size();
    bytes = b.MemoryBytes();
    benchmark::DoNotOptimize(b.indices.data());
  }
  const double voxels = static_cast<double>(labels.GetGrid().VoxelCount());
  state.counters["voxels_per_s"] =
    benchmark::Counter(voxels, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["boundary_voxels"] = static_cast<double>(boundary);
  state.counters["boundary_MiB"] = static_cast<double>(bytes) / (1024.0 * 1024.0);
  state.counters["labels_MiB"] = static_cast<double>(labels.MemoryBytes()) / (1024.0 * 1024.0);
  segrc::SetThreadCount(0);
}

void BM_DiscoverObjects(benchmark::State& state)
{
  segrc::LabelMap labels = LargeLabels();
  segrc::SetThreadCount(static_cast<unsigned>(state.range(0)));
  for (auto _ : state)
  {
    labels.DiscoverObjects();
    benchmark::DoNotOptimize(labels.Objects().data());
  }
  segrc::SetThreadCount(0);
}
} // namespace

BENCHMARK(BM_ExtractBoundaryVoxels)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DiscoverObjects)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
