// Frames per second of the simulator's deformation + rasterization at
// 640x480 (or WxH) on one core, without PNG encoding. The parameters sweep
// through the named poses so every muscle, the jaw, the lids and the head
// move. Usage: mien_sim_bench [FRAMES] [RUNS] [WIDTH HEIGHT [render-only]].
// Prints the median over the runs (the machine is noisy); render-only skips
// the separate deformation timing (for callgrind instruction counts).
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "mien/sim/face_renderer.hpp"
#include "poses.hpp"

namespace {

mien::sim::Params blend(const mien::sim::Params& a, const mien::sim::Params& b, float t) {
  mien::sim::Params p{};
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = a[i] + (b[i] - a[i]) * t;
  return p;
}

// CPU time of this thread, s: on a shared machine the wall clock also counts
// the time other processes hold the core.
double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 300;
  const int runs = argc > 2 ? std::atoi(argv[2]) : 5;
  const int width = argc > 4 ? std::atoi(argv[3]) : 640;
  const int height = argc > 4 ? std::atoi(argv[4]) : 480;
  const bool render_only = argc > 5;
  const bool hash_only = argc > 5 && std::strcmp(argv[5], "hash") == 0;
  std::size_t count = 0;
  const auto* poses = mien::sim::test::poses(count);
  std::vector<mien::sim::Params> sweep;
  for (int f = 0; f < frames; ++f) {
    const std::size_t i = static_cast<std::size_t>(f / 10) % count;
    sweep.push_back(blend(poses[i].params, poses[(i + 1) % count].params, static_cast<float>(f % 10) / 10.0f));
  }
  mien::sim::FaceRenderer face(width, height);
  if (hash_only) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (const auto& p : sweep)
      for (const std::uint8_t byte : face.render(p).rgb) h = (h ^ byte) * 0x100000001b3ull;
    std::printf("%d frames %dx%d: pixels hash 0x%016llx\n", frames, width, height, static_cast<unsigned long long>(h));
    return 0;
  }
  mien::sim::DeformedFace posed;
  std::vector<double> full, deform_only, wall;
  unsigned long long checksum = 0;
  for (int r = 0; r < runs; ++r) {
    const auto w0 = std::chrono::steady_clock::now();
    const double t0 = thread_seconds();
    for (const auto& p : sweep) checksum += face.render(p).rgb[static_cast<std::size_t>(width) * 3 * static_cast<std::size_t>(height / 2)];
    const double t1 = thread_seconds();
    wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count() / frames);
    if (!render_only)
      for (const auto& p : sweep) face.deformer().pose(p, posed);  // what render() poses with
    const double t2 = thread_seconds();
    full.push_back((t1 - t0) / frames);
    deform_only.push_back((t2 - t1) / frames);
  }
  const double f = median(full), d = median(deform_only);
  std::printf("mesh: %zu vertices, %zu triangles; %dx%d, %d frames x %d runs\n", face.mesh().vertex_count(),
              face.mesh().triangle_count(), width, height, frames, runs);
  std::printf("deform+raster: median %.3f ms/frame CPU = %.0f fps (deform alone %.3f ms, raster %.3f ms); wall %.3f ms  [checksum %llu]\n",
              f * 1e3, 1.0 / f, d * 1e3, (f - d) * 1e3, median(wall) * 1e3, checksum);
  return 0;
}
