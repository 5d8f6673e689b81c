#include "apps/transfer_cache.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

#include "apps/file_io.hpp"
#include "daylight/error.hpp"

namespace apps {

namespace {

constexpr char kMagic[8] = {'D', 'L', 'T', 'R', 'N', 'S', 'F', '\0'};
constexpr std::size_t kHeaderBytes = 8 + 4 + 8 + 4 + 4 + 8 + 8 + 8 + 8;

// Writes bytes to the stream and the checksum.
struct PayloadWriter {
  std::ostream& out;
  Fnv1a64 sum;
  std::uint64_t bytes = 0;
  bool count_only = false;
  void raw(const void* p, std::size_t n) {
    if (!count_only) {
      out.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
      sum.add(p, n);
    }
    bytes += n;
  }
  template <class T>
  void value(T v) { raw(&v, sizeof v); }
  void text(const std::string& s) {
    value(static_cast<std::uint32_t>(s.size()));
    raw(s.data(), s.size());
  }
};

void write_payload(PayloadWriter& w, const TransferFile& f) {
  w.text(f.metadata);
  w.value(static_cast<std::uint32_t>(f.fields.size()));
  for (const auto& [name, field] : f.fields) {
    if (!field.consistent()) throw dl::InvalidArgument("transfer field '" + name + "' has inconsistent sizes");
    w.text(name);
    w.value(static_cast<std::int32_t>(field.bands));
    w.value(static_cast<std::uint64_t>(field.points));
    w.raw(field.sky.data(), field.sky.size() * sizeof(double));
    w.raw(field.ground.data(), field.ground.size() * sizeof(double));
  }
  w.value(static_cast<std::uint32_t>(f.patch_fields.size()));
  for (const auto& [name, field] : f.patch_fields) {
    if (!field.consistent()) throw dl::InvalidArgument("sky-patch field '" + name + "' is inconsistent");
    w.text(name);
    w.value(static_cast<std::int32_t>(field.subdivision));
    w.value(static_cast<std::int32_t>(field.group));
    w.value(static_cast<std::uint64_t>(field.points));
    w.value(static_cast<std::uint64_t>(field.value.size()));
    if (field.points > 0) w.raw(field.offsets.data(), field.offsets.size() * sizeof(std::uint64_t));
    w.raw(field.patch.data(), field.patch.size() * sizeof(std::uint32_t));
    w.raw(field.value.data(), field.value.size() * sizeof(double));
  }
}

struct Reader {
  std::istream& in;
  Fnv1a64 sum;
  std::uint64_t remaining;
  bool ok = true;
  void raw(void* p, std::size_t n) {
    if (!ok || n > remaining) {
      ok = false;
      return;
    }
    in.read(static_cast<char*>(p), static_cast<std::streamsize>(n));
    if (!in) {
      ok = false;
      return;
    }
    sum.add(p, n);
    remaining -= n;
  }
  template <class T>
  T value() {
    T v{};
    raw(&v, sizeof v);
    return v;
  }
  std::string text() {
    const auto n = value<std::uint32_t>();
    if (!ok || n > remaining) {
      ok = false;
      return {};
    }
    std::string s(n, '\0');
    raw(s.data(), n);
    return s;
  }
};

// 'path' (built by appending: GCC 12 warns falsely on "'" + std::string).
std::string quoted(const std::filesystem::path& p) {
  std::string s(1, '\'');
  s += p.string();
  s += '\'';
  return s;
}

}  // namespace

void Fnv1a64::add(const void* data, std::size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint64_t h = m_h;
  for (std::size_t i = 0; i < bytes; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  m_h = h;
}

void Fnv1a64::add_string(const std::string& s) {
  const auto n = static_cast<std::uint64_t>(s.size());
  add(&n, sizeof n);
  add(s.data(), s.size());
}

std::uint64_t transfer_key(const Mesh& mesh, const std::vector<Sensor>& sensors, const std::string& settings_text) {
  Fnv1a64 h;
  h.add_string("daylight transfer v" + std::to_string(kTransferFileVersion));
  h.add_values(std::span<const dl::Vec3>(mesh.positions));
  h.add_values(std::span<const dl::Vec3>(mesh.normals));
  h.add_values(std::span<const std::array<std::uint32_t, 3>>(mesh.triangles));
  const auto rho = mesh.triangle_reflectances();
  h.add_values(std::span<const double>(rho));
  // The panes (none in an unglazed scene, whose key is therefore what it was) and the sidedness.
  const dl::SceneGeometry g = mesh.geometry();
  h.add_string("sides " + std::to_string(static_cast<int>(mesh.sides)));
  h.add_values(std::span<const std::uint8_t>(g.triangle_one_sided));
  h.add_values(std::span<const double>(g.triangle_diffuse_transmittance));
  if (!g.glazings.empty()) {
    h.add_string("glazing");
    for (const dl::Glazing& gl : g.glazings) {
      const double v[3] = {static_cast<double>(gl.model), gl.normal_transmittance, gl.refractive_index};
      h.add(v, sizeof v);
    }
    h.add_values(std::span<const std::int32_t>(g.triangle_glazing));
  }
  for (const Sensor& s : sensors) {
    h.add(&s.position, sizeof s.position);
    h.add(&s.normal, sizeof s.normal);
  }
  h.add_string(settings_text);
  const std::uint64_t v = h.value();
  return v == 0 ? 1 : v;  // 0 means "any key" to the reader
}

const dl::TransferField& TransferFile::field(const std::string& name) const {
  for (const auto& [n, f] : fields)
    if (n == name) return f;
  std::string names;
  for (const auto& [n, f] : fields) {
    if (!names.empty()) names += ", ";
    names += n;
  }
  throw dl::InvalidArgument("transfer file has no field '" + name + "' (fields: " + names + ")");
}

const dl::TransferField* TransferFile::find_field(const std::string& name) const {
  for (const auto& [n, f] : fields)
    if (n == name) return &f;
  return nullptr;
}

const dl::PatchField* TransferFile::find_patch_field(const std::string& name) const {
  for (const auto& [n, f] : patch_fields)
    if (n == name) return &f;
  return nullptr;
}

void write_transfer_file(const std::filesystem::path& path, const TransferFile& f) {
  std::ostringstream null_stream;
  PayloadWriter counter{null_stream, {}, 0, true};
  write_payload(counter, f);
  // The checksum needs the payload first: compute it in a dry pass over the same bytes.
  Fnv1a64 checksum;
  {
    struct Hashing : std::streambuf {
      Fnv1a64* h;
      std::streamsize xsputn(const char* s, std::streamsize n) override {
        h->add(s, static_cast<std::size_t>(n));
        return n;
      }
      int overflow(int c) override {
        if (c != EOF) {
          const char ch = static_cast<char>(c);
          h->add(&ch, 1);
        }
        return c;
      }
    } buf;
    buf.h = &checksum;
    std::ostream hs(&buf);
    PayloadWriter w{hs, {}, 0, false};
    write_payload(w, f);
  }
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(kMagic, 8);
    auto put = [&](auto v) { out.write(reinterpret_cast<const char*>(&v), sizeof v); };
    put(kTransferFileVersion);
    put(f.key);
    put(f.shard_index);
    put(f.shard_count);
    put(f.point_offset);
    put(f.total_points);
    put(counter.bytes);
    put(checksum.value());
    PayloadWriter w{out, {}, 0, false};
    write_payload(w, f);
  });
}

std::string to_string(CacheStatus s) {
  switch (s) {
    case CacheStatus::Valid: return "valid";
    case CacheStatus::Missing: return "missing";
    case CacheStatus::Stale: return "stale";
    case CacheStatus::Corrupt: return "corrupt";
  }
  return "?";
}

TransferLoad read_transfer_file(const std::filesystem::path& path, std::uint64_t expected_key) {
  TransferLoad r;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    r.status = CacheStatus::Missing;
    r.message = quoted(path) + " does not exist";
    return r;
  }
  const auto size = std::filesystem::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (!in || ec) {
    r.status = CacheStatus::Corrupt;
    r.message = quoted(path) + " cannot be read";
    return r;
  }
  return read_transfer_stream(in, size, path.string(), expected_key);
}

TransferLoad read_transfer_stream(std::istream& in, std::uint64_t size, const std::string& source,
                                  std::uint64_t expected_key) {
  TransferLoad r;
  const std::filesystem::path path(source);
  auto corrupt = [&](const std::string& why) {
    r.status = CacheStatus::Corrupt;
    r.message = quoted(path) + " is corrupt: " + why;
    r.file = {};
    return r;
  };
  char magic[8] = {};
  in.read(magic, 8);
  if (!in || std::memcmp(magic, kMagic, 8) != 0) return corrupt("not a daylight transfer file");
  auto get = [&](auto& v) { in.read(reinterpret_cast<char*>(&v), sizeof v); };
  std::uint32_t version = 0;
  get(version);
  TransferFile& f = r.file;
  std::uint64_t payload = 0, checksum = 0;
  get(f.key);
  get(f.shard_index);
  get(f.shard_count);
  get(f.point_offset);
  get(f.total_points);
  get(payload);
  get(checksum);
  if (!in) return corrupt("truncated header");
  if (version != kTransferFileVersion) {
    r.status = CacheStatus::Stale;
    r.message = quoted(path) + " has format version " + std::to_string(version) + ", this program writes " +
                std::to_string(kTransferFileVersion);
    r.file = {};
    return r;
  }
  if (expected_key != 0 && f.key != expected_key) {
    r.status = CacheStatus::Stale;
    r.message = quoted(path) + " was computed for other geometry, materials, sensors or settings";
    r.file = {};
    return r;
  }
  if (size != kHeaderBytes + payload) return corrupt("size " + std::to_string(size) + " bytes, header says " +
                                                     std::to_string(kHeaderBytes + payload));
  Reader rd{in, {}, payload};
  f.metadata = rd.text();
  const auto count = rd.value<std::uint32_t>();
  for (std::uint32_t i = 0; rd.ok && i < count; ++i) {
    std::string name = rd.text();
    const auto bands = rd.value<std::int32_t>();
    const auto points = rd.value<std::uint64_t>();
    if (!rd.ok || bands < 1 || bands > 64) return corrupt("bad field header");
    const std::uint64_t nsky = points * static_cast<std::uint64_t>(bands) * static_cast<std::uint64_t>(bands);
    if (points > rd.remaining / 8 || nsky > rd.remaining / 8) return corrupt("field larger than the file");
    dl::TransferField field;
    field.bands = bands;
    field.points = points;
    field.sky.resize(nsky);
    field.ground.resize(points);
    rd.raw(field.sky.data(), nsky * 8);
    rd.raw(field.ground.data(), points * 8);
    f.fields.emplace_back(std::move(name), std::move(field));
  }
  const auto patch_count = rd.value<std::uint32_t>();
  for (std::uint32_t i = 0; rd.ok && i < patch_count; ++i) {
    std::string name = rd.text();
    dl::PatchField field;
    field.subdivision = rd.value<std::int32_t>();
    field.group = rd.value<std::int32_t>();
    field.points = rd.value<std::uint64_t>();
    const auto stored = rd.value<std::uint64_t>();
    if (!rd.ok) return corrupt("bad sky-patch field header");
    if (field.points >= rd.remaining / 8 || stored > rd.remaining / 12) return corrupt("sky-patch field larger than the file");
    if (field.points > 0) {
      field.offsets.resize(field.points + 1);
      rd.raw(field.offsets.data(), field.offsets.size() * sizeof(std::uint64_t));
    }
    field.patch.resize(stored);
    field.value.resize(stored);
    rd.raw(field.patch.data(), stored * sizeof(std::uint32_t));
    rd.raw(field.value.data(), stored * sizeof(double));
    if (!rd.ok || !field.consistent()) return corrupt("sky-patch field '" + name + "' is inconsistent");
    f.patch_fields.emplace_back(std::move(name), std::move(field));
  }
  if (!rd.ok || rd.remaining != 0) return corrupt("payload does not match its header");
  if (rd.sum.value() != checksum) return corrupt("checksum mismatch");
  r.status = CacheStatus::Valid;
  return r;
}

TransferFile merge_transfer_shards(const std::vector<TransferFile>& shards) {
  if (shards.empty()) throw dl::InvalidArgument("merge: no shard files given");
  std::vector<const TransferFile*> order;
  for (const auto& s : shards) order.push_back(&s);
  std::sort(order.begin(), order.end(), [](auto a, auto b) { return a->shard_index < b->shard_index; });
  const std::uint32_t n = order.front()->shard_count;
  if (order.size() != n)
    throw dl::InvalidArgument("merge: " + std::to_string(order.size()) + " shard file(s) given, the computation has " +
                              std::to_string(n));
  TransferFile out;
  out.key = order.front()->key;
  out.total_points = order.front()->total_points;
  out.metadata = order.front()->metadata;
  std::uint64_t next = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const TransferFile& s = *order[i];
    if (s.key != out.key || s.shard_count != n || s.total_points != out.total_points)
      throw dl::InvalidArgument("merge: shard " + std::to_string(s.shard_index + 1) + "/" + std::to_string(s.shard_count) +
                                " belongs to another computation");
    if (s.shard_index != i) throw dl::InvalidArgument("merge: shard " + std::to_string(i + 1) + "/" + std::to_string(n) + " is missing or given twice");
    if (s.point_offset != next) throw dl::InvalidArgument("merge: shard " + std::to_string(i + 1) + " starts at point " +
                                                          std::to_string(s.point_offset) + ", expected " + std::to_string(next));
    std::uint64_t pts = 0;
    for (const auto& [name, field] : s.fields) {
      if (name == "vertices") {
        if (i == 0) out.fields.emplace_back(name, field);  // identical in every shard
        continue;
      }
      pts = field.points;
      const std::string& field_name = name;  // (clang 14 cannot capture a structured binding)
      auto it = std::find_if(out.fields.begin(), out.fields.end(), [&](const auto& p) { return p.first == field_name; });
      if (it == out.fields.end()) {
        if (i != 0) throw dl::InvalidArgument("merge: field '" + name + "' appears only from shard " + std::to_string(i + 1));
        out.fields.emplace_back(name, field);
      } else {
        dl::append_points(it->second, field);
      }
    }
    for (const auto& [name, field] : s.patch_fields) {
      const std::string& field_name = name;
      auto it = std::find_if(out.patch_fields.begin(), out.patch_fields.end(),
                             [&](const auto& p) { return p.first == field_name; });
      if (it == out.patch_fields.end()) {
        if (i != 0) throw dl::InvalidArgument("merge: sky-patch field '" + name + "' appears only from shard " + std::to_string(i + 1));
        out.patch_fields.emplace_back(name, field);
      } else {
        dl::append_points(it->second, field);
      }
    }
    next += pts;
  }
  if (next != out.total_points)
    throw dl::InvalidArgument("merge: shards hold " + std::to_string(next) + " points, expected " + std::to_string(out.total_points));
  out.point_offset = 0;
  out.shard_index = 0;
  out.shard_count = 1;
  return out;
}

}  // namespace apps
