// What transfer accuracy costs (issue 4 §8): Embree throughput of the transfer code vs raw Embree on the
// same rays, shadowed transfer of 50,000 points × 1024 rays on one core, one interreflection bounce, and
// illuminance / daylight-factor error against the brute-force reference on the side-lit room
// (references/scenes/sidelit_room.obj) vs rays, bands, bounces and mesh refinement; the sun's bounce.
// Prints Markdown tables (references/transfer_accuracy.md is this program's output).
//
// Usage: bench_transfer [--quick]   (--quick: smaller sizes, for a smoke run)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <cstring>
#include <string>
#include <vector>

#include "apps/scene_io.hpp"
#include "apps/sensors.hpp"
#include "daylight/transfer/transfer.hpp"
#include "daylight/transfer_data.hpp"

namespace {

using dl::Vec3;
using Clock = std::chrono::steady_clock;

struct Timer {
  Clock::time_point w = Clock::now();
  std::clock_t c = std::clock();
  double wall() const { return std::chrono::duration<double>(Clock::now() - w).count(); }
  double cpu() const { return static_cast<double>(std::clock() - c) / CLOCKS_PER_SEC; }
};

void add_quad(dl::SceneGeometry& g, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, double rho) {
  const Vec3 n = glm::normalize(glm::cross(b - a, c - a));
  const auto base = static_cast<std::uint32_t>(g.positions.size());
  for (const Vec3& p : {a, b, c, d}) {
    g.positions.push_back(p);
    g.normals.push_back(n);
  }
  g.triangles.push_back({base, base + 1, base + 2});
  g.triangles.push_back({base, base + 2, base + 3});
  g.triangle_reflectance.insert(g.triangle_reflectance.end(), 2, rho);
}

struct Lcg {
  std::uint64_t s = 88172645463325252ull;
  double next() {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) * 0x1.0p-53;
  }
};

// A block city: 40 × 40 boxes 6 m wide at a 10 m pitch, 5–40 m high, on a 400 m ground square.
dl::SceneGeometry city(std::vector<dl::SamplePoint>& points, std::size_t n_points) {
  dl::SceneGeometry g;
  Lcg rng;
  add_quad(g, {-200, -200, 0}, {200, -200, 0}, {200, 200, 0}, {-200, 200, 0}, 0.2);
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      const double x0 = -200 + 10 * i + 2, y0 = -200 + 10 * j + 2, x1 = x0 + 6, y1 = y0 + 6;
      const double h = 5 + 35 * rng.next();
      const Vec3 p000{x0, y0, 0}, p100{x1, y0, 0}, p110{x1, y1, 0}, p010{x0, y1, 0};
      const Vec3 p001{x0, y0, h}, p101{x1, y0, h}, p111{x1, y1, h}, p011{x0, y1, h};
      add_quad(g, p001, p101, p111, p011, 0.3);
      add_quad(g, p000, p100, p101, p001, 0.4);
      add_quad(g, p110, p010, p011, p111, 0.4);
      add_quad(g, p100, p110, p111, p101, 0.4);
      add_quad(g, p010, p000, p001, p011, 0.4);
    }
  while (points.size() < n_points) {
    const double x = -200 + 400 * rng.next(), y = -200 + 400 * rng.next();
    const double fx = std::fmod(x + 200, 10.0), fy = std::fmod(y + 200, 10.0);
    if (fx > 2 && fx < 8 && fy > 2 && fy < 8) continue;  // inside a building
    points.push_back({{x, y, 0.0}, {0, 0, 1}});
  }
  return g;
}

void throughput(bool quick) {
  const std::size_t n_points = quick ? 5000 : 50000;
  std::vector<dl::SamplePoint> pts;
  Timer build;
  const dl::RayScene scene(city(pts, n_points));
  std::printf("## Embree throughput (block city: %zu triangles, BVH build %.2f s wall)\n\n",
              scene.geometry().triangles.size(), build.wall());
  // 1. Same rays: the transfer's shadow pass vs raw rtcOccluded1M on its ray list, one thread.
  const std::size_t n_sub = quick ? 1000 : 5000;
  std::vector<dl::SamplePoint> sub(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(n_sub));
  dl::TransferSettings s;
  s.bands = 3;
  s.rays = 1024;
  s.bounces = 0;
  s.threads = 1;
  // Alternate the two three times and keep each one's best CPU time (the machine is shared).
  std::vector<std::array<float, 3>> org, dir;
  dl::transfer_direct_rays(scene, sub, s, org, dir);
  std::vector<std::uint8_t> occ(org.size());
  double transfer_s = 1e30, raw_s = 1e30;
  dl::TransferResult r;
  for (int rep = 0; rep < 3; ++rep) {
    Timer t1;
    r = dl::compute_transfer(scene, sub, s);
    transfer_s = std::min(transfer_s, t1.cpu());
    Timer t2;
    scene.occluded_raw(org, dir, occ, 1024);
    raw_s = std::min(raw_s, t2.cpu());
  }
  std::printf("| setting (best of 3, one thread) | rays | CPU s | Mrays/s |\n|---|---|---|---|\n");
  std::printf("| raw Embree rtcOccluded1M (chunks of 1024 rays), same rays | %zu | %.3f | %.2f |\n", org.size(), raw_s,
              org.size() / raw_s * 1e-6);
  std::printf("| transfer shadow pass, 3 bands (directions, box test, SH sums included) | %llu | %.3f | %.2f |\n",
              static_cast<unsigned long long>(r.stats.occlusion_rays), transfer_s,
              r.stats.occlusion_rays / transfer_s * 1e-6);
  std::printf("\nRatio transfer / raw (rays per second): **%.2f** (goal ≥ 0.8). Rays tested against the scene box "
              "and skipped: %llu.\n\n",
              (r.stats.occlusion_rays / transfer_s) / (org.size() / raw_s),
              static_cast<unsigned long long>(r.stats.rays_skipped_outside_bounds));
  // 2. Shadowed transfer of all points × 1024 rays on one core; 3. one bounce.
  std::printf("| run (one thread) | points | rays traced | wall s | CPU s |\n|---|---|---|---|---|\n");
  for (const int bands : {3, 5}) {
    s.bands = bands;
    Timer t;
    const auto a = dl::compute_transfer(scene, pts, s);
    std::printf("| shadowed transfer, %d bands, 1024 rays, 0 bounces | %zu | %llu | %.2f | %.2f |\n", bands, pts.size(),
                static_cast<unsigned long long>(a.stats.occlusion_rays), t.wall(), t.cpu());
  }
  s.bands = 3;
  s.bounces = 1;
  s.rays = quick ? 256 : 1024;
  Timer tb;
  const auto b = dl::compute_transfer(scene, pts, s);
  std::printf("| 1 bounce, 3 bands, %d rays: vertex shadow pass + sensor closest-hit gather | %zu + %zu vertices | %llu "
              "+ %llu | %.2f | %.2f |\n",
              s.rays, pts.size(), b.stats.vertex_points, static_cast<unsigned long long>(b.stats.occlusion_rays),
              static_cast<unsigned long long>(b.stats.closest_hit_rays), tb.wall(), tb.cpu());
  // Sun visibility per frame.
  std::vector<double> vis(pts.size());
  const Vec3 sun = dl::direction_from_horizontal(dl::deg_to_rad(35.0), dl::deg_to_rad(200.0));
  dl::SunSettings ss;
  ss.threads = 1;
  Timer tv;
  dl::sun_visibility(scene, pts, sun, 0.00465, ss, vis);
  const double v1 = tv.wall();
  ss.disc_samples = 16;
  Timer tv16;
  dl::sun_visibility(scene, pts, sun, 0.00465, ss, vis);
  std::printf("| sun visibility, 1 ray per point (one frame) | %zu | %zu | %.3f | — |\n", pts.size(), pts.size(), v1);
  std::printf("| sun visibility, 16 rays over the disc (penumbra) | %zu | %zu | %.3f | — |\n\n", pts.size(), 16 * pts.size(),
              tv16.wall());
}

int g_reference_paths = 0;  // 0 = default
std::string g_only;
constexpr double kLz = 10000.0;  // any level: the daylight factor is relative
double overcast(const Vec3& d) { return kLz * (1.0 + 2.0 * d.z) / 3.0; }

std::vector<double> overcast_coefficients(int bands) {
  std::vector<double> c(static_cast<std::size_t>(bands * bands), 0.0);
  c.at(0) = kLz * std::sqrt(4.0 * dl::kPi) / 3.0;
  if (bands > 1) c.at(2) = 2.0 * kLz / 3.0 * std::sqrt(4.0 * dl::kPi / 3.0);
  return c;
}

dl::SceneGeometry to_geometry(const apps::Mesh& m) {
  return m.geometry();
}

void room(bool quick) {
  if (!g_only.empty() && g_only != "room" && g_only != "sun") return;
  const std::string dir = std::string(DAYLIGHT_REFERENCES_DIR) + "/scenes/";
  const apps::Mesh mesh = apps::load_scene(dir + "sidelit_room.obj", dl::UpAxis::PosZ, 0.0);
  const auto sensors = apps::read_sensors_csv(dir + "sidelit_room_sensors.csv", dl::UpAxis::PosZ, 0.0);
  std::vector<dl::SamplePoint> pts;
  for (const auto& s : sensors) pts.push_back({s.position, s.normal});
  const dl::SceneGeometry geom = to_geometry(mesh);
  const double E_h = 7.0 * dl::kPi / 9.0 * kLz;  // unobstructed horizontal sky illuminance
  const double Lg = 0.2 * E_h / dl::kPi;          // ground ρ_g = 0.2 (scenes.md)
  // Reference: brute force, converged.
  const dl::RayScene ref_scene(geom);
  dl::ReferenceSky sky;
  sky.sky_luminance_cd_m2 = overcast;
  sky.ground_luminance_cd_m2 = Lg;
  dl::ReferenceSettings rs;
  rs.paths = g_reference_paths > 0 ? g_reference_paths : quick ? 8192 : 65536;
  rs.bounces = 16;
  Timer tr;
  const auto ref = g_only == "sun" ? dl::ReferenceResult{std::vector<dl::IlluminanceParts>(pts.size(), dl::IlluminanceParts{1, 0, 0, 0}),
                                                         std::vector<double>(pts.size(), 0.0), 0, 0.0}
                                   : dl::reference_illuminance(ref_scene, pts, sky, rs);
  double mean_df = 0.0, max_se = 0.0, min_df = 1e9, max_df = 0.0;
  std::vector<double> df_ref(pts.size());
  for (std::size_t p = 0; p < pts.size(); ++p) {
    df_ref[p] = 100.0 * ref.parts[p].total_lx() / E_h;
    mean_df += df_ref[p] / pts.size();
    min_df = std::min(min_df, df_ref[p]);
    max_df = std::max(max_df, df_ref[p]);
    max_se = std::max(max_se, ref.standard_error_lx[p] / ref.parts[p].total_lx());
  }
  std::printf("## Side-lit room, CIE overcast sky, 96 sensors: daylight factor vs the brute-force reference\n\n");
  std::printf("Reference: path tracer, %d paths per sensor, %d bounces, %.1f s wall (%llu rays); DF mean %.3f %% "
              "(range %.3f … %.3f %%), largest relative standard error %.2f %%. Ground ρ_g = 0.2 below the horizon.\n\n",
              rs.paths, rs.bounces, tr.wall(), static_cast<unsigned long long>(ref.rays), mean_df, min_df, max_df,
              100 * max_se);
  std::printf("Errors are over the 96 sensors, relative to the reference DF: mean |ΔDF|/DF, RMS, max; bias = mean "
              "(DF − DF_ref)/DF_ref. Times: transfer precomputation (mesh refinement + BVH + rays), threads = all (%s).\n\n",
              "2 here");
  std::printf("Two passes, as `daylight transfer` and `daylight study` run them: the direct light with `rays` per sensor "
              "(a discontinuous integrand through the opening), the interreflection with `bounce rays` per vertex and per "
              "sensor gather on the mesh refined to `max edge`; bounce rays = 0 means one pass with `rays` for both.\n\n");
  std::printf("| bands | rays | bounce rays | bounces | max edge m | vertices | mean err %% | RMS %% | max err %% | within 2 %% | bias %% | wall s | CPU s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  struct Row { int bands, rays, bounce_rays, bounces; double edge; };
  std::vector<Row> rows = {{3, 256, 0, 0, 0.5},     {3, 256, 0, 1, 0.5},     {3, 256, 0, 2, 0.5},     {3, 256, 0, 4, 0.5},
                           {3, 256, 0, 6, 0.5},     {3, 1024, 0, 6, 0.5},    {3, 1024, 256, 6, 0.5},  {3, 4096, 256, 6, 0.5},
                           {3, 16384, 256, 6, 0.5}, {3, 4096, 64, 6, 0.5},   {3, 4096, 128, 6, 0.5},  {3, 4096, 512, 6, 0.5},
                           {3, 4096, 256, 3, 0.5},  {3, 4096, 256, 4, 0.5},  {3, 4096, 256, 8, 0.5},  {3, 4096, 256, 6, 2.0},
                           {3, 4096, 256, 6, 1.0},  {3, 4096, 256, 6, 0.25}, {2, 4096, 256, 6, 0.5},  {5, 4096, 256, 6, 0.5},
                           {3, 16384, 1024, 8, 0.25}};
  if (quick) rows.resize(4);
  if (g_only == "sun") rows.clear();
  for (const Row& row : rows) {
    Timer t;
    const dl::RayScene scene(row.bounces > 0 ? dl::refine_geometry(geom, row.edge) : geom);
    dl::TransferSettings s;
    s.bands = row.bands;
    s.rays = row.rays;
    s.bounces = row.bounce_rays > 0 ? 0 : row.bounces;
    auto r = dl::compute_transfer(scene, pts, s);
    if (row.bounce_rays > 0 && row.bounces > 0) {
      s.rays = row.bounce_rays;
      s.bounces = row.bounces;
      s.seed = 2;
      const auto b = dl::compute_transfer(scene, pts, s);
      for (std::size_t k = 0; k < r.sensors.sky.size(); ++k) r.sensors.sky[k] += b.sensors.sky[k] - b.sensors_direct.sky[k];
      for (std::size_t k = 0; k < r.sensors.ground.size(); ++k)
        r.sensors.ground[k] += b.sensors.ground[k] - b.sensors_direct.ground[k];
    }
    const double wall = t.wall(), cpu = t.cpu();
    const auto c = overcast_coefficients(row.bands);
    double mean = 0.0, rms = 0.0, mx = 0.0, bias = 0.0, within = 0.0;
    for (std::size_t p = 0; p < pts.size(); ++p) {
      const double df = 100.0 * dl::illuminance_lx(r.sensors, p, c, Lg) / E_h;
      const double e = (df - df_ref[p]) / df_ref[p];
      mean += std::abs(e) / pts.size();
      rms += e * e / pts.size();
      bias += e / pts.size();
      mx = std::max(mx, std::abs(e));
      within += std::abs(e) <= 0.02 ? 1.0 / pts.size() : 0.0;
    }
    std::printf("| %d | %d | %d | %d | %.2f | %zu | %.2f | %.2f | %.2f | %.0f %% | %+.2f | %.3f | %.3f |\n", row.bands, row.rays,
                row.bounce_rays, row.bounces, row.edge, scene.geometry().positions.size(), 100 * mean, 100 * std::sqrt(rms),
                100 * mx, 100 * within, 100 * bias, wall, cpu);
  }
  std::printf("\n");

  // The sun through the window: direct + one-bounce gather vs the brute force (sun only: sky and ground 0).
  std::printf("## Side-lit room, sun through the opening (altitude 30°, azimuth 180°, E_vn 80 klx): sun bounce method\n\n");
  const Vec3 sun = dl::direction_from_horizontal(dl::deg_to_rad(30.0), dl::deg_to_rad(180.0));
  dl::ReferenceSky sun_sky;
  sun_sky.sky_luminance_cd_m2 = [](const Vec3&) { return 0.0; };
  sun_sky.has_sun = true;
  sun_sky.sun_direction = sun;
  sun_sky.sun_E_vn_lx = 80000.0;
  dl::ReferenceSettings srs = rs;
  Timer tsr;
  const auto sref = dl::reference_illuminance(ref_scene, pts, sun_sky, srs);
  const double sref_s = tsr.wall();
  double ir_all = 0.0, direct_ref = 0.0, max_se_sun = 0.0;
  for (std::size_t p = 0; p < pts.size(); ++p) {
    ir_all += sref.parts[p].interreflected_lx / pts.size();
    direct_ref += sref.parts[p].sun_lx / pts.size();
    max_se_sun = std::max(max_se_sun, sref.standard_error_lx[p]);
  }
  std::printf("Reference (%d paths, %d bounces, %.1f s): mean direct sun %.0f lx, mean interreflected sun %.0f lx; "
              "largest standard error %.0f lx. The sensors face up: the sunlit floor patch reaches them only after a second "
              "reflection (ceiling, walls), so a one-bounce gather sees almost nothing.\n\n",
              rs.paths, rs.bounces, sref_s, direct_ref, ir_all, max_se_sun);
  std::printf("Columns: exact = a shadow ray per stored vertex hit (default); interpolated = vertex visibility "
              "interpolated (exact_vertex_hits = false); rays alone = without the lit samples (lit_area_samples = 0; "
              "default 64, combined with the rays by MIS).\n\n");
  std::printf("| method | rays per point | mean interreflected lx | mean abs err %% | bias %% | bias interpolated %% | "
              "mean abs err, rays alone %% | bias, rays alone %% | precompute s | per-frame s | per-frame s interpolated | "
              "per-frame s, rays alone |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  struct SunRow { int rays, bounces; double edge; };
  std::vector<SunRow> sun_rows = {{256, 1, 0.5}, {256, 2, 0.5}, {256, 4, 0.5}, {256, 6, 0.5}, {256, 8, 0.5},
                                  {64, 8, 0.5},  {1024, 8, 0.5}, {256, 8, 0.25}, {256, 8, 1.0}};
  if (quick) sun_rows.resize(3);
  // One row: the gather evaluated (exact and interpolated vertex hits) against the reference.
  auto sun_row = [&](const std::string& method, int rays, const dl::SunBounceGather& gather, double pre) {
    std::vector<double> e(pts.size());
    Timer tf;
    gather.evaluate(sun, 80000.0, 0.00465, {}, e);
    const double frame = tf.wall();
    std::vector<double> e_interp(pts.size());
    dl::SunSettings fast;
    fast.exact_vertex_hits = false;
    Timer tf2;
    gather.evaluate(sun, 80000.0, 0.00465, fast, e_interp);
    const double frame_fast = tf2.wall();
    std::vector<double> e_rays(pts.size());
    dl::SunSettings rays_alone;
    rays_alone.lit_area_samples = 0;
    Timer tf3;
    gather.evaluate(sun, 80000.0, 0.00465, rays_alone, e_rays);
    const double frame_rays = tf3.wall();
    double mean = 0.0, err_all = 0.0, bias = 0.0, bias_fast = 0.0, err_rays = 0.0, bias_rays = 0.0;
    for (std::size_t p = 0; p < pts.size(); ++p) {
      const double ir = sref.parts[p].interreflected_lx;
      mean += e[p] / pts.size();
      err_all += std::abs(e[p] - ir) / ir / pts.size();
      bias += (e[p] - ir) / ir / pts.size();
      bias_fast += (e_interp[p] - ir) / ir / pts.size();
      err_rays += std::abs(e_rays[p] - ir) / ir / pts.size();
      bias_rays += (e_rays[p] - ir) / ir / pts.size();
    }
    std::printf("| %s | %d | %.0f | %.1f | %+.1f | %+.1f | %.1f | %+.1f | %.3f | %.4f | %.4f | %.4f |\n", method.c_str(), rays,
                mean, 100 * err_all, 100 * bias, 100 * bias_fast, 100 * err_rays, 100 * bias_rays, pre, frame, frame_fast,
                frame_rays);
  };
  char label[256];
  for (const SunRow& row : sun_rows) {
    const dl::RayScene scene(dl::refine_geometry(geom, row.edge));
    Timer t;
    const dl::SunBounceGather gather(scene, pts, row.rays, 7, 0, row.bounces);
    const double pre = t.wall();
    std::snprintf(label, sizeof label, "gather, %d bounce(s), max edge %.2f m (%zu vertices)", row.bounces, row.edge,
                  scene.geometry().positions.size());
    sun_row(label, row.rays, gather, pre);
  }
  {
    // The study's path: the bounce pass keeps its gathers (keep_gather_hits) and the sun gather takes them
    // (here every vertex side and all of each point's rays: the transfer's sensor gathers have 256 too).
    dl::SensorTransferSettings s;
    s.direct_rays = 256;
    s.bounce_rays = 256;
    s.sensor_bounce_rays = 256;
    s.bounces = 8;
    s.max_edge_m = 0.5;
    Timer ta;
    (void)dl::compute_sensor_transfer(geom, pts, s);
    const double plain_cpu = ta.cpu();
    s.keep_gather_hits = true;
    Timer tb;
    auto kept = dl::compute_sensor_transfer(geom, pts, s);
    const double kept_cpu = tb.cpu();
    const std::size_t vertices = kept.scene->geometry().positions.size();
    Timer t;
    const dl::SunBounceGather gather(*kept.scene, pts, 256, 7, 0, 8, 256, dl::SunBounceGather::kPointHitMemoryLimitBytes,
                                     std::move(kept.gathers));
    const double pre = t.wall(), pre_cpu = t.cpu();
    std::snprintf(label, sizeof label,
                  "gather from the transfer's gathers, 8 bounce(s), max edge 0.50 m (%zu vertices; %zu of %zu sides and "
                  "%zu of %zu points reused)",
                  vertices, gather.reused_sides(), gather.vertex_sides(), gather.reused_points(), pts.size());
    sun_row(label, 256, gather, pre);
    std::printf("\nThe last row takes the hits the bounce pass traced (dl::TracedGathers): its precomputation is %.3f s "
                "CPU, and the transfer that keeps them %.3f s CPU instead of %.3f s.\n",
                pre_cpu, kept_cpu, plain_cpu);
  }
  std::vector<double> vis(pts.size());
  dl::sun_visibility(ref_scene, pts, sun, 0.00465, {}, vis);
  double err_direct = 0.0;
  for (std::size_t p = 0; p < pts.size(); ++p) {
    const double e = dl::direct_sun_illuminance_lx(vis[p], 80000.0, glm::dot(pts[p].normal, sun));
    err_direct += std::abs(e - sref.parts[p].sun_lx) / pts.size();
  }
  std::printf("\nDirect sun (one ray per sensor) vs reference: mean |ΔE| %.1f lx of mean %.0f lx (the reference samples "
              "the disc; sensors on the patch edge differ).\n\n",
              err_direct, direct_ref);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    else if (std::strncmp(argv[i], "--only=", 7) == 0) only = argv[i] + 7;  // room, sun, throughput
    else if (std::strncmp(argv[i], "--paths=", 8) == 0) g_reference_paths = std::atoi(argv[i] + 8);
  }
  g_only = only;
  std::printf("# Transfer accuracy and cost\n\nProgram: bench_transfer%s (tests/bench/transfer_bench.cpp). Machine: see "
              "platform.md (2 vCPU, shared; wall times swing).\n\n",
              quick ? " --quick" : "");
  room(quick);
  if (only.empty() || only == "throughput") throughput(quick);
  return 0;
}
