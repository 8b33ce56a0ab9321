// Thread scaling of the 3D formulation (issue 15, item 4: aim >= 1.7x on two threads), beside the
// machine's own ceiling, so that a shortfall can be told apart from what the cores allow:
//   - compute: an arithmetic loop with no memory traffic (the best any loop can scale);
//   - stream: a triad a = b + s c over 3 x 32 MB arrays (memory bandwidth; element loops gather
//     node data, so they sit between the two);
//   - the 3D runs: a 30-degree Whipple at 1 mm (6 mm sphere, 7 km/s, 25 us, particles) and a
//     normal sphere on plate quarter model at 0.5 mm (elements only).
// Medians of `repeats` runs per thread count; prints, asserts nothing. Run it on an idle machine:
// a busy core makes libgomp's waiting threads spin (docs/solver.md "Threads").
//
//   bench_threads [repeats=3] [threads=2]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "scene_io.hpp"
#include "solver.hpp"

namespace {

double seconds(const std::function<void()>& work) {
  const auto t0 = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

volatile double sink = 0;

void compute_loop(int threads) {
  double total = 0;
#pragma omp parallel for num_threads(threads) reduction(+ : total) schedule(static)
  for (int i = 0; i < 4000; ++i) {
    double x = 1.0 + 1e-3 * i;
    for (int k = 0; k < 20000; ++k) x = std::sqrt(x * 1.0000001 + 0.5);
    total += x;
  }
  sink = total;
}

void stream_loop(int threads, std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& c) {
  const long n = static_cast<long>(a.size());
  for (int rep = 0; rep < 10; ++rep) {
#pragma omp parallel for num_threads(threads) schedule(static)
    for (long i = 0; i < n; ++i) a[i] = b[i] + 1.5 * c[i];
  }
  sink = a[n / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const int threads = argc > 2 ? std::max(2, std::atoi(argv[2])) : 2;
  std::printf("%d repeats (median), 1 and %d threads; OMP_WAIT_POLICY=%s\n", repeats, threads,
              std::getenv("OMP_WAIT_POLICY") ? std::getenv("OMP_WAIT_POLICY") : "(default)");
  std::printf("%-34s %10s %10s %8s\n", "case", "1 thread s", "N thr s", "speed-up");
  const auto report = [&](const char* name, const std::function<void(int)>& work) {
    std::vector<double> one, many;
    for (int k = 0; k < repeats; ++k) {
      one.push_back(seconds([&] { work(1); }));
      many.push_back(seconds([&] { work(threads); }));
    }
    std::printf("%-34s %10.3f %10.3f %8.2f\n", name, median(one), median(many), median(one) / median(many));
    std::fflush(stdout);
  };
  report("compute (no memory traffic)", compute_loop);
  {
    std::vector<double> a(4'000'000, 0.0), b(4'000'000, 1.0), c(4'000'000, 2.0);
    report("stream triad (3 x 32 MB)", [&](int t) { stream_loop(t, a, b, c); });
  }
  const std::string dir = std::string(HVI_CONFIG_DIR) + "/scenes/";
  const hvi::Scene whipple =
      hvi::load_scene(dir + "whipple.json",
                      {"formulation=3d", "projectile.obliquity_deg=30", "projectile.diameter_mm=6", "mesh.size_mm=1",
                       "time.end_us=25", "time.snapshots_us=[]", "output.hdf5=false", "output.pictures=false"});
  const hvi::Scene plate = hvi::load_scene(dir + "sphere_on_plate.json", {"formulation=3d", "mesh.size_mm=0.5",
                                                                          "time.snapshots_us=[]", "output.hdf5=false"});
  for (const auto& [name, scene] :
       {std::pair{"3D Whipple 30 deg, 1 mm", &whipple}, {"3D sphere on plate, 0.5 mm", &plate}}) {
    hvi::RunResult last;
    report(name, [&](int t) {
      hvi::RunOptions options;
      options.threads = t;
      last = hvi::run(*scene, options);
    });
    std::printf("  %s: %d hexahedra, %d particles, %ld steps, status %s\n", name, last.elements, last.particles,
                last.steps, std::string(to_string(last.status)).c_str());
  }
  return 0;
}
