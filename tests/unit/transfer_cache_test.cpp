// Transfer files: round trip, hit / stale / corrupt / missing, shard merge, keys.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "apps/transfer_cache.hpp"
#include "daylight/error.hpp"

namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("transfer_cache_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

dl::TransferField field(int bands, std::size_t points, double base) {
  dl::TransferField f(bands, points);
  for (std::size_t i = 0; i < f.sky.size(); ++i) f.sky[i] = base + 0.001 * static_cast<double>(i);
  for (std::size_t i = 0; i < f.ground.size(); ++i) f.ground[i] = -base - static_cast<double>(i);
  return f;
}

apps::TransferFile sample(std::uint64_t key) {
  apps::TransferFile f;
  f.key = key;
  f.total_points = 5;
  f.metadata = "bands=3 rays=64";
  f.fields.emplace_back("sensors", field(3, 5, 1.0));
  f.fields.emplace_back("vertices", field(3, 7, 2.0));
  return f;
}

void flip_byte(const fs::path& p, std::streamoff at) {
  std::fstream io(p, std::ios::in | std::ios::out | std::ios::binary);
  io.seekg(at);
  char c = 0;
  io.read(&c, 1);
  c = static_cast<char>(c ^ 0x5A);
  io.seekp(at);
  io.write(&c, 1);
}

TEST(TransferCache, RoundTripIsExact) {
  const fs::path d = temp_dir(), p = d / "t.dltransfer";
  const auto f = sample(42);
  apps::write_transfer_file(p, f);
  const auto r = apps::read_transfer_file(p, 42);
  ASSERT_EQ(r.status, apps::CacheStatus::Valid) << r.message;
  EXPECT_EQ(r.file.metadata, f.metadata);
  EXPECT_EQ(r.file.field("sensors").sky, f.fields[0].second.sky);
  EXPECT_EQ(r.file.field("vertices").ground, f.fields[1].second.ground);
  EXPECT_THROW((void)r.file.field("nope"), dl::InvalidArgument);
  // Nothing but the file itself is left in the directory (the temporary was renamed).
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator{}), 1);
  fs::remove_all(d);
}

TEST(TransferCache, MissingStaleAndCorrupt) {
  const fs::path d = temp_dir(), p = d / "t.dltransfer";
  EXPECT_EQ(apps::read_transfer_file(p, 42).status, apps::CacheStatus::Missing);
  apps::write_transfer_file(p, sample(42));
  EXPECT_EQ(apps::read_transfer_file(p, 43).status, apps::CacheStatus::Stale);  // other inputs
  EXPECT_EQ(apps::read_transfer_file(p, 0).status, apps::CacheStatus::Valid);   // any key
  flip_byte(p, 8);  // the format version
  EXPECT_EQ(apps::read_transfer_file(p, 42).status, apps::CacheStatus::Stale);
  flip_byte(p, 8);
  flip_byte(p, 200);  // inside the payload
  const auto c = apps::read_transfer_file(p, 42);
  EXPECT_EQ(c.status, apps::CacheStatus::Corrupt);
  EXPECT_NE(c.message.find("checksum"), std::string::npos) << c.message;
  flip_byte(p, 0);  // the magic
  EXPECT_EQ(apps::read_transfer_file(p, 42).status, apps::CacheStatus::Corrupt);
  apps::write_transfer_file(p, sample(42));
  fs::resize_file(p, fs::file_size(p) - 3);  // truncated
  EXPECT_EQ(apps::read_transfer_file(p, 42).status, apps::CacheStatus::Corrupt);
  fs::remove_all(d);
}

TEST(TransferCache, KeyChangesWithEveryInput) {
  apps::Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  m.triangles = {{0, 1, 2}};
  m.triangle_material = {0};
  m.materials = {{"grey", 0.5}};
  std::vector<apps::Sensor> s{{{0.2, 0.2, 0.5}, {0, 0, 1}}};
  const auto k = apps::transfer_key(m, s, "bands=3");
  EXPECT_EQ(k, apps::transfer_key(m, s, "bands=3"));
  EXPECT_NE(k, apps::transfer_key(m, s, "bands=4"));
  auto m2 = m;
  m2.materials[0].reflectance = 0.6;
  EXPECT_NE(k, apps::transfer_key(m2, s, "bands=3"));
  auto m3 = m;
  m3.positions[2].z = 1e-9;
  EXPECT_NE(k, apps::transfer_key(m3, s, "bands=3"));
  auto s2 = s;
  s2[0].normal = {0, 1, 0};
  EXPECT_NE(k, apps::transfer_key(m, s2, "bands=3"));
}

TEST(TransferCache, MergeShards) {
  apps::TransferFile a, b;
  for (auto* f : {&a, &b}) {
    f->key = 9;
    f->shard_count = 2;
    f->total_points = 5;
  }
  a.shard_index = 0;
  a.point_offset = 0;
  a.fields.emplace_back("sensors", field(2, 3, 1.0));
  b.shard_index = 1;
  b.point_offset = 3;
  b.fields.emplace_back("sensors", field(2, 2, 5.0));
  const auto m = apps::merge_transfer_shards({b, a});  // any order
  const auto& s = m.field("sensors");
  ASSERT_EQ(s.points, 5u);
  EXPECT_EQ(s.sky[0], 1.0);
  EXPECT_EQ(s.sky[3 * 4], 5.0);
  EXPECT_EQ(m.shard_count, 1u);
  EXPECT_THROW(apps::merge_transfer_shards({a}), dl::InvalidArgument);      // one missing
  EXPECT_THROW(apps::merge_transfer_shards({a, a}), dl::InvalidArgument);   // twice
  auto c = b;
  c.key = 10;
  EXPECT_THROW(apps::merge_transfer_shards({a, c}), dl::InvalidArgument);   // another computation
}

}  // namespace

// PatchField::consistent, the reader's guard: offsets that jump past the stored values and come back
// (the fuzzer's find, tests/regression/inputs/transfer_cache/patch_offsets_past_the_values.bin) are refused
// before any value is read; a well-formed field is accepted.
TEST(TransferCache, PatchOffsetsBeyondTheValuesAreInconsistent) {
  dl::PatchField f;
  f.subdivision = 1;
  f.points = 2;
  f.offsets = {0, 1, 2};
  f.patch = {3, 7};
  f.value = {0.5, 0.25};
  EXPECT_TRUE(f.consistent());
  f.offsets = {0, 5, 2};  // past the end, then back to value.size()
  EXPECT_FALSE(f.consistent());
  f.offsets = {0, 2, 1};  // decreasing
  EXPECT_FALSE(f.consistent());
  f.offsets = {0, 0, 0};
  f.patch.clear();
  f.value.clear();
  EXPECT_TRUE(f.consistent());  // two points that see no patch
  f.offsets = {0, 3, 0};
  EXPECT_FALSE(f.consistent());
}
