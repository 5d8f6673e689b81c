// `daylight transfer` — precompute and store SH transfer for a scene's sensors (and vertices), with a
// cache file, shards (--shard I/N, then `daylight transfer merge`), and per-sensor illuminance by source
// under any `daylight sky` sky, from the transfer or (--reference) from the brute-force path tracer.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include "apps/command.hpp"
#include "apps/csv.hpp"
#include "apps/file_io.hpp"
#include "apps/progress.hpp"
#include "apps/scene_io.hpp"
#include "apps/sensor_options.hpp"
#include "apps/sensors.hpp"
#include "apps/simulation_options.hpp"
#include "apps/sky_options.hpp"
#include "apps/transfer_cache.hpp"
#include "daylight/error.hpp"
#include "daylight/sky.hpp"
#include "daylight/sky_basis.hpp"
#include "daylight/sky_models.hpp"
#include "daylight/transfer/transfer.hpp"
#include "daylight/transfer_data.hpp"
#include "daylight/version.hpp"

namespace {

namespace fs = std::filesystem;

struct Options {
  apps::SceneFrameOptions frame;
  apps::SensorOptions sensors;
  apps::SimulationOptions simulation;
  bool vertices = false;
  std::string shard;
  std::string out;
  std::string csv;
  bool no_illuminance = false;
  apps::SkyOptions sky;
  apps::SunOptions sun;
  bool reference = false;
  int paths = 4096;
  int reference_bounces = 8;
  bool quiet = false;
  // merge
  std::vector<std::string> merge_inputs;
  std::string merge_out;
};

std::string settings_text(const Options& o, bool patches) {
  std::ostringstream s;
  s.precision(17);
  s << o.simulation.transfer_text(patches) << " vertices=" << o.vertices << " direction=shared16 up=" << o.frame.up_name()
    << " north_deg=" << o.frame.north_deg;
  return s.str();
}

void note(const Options& o, const std::string& text) {
  if (!o.quiet) std::cerr << "daylight transfer: " << text << "\n";
}

// "I/N" → (I−1, N), 1 ≤ I ≤ N ≤ 1e6.
std::pair<std::uint32_t, std::uint32_t> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  double i = 0, n = 0;
  try {
    if (slash == std::string::npos) throw dl::InvalidArgument("");
    i = apps::parse_double(text.substr(0, slash), "--shard");
    n = apps::parse_double(text.substr(slash + 1), "--shard");
  } catch (const dl::InvalidArgument&) {
    throw dl::InvalidArgument("--shard = '" + text + "' must be I/N with integers 1 ≤ I ≤ N ≤ 1000000");
  }
  if (i != std::floor(i) || n != std::floor(n) || i < 1 || n < 1 || i > n || n > 1e6)
    throw dl::InvalidArgument("--shard = '" + text + "' must be I/N with integers 1 ≤ I ≤ N ≤ 1000000");
  return {static_cast<std::uint32_t>(i) - 1, static_cast<std::uint32_t>(n)};
}

int run_merge(const Options& o) {
  if (o.merge_out.empty()) throw dl::InvalidArgument("merge: --out FILE is required");
  if (o.merge_inputs.empty()) throw dl::InvalidArgument("merge: give the shard files");
  std::vector<apps::TransferFile> shards;
  for (const auto& p : o.merge_inputs) {
    auto r = apps::read_transfer_file(p, 0);
    if (r.status != apps::CacheStatus::Valid) throw dl::InvalidArgument("merge: " + r.message);
    shards.push_back(std::move(r.file));
  }
  const apps::TransferFile merged = apps::merge_transfer_shards(shards);
  apps::write_transfer_file(o.merge_out, merged);
  note(o, "merged " + std::to_string(shards.size()) + " shards (" + std::to_string(merged.total_points) + " sensors) into " +
              o.merge_out);
  return 0;
}

void write_csv(std::ostream& out, const Options& o, const std::vector<apps::Sensor>& sensors, std::size_t offset,
               const std::vector<dl::IlluminanceParts>& parts, const std::vector<double>* se, const std::string& header,
               dl::UpAxis up, double north_rad) {
  out << header;
  out.precision(10);
  out << "index,x,y,z,nx,ny,nz,sky_lx,ground_lx,sun_lx,interreflected_lx,total_lx" << (se ? ",standard_error_lx" : "")
      << "\n";
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const apps::Sensor& s = sensors[offset + i];
    const dl::Vec3 p = dl::scene_from_world(s.position, up, north_rad), n = dl::scene_from_world(s.normal, up, north_rad);
    out << offset + i << ',' << p.x << ',' << p.y << ',' << p.z << ',' << n.x << ',' << n.y << ',' << n.z << ','
        << parts[i].sky_lx << ',' << parts[i].ground_lx << ',' << parts[i].sun_lx << ',' << parts[i].interreflected_lx << ','
        << parts[i].total_lx();
    if (se) out << ',' << (*se)[i];
    out << "\n";
  }
  (void)o;
}

int run(Options o) {
  // ---- Validate ----------------------------------------------------------------------------------------
  if (o.frame.scene.empty()) throw dl::InvalidArgument("the scene file is required: SCENE or --scene FILE (or `daylight transfer merge`)");
  const apps::StudySettings settings = o.simulation.resolve();
  dl::require_in_range("--paths", o.paths, 1, 100'000'000);
  dl::require_in_range("--reference-bounces", o.reference_bounces, 0, 1000);
  o.frame.validate();
  o.sensors.validate(o.frame, /*required=*/false);
  const int sensor_sources = o.sensors.sources();
  if (sensor_sources == 0 && !o.vertices) throw dl::InvalidArgument("nothing to compute: give --sensors/--grid-* or --vertices");
  if (o.reference && o.out.size()) throw dl::InvalidArgument("--reference computes illuminance only: drop --out");
  std::uint32_t shard_index = 0, shard_count = 1;
  if (!o.shard.empty()) {
    std::tie(shard_index, shard_count) = parse_shard(o.shard);
    if (o.out.empty()) throw dl::InvalidArgument("--shard needs --out FILE (the shard's transfer file)");
  }
  const dl::UpAxis up = o.frame.up_axis();
  const double north_rad = o.frame.north_rad();
  const bool illuminance = sensor_sources == 1 && !o.no_illuminance && shard_count == 1;
  std::unique_ptr<dl::Sky> sky;
  if (illuminance) {
    dl::SkySpec spec = o.sky.spec();
    apps::ResolvedSun sun;
    if (!o.sun.has_location() && !o.sun.has_angles() && !dl::sky_spec_has_sun(spec)) {
      sun.angles = {dl::kHalfPi, 0.0};  // irrelevant to a sky without a sun
    } else {
      sun = apps::resolve_sky_sun(spec, o.sky, o.sun);
    }
    sky = std::make_unique<dl::Sky>(spec, sun.angles, sun.earth_sun_distance_au, sun.angular_radius_rad);
  }

  // ---- Inputs ------------------------------------------------------------------------------------------
  apps::SceneLoadReport report;
  const apps::Mesh mesh = o.frame.load(&report);
  const std::vector<apps::Sensor> sensors = o.sensors.resolve(mesh, o.frame);
  o.frame.print_summary(mesh, report, o.quiet);  // after every input is read: bad input gives one line
  const std::size_t begin = sensors.size() * shard_index / shard_count;
  const std::size_t end = sensors.size() * (shard_index + 1) / shard_count;
  std::vector<dl::SamplePoint> all_points;
  for (const apps::Sensor& s : sensors) all_points.push_back({s.position, s.normal});
  const std::vector<dl::SamplePoint> points(all_points.begin() + static_cast<std::ptrdiff_t>(begin),
                                            all_points.begin() + static_cast<std::ptrdiff_t>(end));
  const dl::SceneGeometry geometry = mesh.geometry();
  std::ostringstream header;
  header << "# daylight " << DAYLIGHT_VERSION << " transfer " << o.frame.scene << " (" << mesh.triangles.size() << " triangles, "
         << sensors.size() << " sensors)\n";
  header << "# scene frame: up " << o.frame.up_name() << ", north " << o.frame.north_deg << " deg, units " << o.frame.units
         << "; bounding box " << apps::describe_bounds(mesh.bounds()) << "\n";
  if (sky) {
    const auto a = sky->sun();
    header.precision(6);
    header << "# sky " << o.sky.sky << ": Lz = " << sky->zenith_luminance_cd_m2() << " cd/m², L_g = " << sky->ground_luminance_cd_m2()
           << " cd/m², Dv = " << sky->horizontal_sky_illuminance_lx() << " lx, sun altitude "
           << dl::rad_to_deg(a.altitude_rad) << "°, azimuth " << dl::rad_to_deg(a.azimuth_rad) << "°, E_vn "
           << sky->sun_normal_illuminance_lx() << " lx\n";
  }
  apps::ProgressBar bar("daylight transfer", o.quiet);
  auto progress = [&](double f) { return bar.update(f); };

  // ---- Reference ----------------------------------------------------------------------------------------
  if (o.reference) {
    const dl::RayScene scene(geometry);
    dl::ReferenceSky rsky;
    const dl::Sky* sk = sky.get();
    rsky.sky_luminance_cd_m2 = [sk](const dl::Vec3& d) { return sk->luminance_cd_m2(d); };
    rsky.ground_luminance_cd_m2 = sky->ground_luminance_cd_m2();
    rsky.has_sun = sky->has_sun();
    rsky.sun_direction = sky->sun_direction();
    rsky.sun_E_vn_lx = sky->sun_normal_illuminance_lx();
    rsky.sun_angular_radius_rad = sky->sun_angular_radius_rad();
    dl::ReferenceSettings rs;
    rs.paths = o.paths;
    rs.bounces = o.reference_bounces;
    rs.seed = settings.seed + 1000;
    rs.threads = settings.threads;
    const auto r = dl::reference_illuminance(scene, points, rsky, rs, progress);
    bar.finish();
    header << "# brute-force reference: " << o.paths << " paths, " << o.reference_bounces << " bounces, " << r.rays
           << " rays, " << r.wall_s << " s\n";
    note(o, "reference: " + std::to_string(r.rays) + " rays in " + dl::format_value(r.wall_s) + " s");
    if (o.csv.empty()) write_csv(std::cout, o, sensors, begin, r.parts, &r.standard_error_lx, header.str(), up, north_rad);
    else apps::write_file_atomically(o.csv, [&](std::ostream& out) { write_csv(out, o, sensors, begin, r.parts, &r.standard_error_lx, header.str(), up, north_rad); });
    return 0;
  }

  // ---- Transfer (cached) --------------------------------------------------------------------------------
  // Simulate only what the sky calls for: sky-patch coefficients unless the sky given is represented within
  // the target by SH. A transfer file (--out, shards) is for later skies: it has them (unless --sky-basis
  // sh), so that shards, their merge and a later run with any sky share one key.
  const dl::SkyBasisProjector basis(settings.basis_settings());
  const bool patches = settings.sky_basis == dl::SkyBasisMode::Patches ||
                       (settings.sky_basis == dl::SkyBasisMode::Automatic &&
                        (!sky || !o.out.empty() || !basis.sh_meets_target(*sky)));
  const std::uint64_t key = apps::transfer_key(mesh, sensors, settings_text(o, patches));
  apps::TransferFile file;
  bool have = false;
  if (!o.out.empty()) {
    auto loaded = apps::read_transfer_file(o.out, key);
    if (loaded.status == apps::CacheStatus::Valid && loaded.file.shard_index == shard_index &&
        loaded.file.shard_count == shard_count) {
      file = std::move(loaded.file);
      have = true;
      note(o, "reusing " + o.out + " (valid cache)");
    } else if (loaded.status == apps::CacheStatus::Stale || loaded.status == apps::CacheStatus::Corrupt) {
      note(o, loaded.message + "; recomputing");
    }
  }
  std::unique_ptr<dl::RayScene> scene;  // the refined scene (sun visibility and its interreflection)
  dl::SensorTransferSettings ts = settings.transfer_settings(patches);
  ts.point_index_offset = begin;
  ts.vertex_output = o.vertices;
  // Every shard refines the bounce mesh around all the sensors and computes the vertex sides that all the
  // sensors' gathers activate (the same mesh and sides as the whole: bit-identical merges).
  if (shard_count > 1) ts.activation_sensors = all_points;
  ts.focus_lo = dl::Vec3(std::numeric_limits<double>::infinity());
  ts.focus_hi = -ts.focus_lo;
  for (const apps::Sensor& s : sensors) {
    ts.focus_lo = glm::min(ts.focus_lo, s.position);
    ts.focus_hi = glm::max(ts.focus_hi, s.position);
  }
  // The sun's interreflection reuses the bounce pass's gathers when no transfer file is involved. With
  // --out the sun gather traces its own rays whether the file is written now or read back (a file does not
  // hold the gathers), so that a cached run gives the same numbers as the run that wrote it.
  dl::TracedGathers gathers;
  ts.keep_gather_hits = illuminance && o.out.empty() && sky && sky->has_sun() && settings.bounces > 0;
  if (!have) {
    // The study's two-pass transfer: the direct light (SH rays, or the sky-patch quadrature), then the
    // interreflection on the refined mesh (dl::compute_sensor_transfer).
    auto t = dl::compute_sensor_transfer(geometry, points, ts, [&](double f) { return bar.update(f); });
    gathers = std::move(t.gathers);
    bar.finish();
    const std::string summary = t.summary();
    note(o, summary);
    scene = std::move(t.scene);
    file.key = key;
    file.shard_index = shard_index;
    file.shard_count = shard_count;
    file.point_offset = begin;
    file.total_points = sensors.size();
    file.metadata = "daylight " + std::string(DAYLIGHT_VERSION) + " transfer " + o.frame.scene + "; " +
                    settings_text(o, patches) + "; " + summary;
    file.fields.emplace_back("sensors", std::move(t.sensors));
    file.fields.emplace_back("sensors_direct", std::move(t.sky.direct));
    if (!t.sky.interreflected.sky.empty()) file.fields.emplace_back("sensors_interreflected", std::move(t.sky.interreflected));
    if (o.vertices) file.fields.emplace_back("vertices", std::move(t.vertices));
    if (!t.sky.direct_patches.empty()) file.patch_fields.emplace_back("sensors_direct_patches", std::move(t.sky.direct_patches));
    if (!t.sky.interreflected_patches.empty())
      file.patch_fields.emplace_back("sensors_interreflected_patches", std::move(t.sky.interreflected_patches));
    if (!o.out.empty()) {
      apps::write_transfer_file(o.out, file);
      note(o, "wrote " + o.out);
    }
  }
  if (!illuminance) return 0;

  // ---- Illuminance by source ----------------------------------------------------------------------------
  dl::SensorSkyTransfer transfer;
  transfer.direct = file.field("sensors_direct");
  if (const auto* f = file.find_field("sensors_interreflected")) transfer.interreflected = *f;
  if (const auto* f = file.find_patch_field("sensors_direct_patches")) transfer.direct_patches = *f;
  if (const auto* f = file.find_patch_field("sensors_interreflected_patches")) transfer.interreflected_patches = *f;
  const dl::SkyCoefficients coefficients = basis.project(*sky);
  if (coefficients.basis == dl::SkyBasis::Patches && !transfer.has_patches())
    throw dl::InvalidArgument("the transfer has no sky-patch coefficients but the sky needs them (recompute without --sky-basis sh)");
  if (!scene) scene = std::make_unique<dl::RayScene>(dl::sensor_transfer_geometry(geometry, points, ts));
  const std::size_t n = points.size();
  std::vector<double> sun_direct(n, 0.0), sun_ir(n, 0.0);
  if (sky->has_sun()) {
    dl::SunSettings ss;
    ss.disc_samples = settings.sun_disc_samples;
    ss.lit_area_samples = settings.sun_bounce_lit_samples;
    ss.threads = settings.threads;
    std::vector<double> vis(n);
    const dl::Vec3 s = sky->sun_direction();
    dl::sun_visibility(*scene, points, s, sky->sun_angular_radius_rad(), ss, vis);
    for (std::size_t i = 0; i < n; ++i)
      sun_direct[i] = dl::direct_sun_illuminance_lx(vis[i], sky->sun_normal_illuminance_lx(), glm::dot(points[i].normal, s));
    if (settings.bounces > 0 && scene->any_reflectance()) {
      const dl::SunBounceGather gather(*scene, points, settings.sun_bounce_rays, settings.seed + 7, settings.threads,
                                       settings.bounces, settings.bounce_rays,
                                       dl::SunBounceGather::kPointHitMemoryLimitBytes, std::move(gathers));
      gather.evaluate(s, sky->sun_normal_illuminance_lx(), sky->sun_angular_radius_rad(), ss, sun_ir);
    }
  }
  std::vector<dl::IlluminanceParts> parts(n);
  for (std::size_t i = 0; i < n; ++i) parts[i] = dl::illuminance_parts(transfer, i, coefficients, sun_direct[i], sun_ir[i]);
  header << "# transfer: " << settings_text(o, patches) << "\n";
  header.precision(4);
  const double dv = coefficients.diffuse_horizontal_lx;
  header << "# sky representation: "
         << (coefficients.basis == dl::SkyBasis::Patches
                 ? "sky patches (Reinhart MF " + std::to_string(settings.sky_patches) + " direct, quadrature depth " +
                       std::to_string(settings.sky_patch_depth) + "; MF " + std::to_string(settings.bounce_sky_patches) +
                       " interreflected)"
                 : "SH, " + std::to_string(settings.bands) + " bands")
         << "; sky error bounds on any sensor's direct sky light: SH " << coefficients.sh_error_bound_lx << " lx ("
         << (dv > 0.0 ? 100.0 * coefficients.sh_error_bound_lx / dv : 0.0) << " % of Dv)";
  if (coefficients.basis == dl::SkyBasis::Patches)
    header << ", patches " << coefficients.patch_error_bound_lx << " lx ("
           << (dv > 0.0 ? 100.0 * coefficients.patch_error_bound_lx / dv : 0.0) << " % of Dv)";
  header << "\n";
  if (o.csv.empty()) write_csv(std::cout, o, sensors, begin, parts, nullptr, header.str(), up, north_rad);
  else apps::write_file_atomically(o.csv, [&](std::ostream& out) { write_csv(out, o, sensors, begin, parts, nullptr, header.str(), up, north_rad); });
  return 0;
}

apps::CommandRun setup_transfer(CLI::App& app) {
  auto o = std::make_shared<Options>();
  o->frame.add_to(app);
  o->sensors.add_to(app);
  o->simulation.add_to(app);
  app.add_flag("--vertices", o->vertices, "Also store the (refined) mesh vertices' transfer, for the renderer");
  app.add_option("--shard", o->shard, "Compute only shard I of N of the sensors (I/N, 1 ≤ I ≤ N); then `daylight transfer merge`");
  app.add_option("--out", o->out, "Transfer file (.dltransfer): reused when valid, recomputed when stale or corrupt");
  app.add_option("--csv", o->csv, "Write the per-sensor illuminance CSV to this file instead of stdout");
  app.add_flag("--no-illuminance", o->no_illuminance, "Do not evaluate illuminance (transfer file only)");
  o->sky.add_to(app);
  o->sun.add_to(app);
  app.add_flag("--reference", o->reference, "Illuminance from the brute-force path tracer instead of the transfer");
  app.add_option("--paths", o->paths, "Reference paths per sensor [1, 1e8]")->capture_default_str();
  app.add_option("--reference-bounces", o->reference_bounces, "Reflections per reference path [0, 1000]")->capture_default_str();
  app.add_flag("--quiet", o->quiet, "No progress bar or notes on stderr");
  CLI::App* merge = app.add_subcommand("merge", "Merge the shard files of one computation into one transfer file");
  merge->add_option("shards", o->merge_inputs, "Shard files (.dltransfer), all N of them")->required();
  merge->add_option("--out", o->merge_out, "Merged transfer file")->required();
  merge->add_flag("--quiet", o->quiet, "No notes on stderr");
  return [o, merge]() { return merge->parsed() ? run_merge(*o) : run(*o); };
}

const apps::CommandRegistration kRegistration{
    "transfer", "Precompute SH transfer (Embree) for a scene's sensors; per-sensor illuminance by source", &setup_transfer};

}  // namespace
