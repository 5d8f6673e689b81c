#pragma once
// Transfer files (DESIGN.md §6): precomputed transfer keyed by a hash of everything it depends on
// (geometry, reflectances, points, settings), with a versioned header and a checksum, written to a
// temporary name and renamed. A file whose version or key differs is stale, one whose size or checksum is
// wrong is corrupt: both are recomputed, never trusted. The same format holds the shards of
// `daylight transfer --shard I/N` and their merge.
//
// Layout (little-endian): magic "DLTRNSF\0" · u32 format version · u64 key · u32 shard index · u32 shard
// count · u64 point offset · u64 total points · u64 payload bytes · u64 payload checksum (FNV-1a 64
// [Fowler–Noll–Vo, draft-eastlake-fnv-17]) · payload: u32 metadata length, metadata (UTF-8 text),
// u32 field count, per field: u32 name length, name, i32 bands, u64 points, f64 sky[points × bands²],
// f64 ground[points]; then (version 2) u32 sky-patch field count, per field: u32 name length, name,
// i32 subdivision, i32 group, u64 points, u64 stored, u64 offsets[points + 1], u32 patch[stored],
// f64 value[stored] (dl::PatchField). A version-1 file (SH only) is stale: recomputed, never trusted.

#include <cstdint>
#include <filesystem>
#include <istream>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "apps/scene_io.hpp"
#include "apps/sensors.hpp"
#include "daylight/transfer_data.hpp"

namespace apps {

inline constexpr std::uint32_t kTransferFileVersion = 2;

/// 64-bit FNV-1a, incremental.
class Fnv1a64 {
 public:
  void add(const void* data, std::size_t bytes);
  template <class T>
  void add_values(std::span<const T> v) { add(v.data(), v.size_bytes()); }
  void add_string(const std::string& s);
  std::uint64_t value() const { return m_h; }

 private:
  std::uint64_t m_h = 0xcbf29ce484222325ull;
};

/// Key of a transfer computation: hash of the mesh (positions, normals, triangles, reflectances), the
/// sensor points and a text describing every setting that changes the result.
std::uint64_t transfer_key(const Mesh& mesh, const std::vector<Sensor>& sensors, const std::string& settings_text);

struct TransferFile {
  std::uint64_t key = 0;
  std::uint32_t shard_index = 0;   ///< 0-based
  std::uint32_t shard_count = 1;
  std::uint64_t point_offset = 0;  ///< index of this shard's first sensor in the whole set
  std::uint64_t total_points = 0;  ///< sensors of the whole set
  std::string metadata;            ///< free text (settings, statistics, command line)
  std::vector<std::pair<std::string, dl::TransferField>> fields;  ///< e.g. "sensors", "sensors_direct", "vertices"
  /// Sky-patch fields, e.g. "sensors_direct_patches", "sensors_interreflected_patches" (may be none).
  std::vector<std::pair<std::string, dl::PatchField>> patch_fields;

  /// The field of that name; throws dl::InvalidArgument naming the file's fields when absent.
  const dl::TransferField& field(const std::string& name) const;
  /// The SH field or sky-patch field of that name, or nullptr.
  const dl::TransferField* find_field(const std::string& name) const;
  const dl::PatchField* find_patch_field(const std::string& name) const;
};

/// Writes atomically (temporary name + rename). Throws std::runtime_error on I/O failure.
void write_transfer_file(const std::filesystem::path& path, const TransferFile& file);

enum class CacheStatus { Valid, Missing, Stale, Corrupt };
std::string to_string(CacheStatus s);

struct TransferLoad {
  CacheStatus status = CacheStatus::Missing;
  std::string message;  ///< why it is not valid (one line)
  TransferFile file;
};

/// Reads and verifies a transfer file. expected_key = 0 accepts any key (merge, inspection). Never throws
/// for a bad file: the status says what is wrong.
TransferLoad read_transfer_file(const std::filesystem::path& path, std::uint64_t expected_key);
/// The same from a stream of `size` bytes; `name` stands for the file in messages (used by the fuzzer).
TransferLoad read_transfer_stream(std::istream& in, std::uint64_t size, const std::string& name,
                                  std::uint64_t expected_key);

/// Merges the shards of one computation (same key and shard count, every index once) into one file's
/// content, fields concatenated in point order. Throws dl::InvalidArgument naming the problem.
TransferFile merge_transfer_shards(const std::vector<TransferFile>& shards);

}  // namespace apps
