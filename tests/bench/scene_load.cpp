// Scene loading speed: a generated terrain-like OBJ (a height field of triangles with vertex normals,
// coordinates with 6 decimals, as exporters write them) of about 5 and 50 MB through apps::load_scene
// (read + parse + checks + finish_mesh). Prints: file size, triangles, wall and CPU time, MB/s.
// The requirement it tracks: a 50 MB OBJ loads in a few seconds on one core.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "apps/scene_io.hpp"

namespace {

namespace fs = std::filesystem;

fs::path write_obj(const fs::path& dir, int n) {
  const fs::path p = dir / ("grid_" + std::to_string(n) + ".obj");
  std::ofstream out(p);
  char buf[160];
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = 0.25 * i, y = 0.25 * j, z = 2.0 * std::sin(0.01 * i) * std::cos(0.013 * j);
      std::snprintf(buf, sizeof buf, "v %.6f %.6f %.6f\n", x + 512000.0, y + 5400000.0, z);
      out << buf;
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double nx = -0.02 * std::cos(0.01 * i) * std::cos(0.013 * j), ny = 0.026 * std::sin(0.01 * i) * std::sin(0.013 * j);
      const double len = std::sqrt(nx * nx + ny * ny + 1.0);
      std::snprintf(buf, sizeof buf, "vn %.6f %.6f %.6f\n", nx / len, ny / len, 1.0 / len);
      out << buf;
    }
  out << "o terrain\n";
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i + 1, b = a + 1, c = a + n + 1, d = a + n;
      std::snprintf(buf, sizeof buf, "f %d//%d %d//%d %d//%d\nf %d//%d %d//%d %d//%d\n", a, a, b, b, c, c, a, a, c, c, d, d);
      out << buf;
    }
  return p;
}

}  // namespace

int main() {
  const fs::path dir = fs::temp_directory_path() / ("bench_scene_load_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::printf("| file | MB | triangles | wall s | CPU s | MB/s |\n|---|---|---|---|---|---|\n");
  for (int n : {180, 560}) {
    const fs::path p = write_obj(dir, n);
    const double mb = static_cast<double>(fs::file_size(p)) / 1e6;
    apps::SceneLoadOptions options;
    options.unit_m = 1.0;
    const auto w0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    const apps::Mesh mesh = apps::load_scene(p, dl::UpAxis::PosZ, 0.0, options);
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    std::printf("| %s | %.1f | %zu | %.2f | %.2f | %.0f |\n", p.filename().c_str(), mb, mesh.triangles.size(), wall, cpu,
                mb / wall);
  }
  fs::remove_all(dir);
  return 0;
}
