// `daylight transfer`: illuminance CSV, cache hit / stale / corrupt, shards + merge, reference, bad input.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include "apps/csv.hpp"
#include "apps/transfer_cache.hpp"
#include "daylight/conventions.hpp"

namespace {

namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string out, err;
};

Result run(const std::string& args) {
  const fs::path err_file = fs::temp_directory_path() / ("transfer_cli_err_" + std::to_string(::getpid()));
  const std::string cmd = std::string(DAYLIGHT_EXE) + " " + args + " 2>" + err_file.string();
  Result r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream e(err_file);
  std::ostringstream s;
  s << e.rdbuf();
  r.err = s.str();
  fs::remove(err_file);
  return r;
}

const std::string kScene = std::string(DAYLIGHT_REFERENCES_DIR) + "/scenes/sidelit_room.obj";
const std::string kSensors = std::string(DAYLIGHT_REFERENCES_DIR) + "/scenes/sidelit_room_sensors.csv";
const std::string kFast = " --rays 128 --bounce-rays 32 --bounces 2 --max-edge 1 ";

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("transfer_cli_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// Data rows of the CSV on stdout (after the '#' header lines).
apps::CsvTable parse_output(const std::string& out) {
  std::istringstream in(out);
  std::string line, body;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') body += line + "\n";
  std::istringstream b(body);
  return apps::parse_csv(b, "stdout");
}

TEST(TransferCli, HelpShowsUnitsAndRanges) {
  const auto r = run("transfer --help");
  EXPECT_EQ(r.status, 0);
  for (const char* s : {"--bands", "[1, 16]", "--rays", "--bounces", "--max-edge", ", m", "--shard", "--reference", "--paths",
                        "--sky", "merge", "--side-importance"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

TEST(TransferCli, IlluminanceCsvAndCache) {
  const fs::path d = temp_dir();
  const std::string file = (d / "room.dltransfer").string();
  const auto a = run("transfer " + kScene + " --sensors " + kSensors + kFast + "--out " + file);
  ASSERT_EQ(a.status, 0) << a.err;
  const auto t = parse_output(a.out);
  ASSERT_EQ(t.rows.size(), 96u);
  const std::size_t total = t.require_column("total_lx", "csv"), sky = t.require_column("sky_lx", "csv"),
                    inter = t.require_column("interreflected_lx", "csv");
  for (const auto& row : t.rows) {
    EXPECT_GT(apps::parse_double(row[total], "total"), 0.0);
    EXPECT_GT(apps::parse_double(row[inter], "inter"), 0.0);  // walls reflect
    EXPECT_GE(apps::parse_double(row[sky], "sky"), 0.0);
  }
  // Hit: reused, same numbers.
  const auto b = run("transfer " + kScene + " --sensors " + kSensors + kFast + "--out " + file);
  ASSERT_EQ(b.status, 0);
  EXPECT_NE(b.err.find("reusing"), std::string::npos) << b.err;
  EXPECT_EQ(parse_output(b.out).rows, t.rows);
  // Stale: other settings.
  const auto c = run("transfer " + kScene + " --sensors " + kSensors + kFast + "--bands 2 --out " + file);
  ASSERT_EQ(c.status, 0);
  EXPECT_NE(c.err.find("recomputing"), std::string::npos) << c.err;
  // Corrupt: truncated.
  fs::resize_file(file, fs::file_size(file) - 8);
  const auto e = run("transfer " + kScene + " --sensors " + kSensors + kFast + "--bands 2 --out " + file);
  ASSERT_EQ(e.status, 0);
  EXPECT_NE(e.err.find("corrupt"), std::string::npos) << e.err;
  EXPECT_EQ(apps::read_transfer_file(file, 0).status, apps::CacheStatus::Valid);
  fs::remove_all(d);
}

TEST(TransferCli, ShardsMergeToTheWholeComputation) {
  const fs::path d = temp_dir();
  const std::string whole = (d / "whole.dltransfer").string(), s1 = (d / "s1.dltransfer").string(),
                    s2 = (d / "s2.dltransfer").string(), merged = (d / "merged.dltransfer").string();
  const std::string base = "transfer " + kScene + " --sensors " + kSensors + kFast + "--no-illuminance --quiet ";
  ASSERT_EQ(run(base + "--out " + whole).status, 0);
  ASSERT_EQ(run(base + "--shard 1/2 --out " + s1).status, 0);
  ASSERT_EQ(run(base + "--shard 2/2 --out " + s2).status, 0);
  const auto m = run("transfer merge --out " + merged + " " + s2 + " " + s1);
  ASSERT_EQ(m.status, 0) << m.err;
  const auto w = apps::read_transfer_file(whole, 0), g = apps::read_transfer_file(merged, 0);
  ASSERT_EQ(g.status, apps::CacheStatus::Valid);
  EXPECT_EQ(g.file.key, w.file.key);
  EXPECT_EQ(g.file.field("sensors").sky, w.file.field("sensors").sky);  // bit-identical
  EXPECT_EQ(g.file.field("sensors_direct").ground, w.file.field("sensors_direct").ground);
  const auto bad = run("transfer merge --out " + merged + " " + s1);
  EXPECT_EQ(bad.status, 2);
  // Vertex transfer for the renderer (of the mesh refined to --max-edge).
  const std::string v = (d / "v.dltransfer").string();
  ASSERT_EQ(run("transfer " + kScene + kFast + "--vertices --quiet --out " + v).status, 0);
  const auto vf = apps::read_transfer_file(v, 0);
  ASSERT_EQ(vf.status, apps::CacheStatus::Valid);
  EXPECT_GT(vf.file.field("vertices").points, 36u);  // more than the 9 quads' corners: refined
  fs::remove_all(d);
}

// Simulate only what the sky calls for: the band-limited overcast sky keeps SH; a sky with a circumsolar
// peak gets the sky-patch coefficients (issue 9). The CSV header says which, with the error bounds; the
// patch fields travel through the file, shards and merge bit for bit; an older-format file is recomputed.
TEST(TransferCli, SkyRepresentationFollowsTheSkyAndTheFileKeepsIt) {
  const fs::path d = temp_dir();
  const std::string sunny = " --sky cie:12 --sun-altitude 35 --sun-azimuth 180 ";
  const auto overcast = run("transfer " + kScene + " --sensors " + kSensors + kFast + "--sky cie-overcast");
  ASSERT_EQ(overcast.status, 0) << overcast.err;
  EXPECT_NE(overcast.out.find("# sky representation: SH, 3 bands"), std::string::npos) << overcast.out;
  const std::string file = (d / "sunny.dltransfer").string();
  const auto a = run("transfer " + kScene + " --sensors " + kSensors + kFast + sunny + "--out " + file);
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_NE(a.out.find("# sky representation: sky patches (Reinhart MF 4"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("sky error bounds"), std::string::npos) << a.out;
  // Read back from the file (no traced gathers there): the same numbers, the sun's interreflection included.
  const auto cached = run("transfer " + kScene + " --sensors " + kSensors + kFast + sunny + "--out " + file);
  ASSERT_EQ(cached.status, 0) << cached.err;
  EXPECT_NE(cached.err.find("reusing"), std::string::npos) << cached.err;
  EXPECT_EQ(parse_output(cached.out).rows, parse_output(a.out).rows);
  const auto f = apps::read_transfer_file(file, 0);
  ASSERT_EQ(f.status, apps::CacheStatus::Valid);
  const dl::PatchField* direct = f.file.find_patch_field("sensors_direct_patches");
  ASSERT_NE(direct, nullptr);
  EXPECT_EQ(direct->subdivision, 4);
  EXPECT_EQ(direct->points, 96u);
  EXPECT_TRUE(direct->consistent());
  // The same sky forced into SH gives other numbers (the representation is really switched).
  const auto sh = run("transfer " + kScene + " --sensors " + kSensors + kFast + sunny + "--sky-basis sh");
  ASSERT_EQ(sh.status, 0) << sh.err;
  EXPECT_NE(parse_output(sh.out).rows, parse_output(a.out).rows);
  // A file of the older format (version 1, SH only) is not used: recomputed, with one line saying why.
  {
    std::fstream io(file, std::ios::in | std::ios::out | std::ios::binary);
    const std::uint32_t v1 = 1;
    io.seekp(8);
    io.write(reinterpret_cast<const char*>(&v1), sizeof v1);
  }
  const auto b = run("transfer " + kScene + " --sensors " + kSensors + kFast + sunny + "--out " + file);
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_NE(b.err.find("format version 1"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find("recomputing"), std::string::npos) << b.err;
  EXPECT_EQ(parse_output(b.out).rows, parse_output(a.out).rows);
  // Shards + merge keep the patch fields bit for bit.
  const std::string s1 = (d / "p1.dltransfer").string(), s2 = (d / "p2.dltransfer").string(),
                    merged = (d / "pm.dltransfer").string();
  const std::string base = "transfer " + kScene + " --sensors " + kSensors + kFast + sunny + "--no-illuminance --quiet ";
  ASSERT_EQ(run(base + "--shard 1/2 --out " + s1).status, 0);
  ASSERT_EQ(run(base + "--shard 2/2 --out " + s2).status, 0);
  ASSERT_EQ(run("transfer merge --out " + merged + " " + s1 + " " + s2).status, 0);
  const auto m = apps::read_transfer_file(merged, 0), w = apps::read_transfer_file(file, 0);
  ASSERT_EQ(m.status, apps::CacheStatus::Valid);
  for (const char* name : {"sensors_direct_patches", "sensors_interreflected_patches"}) {
    const dl::PatchField *pm = m.file.find_patch_field(name), *pw = w.file.find_patch_field(name);
    ASSERT_NE(pm, nullptr) << name;
    ASSERT_NE(pw, nullptr) << name;
    EXPECT_EQ(pm->offsets, pw->offsets) << name;
    EXPECT_EQ(pm->patch, pw->patch) << name;
    EXPECT_EQ(pm->value, pw->value) << name;
  }
  // A sky resolution out of range: one line, exit 2.
  const auto bad = run("transfer " + kScene + " --sensors " + kSensors + kFast + sunny + "--sky-patches 0");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--sky-patches"), std::string::npos) << bad.err;
  fs::remove_all(d);
}

TEST(TransferCli, ReferenceAgreesRoughlyWithTransfer) {
  const fs::path d = temp_dir();
  std::ofstream(d / "s.csv") << "x,y,z,nx,ny,nz\n2,1.5,0.85,0,0,1\n2,3,0.85,0,0,1\n";
  const std::string sensors = (d / "s.csv").string();
  const auto t = run("transfer " + kScene + " --sensors " + sensors + " --rays 4096 --bounce-rays 256 --bounces 6");
  const auto r = run("transfer " + kScene + " --sensors " + sensors + " --reference --paths 20000 --reference-bounces 8");
  ASSERT_EQ(t.status, 0) << t.err;
  ASSERT_EQ(r.status, 0) << r.err;
  const auto tt = parse_output(t.out), rr = parse_output(r.out);
  ASSERT_EQ(rr.rows.size(), 2u);
  const std::size_t c = tt.require_column("total_lx", "t"), se = rr.require_column("standard_error_lx", "r");
  for (std::size_t i = 0; i < 2; ++i) {
    const double et = apps::parse_double(tt.rows[i][c], "t"), er = apps::parse_double(rr.rows[i][c], "r");
    const double s = apps::parse_double(rr.rows[i][se], "se");
    EXPECT_NEAR(et, er, 0.05 * er + 4.0 * s) << i;  // transfer vs brute force: a few percent
  }
  fs::remove_all(d);
}

TEST(TransferCli, SunThroughTheOpening) {
  // Sun from the south at 30°: the sunlit floor patch x ∈ [1, 3], y ∈ [0.9, 2.4]/tan 30° − 0.85 … lies below the
  // work plane; sensors in the beam get direct sun E_vn sin 30° (facing up), the others none.
  const auto r = run("transfer " + kScene + " --sensors " + kSensors + kFast +
                     "--sky cie-clear --sun-altitude 30 --sun-azimuth 180 --sun-illuminance 80000 --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto t = parse_output(r.out);
  const std::size_t sun = t.require_column("sun_lx", "csv"), x = t.require_column("x", "csv"), y = t.require_column("y", "csv");
  int lit = 0;
  for (const auto& row : t.rows) {
    const double e = apps::parse_double(row[sun], "sun"), px = apps::parse_double(row[x], "x"), py = apps::parse_double(row[y], "y");
    // Beam at the work plane: y between (0.9 − 0.85)/tan 30° and (2.4 − 0.85)/tan 30°, x in [1, 3].
    const bool in_beam = px > 1 && px < 3 && py > 0.05 / std::tan(dl::deg_to_rad(30.0)) && py < 1.55 / std::tan(dl::deg_to_rad(30.0));
    if (in_beam) EXPECT_NEAR(e, 40000.0, 1e-6) << px << " " << py;
    else EXPECT_EQ(e, 0.0) << px << " " << py;
    lit += e > 0.0;
  }
  EXPECT_GT(lit, 5);
}

TEST(TransferCli, BadInputGivesOneLineAndExitTwo) {
  for (const std::string& args : {"transfer " + kScene + " --sensors " + kSensors + " --bands 0",
                                  "transfer /nonexistent.obj --sensors " + kSensors,
                                  "transfer " + kScene + " --sensors " + kSensors + " --shard 3/2 --out /tmp/x",
                                  "transfer " + kScene + " --sensors /nonexistent.csv",
                                  "transfer " + kScene + " --sensors " + kSensors + " --sky nonsense"}) {
    const auto r = run(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("daylight: error: ", 0), 0u) << r.err;
  }
}

}  // namespace
