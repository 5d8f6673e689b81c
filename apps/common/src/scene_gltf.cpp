// glTF 2.0 (.gltf JSON, .glb binary) reader: tinygltf parses the container, JSON and data URIs; every
// index, accessor range and value this reader uses is checked here (tinygltf does not check them), with
// messages naming the glTF object (accessor / mesh / primitive / node / material index) and the value.
// Geometry: TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN primitives of the nodes of the default scene (all
// root nodes when the file has no scene), node transforms (matrix or TRS) composed down the hierarchy,
// normals by the inverse transpose, winding reversed under a mirroring transform (negative determinant,
// glTF 2.0 §3.7.4). Float and (KHR_mesh_quantization) integer, normalised or not, attributes. Sparse
// accessors and compressed geometry (Draco, meshopt) are not supported: an error, never a silent gap.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <tiny_gltf.h>

#include "daylight/error.hpp"
#include "scene_readers.hpp"

namespace apps::scene_detail {

namespace {

using dl::Vec3;
using Mat4 = std::array<double, 16>;  // column-major, as glTF
constexpr Mat4 kIdentity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double s = 0.0;
      for (int k = 0; k < 4; ++k) s += a[static_cast<std::size_t>(k * 4 + i)] * b[static_cast<std::size_t>(j * 4 + k)];
      r[static_cast<std::size_t>(j * 4 + i)] = s;
    }
  return r;
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  std::string out;
  for (char c : s)
    if (!(c == ' ' && !out.empty() && out.back() == ' ')) out += c;
  return out;
}

// tinygltf's file-system callbacks → the scene's resolver (user_data).
bool fs_exists(const std::string& name, void* user) {
  const auto& resolver = *static_cast<const SceneFileResolver*>(user);
  return resolver && resolver(name).has_value();
}
std::string fs_expand(const std::string& name, void*) { return name; }
bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& name, void* user) {
  const auto& resolver = *static_cast<const SceneFileResolver*>(user);
  const auto text = resolver ? resolver(name) : std::nullopt;
  if (!text) {
    if (err) *err = "not found";
    return false;
  }
  out->assign(text->begin(), text->end());
  return true;
}
bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "writing is not supported";
  return false;
}

class GltfReader {
 public:
  GltfReader(const std::string& name, const Frame& frame, std::vector<std::string>& warnings)
      : m_name(name), m_frame(frame), m_warnings(warnings) {}

  RawMesh read(std::string_view bytes, bool binary, const SceneFileResolver& resolver) {
    check_container(bytes, binary);
    tinygltf::TinyGLTF loader;
    // Textures are not needed (reflectance from the factors): skip image decoding.
    loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                             void*) { return true; },
                          nullptr);
    loader.SetFsCallbacks({&fs_exists, &fs_expand, &fs_read, &fs_write, const_cast<SceneFileResolver*>(&resolver)});
    std::string err, warn;
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    const auto size = static_cast<unsigned int>(bytes.size());
    const bool ok = binary ? loader.LoadBinaryFromMemory(&m_model, &err, &warn, data, size, "")
                           : loader.LoadASCIIFromString(&m_model, &err, &warn, bytes.data(), size, "");
    if (!ok) fail("is not a readable glTF file: " + (err.empty() ? std::string("parse error") : one_line(err)));
    if (!warn.empty()) m_warnings.push_back(m_name + ": " + one_line(warn));
    for (const std::string& e : m_model.extensionsRequired)
      if (e != "KHR_mesh_quantization" && e.rfind("KHR_materials_", 0) != 0 && e.rfind("KHR_texture_", 0) != 0 &&
          e.rfind("EXT_texture_", 0) != 0 && e != "KHR_lights_punctual")
        fail("requires the extension '" + e + "', which this reader does not support (its geometry cannot be read)");
    RawMesh out;
    for (std::size_t i = 0; i < m_model.materials.size(); ++i) out.mesh.materials.push_back(material(i));
    m_visited.assign(m_model.nodes.size(), false);
    std::vector<int> roots;
    if (!m_model.scenes.empty()) {
      const int s = m_model.defaultScene >= 0 ? m_model.defaultScene : 0;
      if (s >= static_cast<int>(m_model.scenes.size()))
        fail("scene = " + std::to_string(s) + " is out of range (the file has " + std::to_string(m_model.scenes.size()) + " scenes)");
      roots = m_model.scenes[static_cast<std::size_t>(s)].nodes;
      m_scene_label = "scene " + std::to_string(s);
    } else {
      // No scene: every node that is no other node's child.
      std::vector<bool> child(m_model.nodes.size(), false);
      for (const auto& n : m_model.nodes)
        for (int c : n.children)
          if (c >= 0 && static_cast<std::size_t>(c) < child.size()) child[static_cast<std::size_t>(c)] = true;
      for (std::size_t n = 0; n < child.size(); ++n)
        if (!child[n]) roots.push_back(static_cast<int>(n));
      m_scene_label = "the root nodes (no scene)";
    }
    for (int n : roots) visit(n, kIdentity, m_scene_label, out);
    if (!m_all_normals) out.corner_normals.clear();
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw dl::InvalidArgument("glTF '" + m_name + "' " + what); }

  // tinygltf converts JSON to its Value recursively: ~50 000 nested arrays overflow the stack (a crash, not
  // an error). glTF itself nests about 6 deep; `extras` may hold application JSON.
  static constexpr int kMaxJsonDepth = 512;

  void check_json_depth(std::string_view json) const {
    int depth = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < json.size(); ++i) {
      const char c = json[i];
      if (in_string) {
        if (c == '\\') ++i;
        else if (c == '"') in_string = false;
      } else if (c == '"') {
        in_string = true;
      } else if (c == '[' || c == '{') {
        if (++depth > kMaxJsonDepth)
          fail("nests JSON deeper than " + std::to_string(kMaxJsonDepth) + " levels (at byte " + std::to_string(i) + ")");
      } else if (c == ']' || c == '}') {
        --depth;
      }
    }
  }

  void check_container(std::string_view bytes, bool binary) const {
    if (bytes.size() > std::numeric_limits<unsigned int>::max()) fail("is larger than 4 GiB");
    const bool magic = bytes.size() >= 4 && bytes.substr(0, 4) == "glTF";
    if (binary && !magic) {
      std::string head;
      for (char c : bytes.substr(0, 4)) head += (c >= 0x20 && c < 0x7f) ? c : '?';
      fail("is not a GLB file: it starts with '" + head + "', not the GLB magic 'glTF'");
    }
    if (!binary) {
      if (magic) fail("is a binary GLB file, not JSON glTF: name it .glb");
      std::size_t i = bytes.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
      while (i < bytes.size() && (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\r' || bytes[i] == '\n')) ++i;
      if (i == bytes.size() || bytes[i] != '{')
        fail("is not a glTF JSON file: it does not start with a JSON object ('{')");
      check_json_depth(bytes);
    } else if (bytes.size() >= 20) {
      std::uint32_t json_length = 0;
      std::memcpy(&json_length, bytes.data() + 12, 4);
      check_json_depth(bytes.substr(20, json_length));  // tinygltf checks the chunk against the file
    }
  }

  // ---- materials (rules in apps/materials.hpp) -------------------------------------------------------

  double unit_number(const tinygltf::Value& v, const std::string& what, double lo, double hi) const {
    if (!v.IsNumber()) fail(what + " is not a number");
    const double x = v.GetNumberAsDouble();
    if (!(x >= lo && x <= hi))
      fail(what + " = " + dl::format_value(x) + " is out of range [" + dl::format_value(lo) + ", " + dl::format_value(hi) + "]");
    return x;
  }

  std::array<double, 4> colour(const tinygltf::Value& v, const std::string& what, std::size_t n) const {
    if (!v.IsArray() || v.ArrayLen() != n) fail(what + " is not " + std::to_string(n) + " numbers");
    std::array<double, 4> c{1, 1, 1, 1};
    for (std::size_t i = 0; i < n; ++i)
      c[i] = unit_number(v.Get(static_cast<int>(i)), what + "[" + std::to_string(i) + "]", 0.0, 1.0);
    return c;
  }

  const tinygltf::Value* extension(const tinygltf::Material& gm, const char* name) const {
    const auto it = gm.extensions.find(name);
    return it == gm.extensions.end() ? nullptr : &it->second;
  }

  Material material(std::size_t i) const {
    using O = ValueSource::Origin;
    const tinygltf::Material& gm = m_model.materials[i];
    const std::string at = "materials[" + std::to_string(i) + "]";
    Material m;
    m.name = gm.name.empty() ? "(material " + std::to_string(i) + ")" : gm.name;
    const std::string label = "material " + std::to_string(i) + " '" + m.name + "'";
    std::optional<std::array<double, 4>> base;
    if (const auto it = gm.values.find("baseColorFactor"); it != gm.values.end()) {
      if (it->second.number_array.size() != 4) fail(label + " pbrMetallicRoughness.baseColorFactor is not 4 numbers");
      tinygltf::Value::Array a;
      for (double x : it->second.number_array) a.emplace_back(x);
      base = colour(tinygltf::Value(std::move(a)), label + " baseColorFactor", 4);
    }
    const double y_base = base ? luminance_factor((*base)[0], (*base)[1], (*base)[2]) : 0.0;
    // Transmission (specular), its BLEND fallback, or diffuse transmission.
    double t = 0.0;
    ValueSource t_src{O::FormatDefault, "glTF without KHR_materials_transmission: no transmission"};
    if (const auto* ext = extension(gm, "KHR_materials_transmission")) {
      const std::string f = at + ".extensions.KHR_materials_transmission.transmissionFactor";
      if (ext->IsObject() && ext->Has("transmissionFactor")) {
        t = unit_number(ext->Get("transmissionFactor"), label + " transmissionFactor", 0.0, 1.0);
        t_src = {O::File, "glTF " + f};
      } else {
        t_src = {O::FormatDefault, "glTF " + f + " absent: 0"};
      }
    } else if (gm.alphaMode == "BLEND") {
      t = 1.0 - (base ? (*base)[3] : 1.0);
      t_src = {O::File, "glTF " + at + " alphaMode BLEND: 1 − baseColorFactor[3] (fallback, no KHR_materials_transmission)"};
    }
    double dt = 0.0, y_dt = 1.0;
    bool diffuse = false;
    if (const auto* ext = extension(gm, "KHR_materials_diffuse_transmission")) {
      diffuse = true;
      const std::string f = at + ".extensions.KHR_materials_diffuse_transmission";
      if (ext->IsObject() && ext->Has("diffuseTransmissionFactor"))
        dt = unit_number(ext->Get("diffuseTransmissionFactor"), label + " diffuseTransmissionFactor", 0.0, 1.0);
      if (ext->IsObject() && ext->Has("diffuseTransmissionColorFactor")) {
        const auto c = colour(ext->Get("diffuseTransmissionColorFactor"), label + " diffuseTransmissionColorFactor", 3);
        y_dt = luminance_factor(c[0], c[1], c[2]);
      }
      t_src = {O::File, "glTF " + f + ".diffuseTransmissionFactor × Y(diffuseTransmissionColorFactor)"};
    }
    const double a = diffuse ? dt : t;
    if (base) {
      m.reflectance = (1.0 - a) * y_base;
      m.source.reflectance = {O::File, "glTF " + at + ".pbrMetallicRoughness.baseColorFactor" + (a > 0.0 ? " × (1 − transmission)" : "")};
    } else {
      m.reflectance = (1.0 - a) * kDefaultReflectance;
      m.source.reflectance = {O::Default, "glTF " + at + " has no baseColorFactor (textures are not read)"};
    }
    m.transmittance = diffuse ? dt * y_dt : t * (base ? y_base : 1.0);
    m.source.transmittance = t_src;
    if (!diffuse && t > 0.0 && base) m.source.transmittance.detail += " × Y(baseColorFactor)";
    if (m.transmittance > 0.0) {
      m.kind = diffuse ? MaterialKind::Translucent : MaterialKind::Glass;
      m.source.kind = {O::File, diffuse ? "glTF KHR_materials_diffuse_transmission" : "transmittance > 0, not diffuse"};
    } else {
      m.kind = MaterialKind::Opaque;
      m.source.kind = {O::FormatDefault, "no transmission"};
    }
    m.ior = kDefaultIor;
    m.source.ior = {O::FormatDefault, "glTF without KHR_materials_ior: 1.5"};
    if (const auto* ext = extension(gm, "KHR_materials_ior"); ext && ext->IsObject() && ext->Has("ior")) {
      const tinygltf::Value& v = ext->Get("ior");
      if (!v.IsNumber()) fail(label + " KHR_materials_ior.ior is not a number");
      const double n = v.GetNumberAsDouble();
      if (n >= 1.0 && n <= 5.0) {
        m.ior = n;
        m.source.ior = {O::File, "glTF " + at + ".extensions.KHR_materials_ior.ior"};
      } else {
        m.source.ior = {O::Default, "glTF " + at + " KHR_materials_ior.ior " + dl::format_value(n) + " is outside [1, 5]"};
      }
    }
    m.double_sided = gm.doubleSided;
    m.source.double_sided = gm.additionalValues.count("doubleSided")
                                ? ValueSource{O::File, "glTF " + at + ".doubleSided"}
                                : ValueSource{O::FormatDefault, "glTF without doubleSided: single-sided"};
    return m;
  }

  // ---- accessors ---------------------------------------------------------------------------------------

  struct View {
    const unsigned char* data = nullptr;
    std::size_t stride = 0, count = 0;
    int component_type = 0, components = 0, component_size = 0, index = -1;
    bool normalized = false;
    std::string what;  // "accessor 3 (mesh 0 primitive 1 POSITION)"
  };

  View view(int accessor, const std::string& use, int type) const {
    const std::string what = "accessor " + std::to_string(accessor) + " (" + use + ")";
    if (accessor < 0 || static_cast<std::size_t>(accessor) >= m_model.accessors.size())
      fail(use + ": accessor " + std::to_string(accessor) + " is out of range (the file has " +
           std::to_string(m_model.accessors.size()) + " accessors)");
    const auto& acc = m_model.accessors[static_cast<std::size_t>(accessor)];
    if (acc.sparse.isSparse) fail(what + " is sparse, which this reader does not support");
    if (acc.type != type)
      fail(what + " has type " + std::to_string(acc.type) + " (valid here: " +
           (type == TINYGLTF_TYPE_SCALAR ? "SCALAR" : "VEC3") + ")");
    View v;
    v.index = accessor;
    v.what = what;
    v.count = acc.count;
    v.component_type = acc.componentType;
    v.normalized = acc.normalized;
    v.components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(acc.type));
    v.component_size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(acc.componentType));
    if (v.component_size <= 0 || v.components <= 0 || acc.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE)
      fail(what + " has componentType " + std::to_string(acc.componentType) + " (valid: 5120–5123, 5125, 5126)");
    if (acc.count == 0) return v;
    if (acc.bufferView < 0 || static_cast<std::size_t>(acc.bufferView) >= m_model.bufferViews.size())
      fail(what + " has bufferView " + std::to_string(acc.bufferView) + " (the file has " +
           std::to_string(m_model.bufferViews.size()) + "; an accessor without one is all zeros: not a surface)");
    const auto& bv = m_model.bufferViews[static_cast<std::size_t>(acc.bufferView)];
    const std::string bvw = "bufferView " + std::to_string(acc.bufferView) + " of " + what;
    if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= m_model.buffers.size())
      fail(bvw + " has buffer " + std::to_string(bv.buffer) + " (the file has " + std::to_string(m_model.buffers.size()) + ")");
    const auto& buf = m_model.buffers[static_cast<std::size_t>(bv.buffer)].data;
    if (bv.byteOffset > buf.size() || bv.byteLength > buf.size() - bv.byteOffset)
      fail(bvw + " (byteOffset " + std::to_string(bv.byteOffset) + ", byteLength " + std::to_string(bv.byteLength) +
           ") exceeds its buffer's " + std::to_string(buf.size()) + " bytes");
    const std::size_t element = static_cast<std::size_t>(v.component_size) * static_cast<std::size_t>(v.components);
    if (bv.byteStride != 0 && (bv.byteStride < element || bv.byteStride > 252))
      fail(bvw + " has byteStride " + std::to_string(bv.byteStride) + " (valid: " + std::to_string(element) + " … 252)");
    v.stride = bv.byteStride ? bv.byteStride : element;
    if (acc.byteOffset > bv.byteLength || element > bv.byteLength - acc.byteOffset ||
        (acc.count - 1) > (bv.byteLength - acc.byteOffset - element) / v.stride)
      fail(what + " (byteOffset " + std::to_string(acc.byteOffset) + ", count " + std::to_string(acc.count) +
           ", stride " + std::to_string(v.stride) + ") exceeds its bufferView's " + std::to_string(bv.byteLength) + " bytes");
    v.data = buf.data() + bv.byteOffset + acc.byteOffset;
    return v;
  }

  static double component(const View& v, std::size_t i, int c) {
    const unsigned char* p = v.data + i * v.stride + static_cast<std::size_t>(c * v.component_size);
    switch (v.component_type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: { float x; std::memcpy(&x, p, 4); return static_cast<double>(x); }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { std::uint32_t x; std::memcpy(&x, p, 4); return v.normalized ? x / 4294967295.0 : x; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t x; std::memcpy(&x, p, 2); return v.normalized ? x / 65535.0 : x; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return v.normalized ? *p / 255.0 : *p;
      case TINYGLTF_COMPONENT_TYPE_SHORT: { std::int16_t x; std::memcpy(&x, p, 2); return v.normalized ? std::max(x / 32767.0, -1.0) : x; }
      case TINYGLTF_COMPONENT_TYPE_BYTE: { const auto x = static_cast<std::int8_t>(*p); return v.normalized ? std::max(x / 127.0, -1.0) : x; }
      default: return 0.0;  // rejected in view()
    }
  }

  Vec3 vec3(const View& v, std::size_t i) const {
    Vec3 r;
    for (int c = 0; c < 3; ++c) {
      r[c] = component(v, i, c);
      if (!std::isfinite(r[c]))
        fail(v.what + " element " + std::to_string(i) + " component " + std::to_string(c) + " = " + dl::format_value(r[c]) +
             " is not finite");
    }
    return r;
  }

  // ---- nodes ---------------------------------------------------------------------------------------------

  Mat4 node_matrix(const tinygltf::Node& node, int index) const {
    const std::string what = "node " + std::to_string(index);
    auto finite = [&](const std::vector<double>& v, const char* field) {
      for (std::size_t i = 0; i < v.size(); ++i)
        if (!std::isfinite(v[i])) fail(what + " " + field + "[" + std::to_string(i) + "] = " + dl::format_value(v[i]) + " is not finite");
    };
    if (!node.matrix.empty()) {
      if (node.matrix.size() != 16) fail(what + " matrix has " + std::to_string(node.matrix.size()) + " numbers (valid: 16)");
      finite(node.matrix, "matrix");
      Mat4 m{};
      for (std::size_t i = 0; i < 16; ++i) m[i] = node.matrix[i];
      return m;
    }
    Mat4 t = kIdentity, r = kIdentity, s = kIdentity;
    if (!node.translation.empty()) {
      if (node.translation.size() != 3) fail(what + " translation has " + std::to_string(node.translation.size()) + " numbers (valid: 3)");
      finite(node.translation, "translation");
      t[12] = node.translation[0];
      t[13] = node.translation[1];
      t[14] = node.translation[2];
    }
    if (!node.rotation.empty()) {
      if (node.rotation.size() != 4) fail(what + " rotation has " + std::to_string(node.rotation.size()) + " numbers (valid: 4)");
      finite(node.rotation, "rotation");
      double x = node.rotation[0], y = node.rotation[1], z = node.rotation[2], w = node.rotation[3];
      const double len = std::sqrt(x * x + y * y + z * z + w * w);
      if (!(len > 1e-6) || !std::isfinite(len)) fail(what + " rotation is not a unit quaternion (length " + dl::format_value(len) + ")");
      x /= len, y /= len, z /= len, w /= len;
      r = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),     0,
           2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),     0,
           2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y), 0,
           0,                       0,                       0,                       1};
    }
    if (!node.scale.empty()) {
      if (node.scale.size() != 3) fail(what + " scale has " + std::to_string(node.scale.size()) + " numbers (valid: 3)");
      finite(node.scale, "scale");
      s[0] = node.scale[0];
      s[5] = node.scale[1];
      s[10] = node.scale[2];
    }
    return multiply(t, multiply(r, s));
  }

  // Depth first through the hierarchy, children in order; iterative (a deep chain must not exhaust the stack).
  void visit(int root, const Mat4& identity, const std::string& from, RawMesh& out) {
    struct Item {
      int index;
      Mat4 parent;
      std::string from;
    };
    std::vector<Item> stack{{root, identity, from}};
    while (!stack.empty()) {
      Item item = std::move(stack.back());
      stack.pop_back();
      const int index = item.index;
      if (index < 0 || static_cast<std::size_t>(index) >= m_model.nodes.size())
        fail(item.from + ": node " + std::to_string(index) + " is out of range (the file has " +
             std::to_string(m_model.nodes.size()) + " nodes)");
      const auto ui = static_cast<std::size_t>(index);
      if (m_visited[ui])
        fail("node " + std::to_string(index) + " is reached twice from " + m_scene_label +
             " (glTF nodes form trees: a cycle, or a node with two parents)");
      m_visited[ui] = true;
      const tinygltf::Node& node = m_model.nodes[ui];
      const Mat4 m = multiply(item.parent, node_matrix(node, index));
      for (double x : m)
        if (!std::isfinite(x)) fail("node " + std::to_string(index) + ": its transform through the hierarchy is not finite");
      if (node.mesh >= 0) {
        if (static_cast<std::size_t>(node.mesh) >= m_model.meshes.size())
          fail("node " + std::to_string(index) + " mesh " + std::to_string(node.mesh) + " is out of range (the file has " +
               std::to_string(m_model.meshes.size()) + " meshes)");
        const auto& gm = m_model.meshes[static_cast<std::size_t>(node.mesh)];
        const int object = static_cast<int>(out.mesh.objects.size());
        out.mesh.objects.push_back(!node.name.empty() ? node.name : !gm.name.empty() ? gm.name : "(node " + std::to_string(index) + ")");
        for (std::size_t p = 0; p < gm.primitives.size(); ++p) primitive(node.mesh, p, m, object, out);
      }
      for (auto c = node.children.rbegin(); c != node.children.rend(); ++c)
        stack.push_back({*c, m, "node " + std::to_string(index) + " children"});
    }
  }

  void primitive(int mesh_index, std::size_t p, const Mat4& m, int object, RawMesh& out) {
    const auto& prim = m_model.meshes[static_cast<std::size_t>(mesh_index)].primitives[p];
    const std::string where = "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(p);
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      if (mode < 0 || mode > 6) fail(where + " has mode " + std::to_string(prim.mode) + " (valid: 0 … 6)");
      if (m_skipped_primitives++ == 0)
        m_warnings.push_back(m_name + ": " + where + " (mode " + std::to_string(mode) + ": points or lines) and any like it are not surfaces: skipped");
      return;
    }
    if (prim.material < -1 || prim.material >= static_cast<int>(m_model.materials.size()))
      fail(where + " material " + std::to_string(prim.material) + " is out of range (the file has " +
           std::to_string(m_model.materials.size()) + " materials)");
    const auto pos_it = prim.attributes.find("POSITION");
    if (pos_it == prim.attributes.end()) fail(where + " has no POSITION attribute");
    const View pv = view(pos_it->second, where + " POSITION", TINYGLTF_TYPE_VEC3);
    const auto nrm_it = prim.attributes.find("NORMAL");
    std::optional<View> nv;
    if (nrm_it != prim.attributes.end()) {
      nv = view(nrm_it->second, where + " NORMAL", TINYGLTF_TYPE_VEC3);
      if (nv->count != pv.count)
        fail(nv->what + " has " + std::to_string(nv->count) + " elements, POSITION has " + std::to_string(pv.count));
    }
    // Normals by the cofactor matrix (det · inverse transpose), × sign(det) to keep their direction.
    const double a = m[0], b = m[4], c = m[8], d = m[1], e = m[5], f = m[9], g = m[2], h = m[6], k = m[10];
    const double det = a * (e * k - f * h) - b * (d * k - f * g) + c * (d * h - e * g);
    const double sg = det < 0.0 ? -1.0 : 1.0;
    const std::array<double, 9> cof{sg * (e * k - f * h), sg * (f * g - d * k), sg * (d * h - e * g),
                                    sg * (c * h - b * k), sg * (a * k - c * g), sg * (b * g - a * h),
                                    sg * (b * f - c * e), sg * (c * d - a * f), sg * (a * e - b * d)};
    if (pv.count >= 0xfffffff0u - out.mesh.positions.size()) fail(pv.what + ": more than 4e9 vertices in the scene");
    const auto base = static_cast<std::uint32_t>(out.mesh.positions.size());
    std::vector<Vec3> local_normals;
    for (std::size_t i = 0; i < pv.count; ++i) {
      const Vec3 q = vec3(pv, i);
      const Vec3 w{m[0] * q.x + m[4] * q.y + m[8] * q.z + m[12], m[1] * q.x + m[5] * q.y + m[9] * q.z + m[13],
                   m[2] * q.x + m[6] * q.y + m[10] * q.z + m[14]};
      const Vec3 world = m_frame.point(w);
      if (!std::isfinite(world.x) || !std::isfinite(world.y) || !std::isfinite(world.z))
        fail(pv.what + " element " + std::to_string(i) + ": the transformed position is not finite");
      out.mesh.positions.push_back(world);
      if (nv) {
        const Vec3 n = vec3(*nv, i);
        // cof as rows: (cof[0] cof[1] cof[2]) · n, ... (row i of the cofactor matrix of the upper 3×3).
        const Vec3 t{cof[0] * n.x + cof[1] * n.y + cof[2] * n.z, cof[3] * n.x + cof[4] * n.y + cof[5] * n.z,
                     cof[6] * n.x + cof[7] * n.y + cof[8] * n.z};
        local_normals.push_back(m_frame.direction(t));
      }
    }
    std::vector<std::uint32_t> idx;
    if (prim.indices >= 0) {
      const View iv = view(prim.indices, where + " indices", TINYGLTF_TYPE_SCALAR);
      if (iv.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && iv.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
          iv.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        fail(iv.what + " has componentType " + std::to_string(iv.component_type) + " (valid for indices: 5121, 5123, 5125)");
      if (iv.normalized) fail(iv.what + " is normalized (indices are integers)");
      idx.reserve(iv.count);
      for (std::size_t i = 0; i < iv.count; ++i) {
        const double x = component(iv, i, 0);
        if (!(x < static_cast<double>(pv.count)))
          fail(iv.what + " element " + std::to_string(i) + " = " + dl::format_value(x) + " is out of range (POSITION has " +
               std::to_string(pv.count) + " vertices; valid: 0 … " + std::to_string(pv.count ? pv.count - 1 : 0) + ")");
        idx.push_back(static_cast<std::uint32_t>(x));
      }
    } else {
      idx.resize(pv.count);
      for (std::size_t i = 0; i < pv.count; ++i) idx[i] = static_cast<std::uint32_t>(i);
    }
    if (mode == TINYGLTF_MODE_TRIANGLES && idx.size() % 3 != 0)
      fail(where + " has " + std::to_string(idx.size()) + " indices, not a multiple of 3 (TRIANGLES)");
    auto emit = [&](std::uint32_t i0, std::uint32_t i1, std::uint32_t i2) {
      if (det < 0.0) std::swap(i1, i2);  // a mirroring transform reverses the winding
      out.mesh.triangles.push_back({base + i0, base + i1, base + i2});
      out.mesh.triangle_material.push_back(prim.material);
      out.mesh.triangle_object.push_back(object);
      for (std::uint32_t li : {i0, i1, i2}) out.corner_normals.push_back(nv ? local_normals[li] : Vec3(0.0));
      if (!nv) m_all_normals = false;
    };
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      for (std::size_t t = 0; t + 2 < idx.size(); t += 3) emit(idx[t], idx[t + 1], idx[t + 2]);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (std::size_t t = 0; t + 2 < idx.size(); ++t)
        if (t % 2 == 0) emit(idx[t], idx[t + 1], idx[t + 2]);
        else emit(idx[t + 1], idx[t], idx[t + 2]);
    } else {
      for (std::size_t t = 1; t + 1 < idx.size(); ++t) emit(idx[0], idx[t], idx[t + 1]);
    }
  }

  std::string m_name;
  Frame m_frame;
  std::vector<std::string>& m_warnings;
  tinygltf::Model m_model;
  std::vector<bool> m_visited;
  std::string m_scene_label;
  bool m_all_normals = true;
  std::size_t m_skipped_primitives = 0;
};

}  // namespace

RawMesh read_gltf(std::string_view bytes, bool binary, const std::string& name, const Frame& frame,
                  const SceneFileResolver& resolver, std::vector<std::string>& warnings) {
  return GltfReader(name, frame, warnings).read(bytes, binary, resolver);
}

}  // namespace apps::scene_detail
