#pragma once
// Small glTF 2.0 files written by tests: a binary buffer built from float/uint arrays, embedded as a
// base64 data URI (.gltf) or as the BIN chunk of a GLB container (.glb).

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace test_gltf {

/// The binary buffer of a test file; add_* append 4-byte aligned arrays and return their byte offset.
struct Bin {
  std::vector<unsigned char> bytes;
  template <class T>
  std::size_t add(const std::vector<T>& values) {
    while (bytes.size() % 4) bytes.push_back(0);
    const std::size_t offset = bytes.size();
    bytes.resize(offset + values.size() * sizeof(T));
    if (!values.empty()) std::memcpy(bytes.data() + offset, values.data(), values.size() * sizeof(T));
    return offset;
  }
};

inline std::string base64(const std::vector<unsigned char>& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (in[i] << 16) | (in[i + 1] << 8) | in[i + 2];
    out += k[v >> 18], out += k[(v >> 12) & 63], out += k[(v >> 6) & 63], out += k[v & 63];
  }
  if (i + 1 == in.size()) {
    const unsigned v = in[i] << 16;
    out += k[v >> 18], out += k[(v >> 12) & 63], out += "==";
  } else if (i + 2 == in.size()) {
    const unsigned v = (in[i] << 16) | (in[i + 1] << 8);
    out += k[v >> 18], out += k[(v >> 12) & 63], out += k[(v >> 6) & 63], out += '=';
  }
  return out;
}

/// A .gltf JSON: asset, the buffer as a data URI, then `members` (",\"nodes\":[...],..." without the
/// leading comma).
inline std::string gltf(const std::string& members, const Bin& bin) {
  return "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":" + std::to_string(bin.bytes.size()) +
         ",\"uri\":\"data:application/octet-stream;base64," + base64(bin.bytes) + "\"}]," + members + "}";
}

/// A .glb: 12-byte header "glTF" v2, a JSON chunk (space-padded), a BIN chunk (zero-padded).
inline std::string glb(const std::string& members, const Bin& bin) {
  std::string json = "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":" + std::to_string(bin.bytes.size()) +
                     "}]," + members + "}";
  while (json.size() % 4) json += ' ';
  std::vector<unsigned char> b = bin.bytes;
  while (b.size() % 4) b.push_back(0);
  std::string out = "glTF";
  auto u32 = [&](std::uint32_t v) {
    char c[4];
    std::memcpy(c, &v, 4);
    out.append(c, 4);
  };
  u32(2);
  u32(static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + b.size()));
  u32(static_cast<std::uint32_t>(json.size()));
  u32(0x4E4F534Au);  // "JSON"
  out += json;
  u32(static_cast<std::uint32_t>(b.size()));
  u32(0x004E4942u);  // "BIN\0"
  out.append(reinterpret_cast<const char*>(b.data()), b.size());
  return out;
}

/// A unit square in the glTF x–y plane (z = 0) as two triangles: accessor 0 POSITION (4 × VEC3 float),
/// accessor 1 indices (6 × uint32), bufferViews 0 and 1. Returns the JSON members for them.
inline std::string unit_square(Bin& bin, const std::vector<float>& positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0},
                               const std::vector<std::uint32_t>& indices = {0, 1, 2, 0, 2, 3}) {
  const std::size_t p = bin.add(positions), i = bin.add(indices);
  return "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":" + std::to_string(p) + ",\"byteLength\":" +
         std::to_string(positions.size() * 4) + "},{\"buffer\":0,\"byteOffset\":" + std::to_string(i) +
         ",\"byteLength\":" + std::to_string(indices.size() * 4) +
         "}],\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":" + std::to_string(positions.size() / 3) +
         ",\"type\":\"VEC3\"},{\"bufferView\":1,\"componentType\":5125,\"count\":" + std::to_string(indices.size()) +
         ",\"type\":\"SCALAR\"}]";
}

}  // namespace test_gltf
