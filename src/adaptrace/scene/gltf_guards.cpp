// The glTF input guard (mesh_guards.h): what assimp's glTF 2 importer does not survive.

#include <adaptrace/scene/mesh_file_error.h>
#include <adaptrace/scene/mesh_guards.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace adaptrace {

namespace {

std::string ReadWholeFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The JSON of a .gltf, or the JSON and BIN chunks of a .glb; json is "" if there is none to
// find (assimp then reports the file as broken).
struct GltfFile {
  std::string json;
  std::optional<std::string> bin;  // the .glb's buffer 0
};

GltfFile ReadGltf(const std::filesystem::path& path, bool binary) {
  std::string bytes = ReadWholeFile(path);
  if (!binary) return {std::move(bytes), std::nullopt};
  const auto word = [&](size_t at) {
    uint32_t value = 0;
    for (size_t k = 4; k-- > 0;) value = value << 8 | static_cast<unsigned char>(bytes[at + k]);
    return value;
  };
  if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0) return {};
  if (word(4) != 2) {
    FailMeshFile(path,
                 fmt::format("binary glTF version {} is not supported (only glTF 2.0)", word(4)));
  }
  // Chunks: length, type, data, each padded to 4 bytes; JSON first, then optionally BIN.
  GltfFile file;
  for (size_t at = 12, chunk = 0; chunk < 2 && at + 8 <= bytes.size(); ++chunk) {
    const size_t length = std::min<size_t>(word(at), bytes.size() - at - 8);
    const std::string type = bytes.substr(at + 4, 4);
    if (chunk == 0 && type != "JSON") return {};
    std::string data = bytes.substr(at + 8, length);
    if (chunk == 0) file.json = std::move(data);
    if (chunk == 1 && type == std::string("BIN\0", 4)) file.bin = std::move(data);
    at += 8 + (length + 3) / 4 * 4;
  }
  return file;
}

// The bytes of a base64 "data:" URI, or nullopt if it is none or broken.
std::optional<std::string> DataUriBytes(std::string_view uri) {
  const size_t comma = uri.find(',');
  if (!uri.starts_with("data:") || comma == std::string_view::npos ||
      uri.substr(0, comma).find(";base64") == std::string_view::npos) {
    return std::nullopt;
  }
  std::string bytes;
  uint32_t bits = 0;
  int count = 0;
  for (const char c : uri.substr(comma + 1)) {
    int value;
    if (c >= 'A' && c <= 'Z')
      value = c - 'A';
    else if (c >= 'a' && c <= 'z')
      value = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      value = c - '0' + 52;
    else if (c == '+')
      value = 62;
    else if (c == '/')
      value = 63;
    else if (c == '=')
      break;
    else
      return std::nullopt;
    bits = bits << 6 | uint32_t(value);
    if ((count += 6) >= 8) {
      count -= 8;
      bytes += static_cast<char>((bits >> count) & 0xFF);
    }
  }
  return bytes;
}

}  // namespace

// What assimp's glTF reader does not survive, refused before it sees the file:
//  * glTF 1.0, which assimp also reads, with an importer that leaks what it has read whenever
//    such a file turns out broken. We read glTF 2.0 only: binary version 2, strict JSON (as
//    glTF requires) with an "asset" "version" of 2.x.
//  * a strip, fan or loop primitive of fewer vertices than one primitive needs: assimp
//    computes its face count as count - 2 (or - 1) in unsigned arithmetic and allocates 2^32
//    faces, or writes past a 0-face array.
//  * an accessor reaching past the end of its buffer view: assimp checks the view but not
//    the accessor's own byteOffset, and reads past the end of the buffer.
//  * an indexed fan or loop with an index beyond the vertices: assimp drops that face and
//    later reads the vertex of the face it dropped (a null pointer). Out-of-range indices
//    are refused in triangles too ("malformed mesh"), after assimp has dropped them. Index
//    data this does not read (sparse, broken) is refused for fans and loops.
//  * a skin used by a node without "inverseBindMatrices": assimp dereferences the missing
//    accessor (a null pointer).
//  * a KHR_texture_transform "offset" or "scale" array whose first two elements are not
//    numbers: assimp reads them unchecked, and rapidjson's assertion aborts the program.
void CheckGltfFile(const std::filesystem::path& path) {
  const std::string extension = LowerCaseMeshExtension(path);
  const GltfFile file = ReadGltf(path, extension == ".glb");
  if (file.json.empty() && extension == ".glb") return;
  using Json = nlohmann::json;
  const Json document = Json::parse(file.json, nullptr, false);
  if (document.is_discarded()) FailMeshFile(path, "is not a glTF file: not valid JSON");
  if (!document.is_object()) FailMeshFile(path, "is not a glTF file: the JSON is not an object");
  // The member `key` of `object` if both exist, else nullptr.
  const auto member = [](const Json* object, std::string_view key) -> const Json* {
    if (object == nullptr || !object->is_object()) return nullptr;
    const auto found = object->find(key);
    return found == object->end() ? nullptr : &*found;
  };
  // Element `index` (a JSON value) of the top-level array `key`, or nullptr.
  const auto element = [&](std::string_view key, const Json* index) -> const Json* {
    const Json* array = member(&document, key);
    if (index == nullptr || !index->is_number_unsigned() || array == nullptr ||
        !array->is_array() || index->get<uint64_t>() >= array->size()) {
      return nullptr;
    }
    return &(*array)[index->get<size_t>()];
  };
  // A non-negative integer member, or nullopt.
  const auto unsigned_member = [&](const Json* object,
                                   std::string_view key) -> std::optional<uint64_t> {
    const Json* value = member(object, key);
    if (value == nullptr || !value->is_number_unsigned()) return std::nullopt;
    return value->get<uint64_t>();
  };

  const Json* version = member(member(&document, "asset"), "version");
  if (version == nullptr || !version->is_string()) {
    FailMeshFile(path, "is not a glTF 2.0 file: it has no \"asset\" \"version\"");
  }
  const std::string& number = version->get_ref<const std::string&>();
  if (!number.starts_with("2.")) {
    FailMeshFile(path, fmt::format("glTF version {} is not supported (only glTF 2.0)", number));
  }

  // The largest value of an index accessor, or nullopt where assimp itself refuses the
  // accessor (or reads it in a way this does not follow, such as sparse).
  const auto largest_index = [&](const Json* accessor) -> std::optional<uint64_t> {
    const Json* view = element("bufferViews", member(accessor, "bufferView"));
    const std::optional<uint64_t> count = unsigned_member(accessor, "count");
    const std::optional<uint64_t> type = unsigned_member(accessor, "componentType");
    if (view == nullptr || !count || !type || member(accessor, "sparse") != nullptr) {
      return std::nullopt;
    }
    const uint64_t size = *type == 5121 ? 1 : *type == 5123 ? 2 : *type == 5125 ? 4 : 0;
    if (size == 0) return std::nullopt;
    const Json* buffer = element("buffers", member(view, "buffer"));
    if (buffer == nullptr) return std::nullopt;
    std::optional<std::string> bytes;
    const Json* uri = member(buffer, "uri");
    if (uri == nullptr) {
      bytes = file.bin;
    } else if (uri->is_string()) {
      const std::string& text = uri->get_ref<const std::string&>();
      bytes = text.starts_with("data:") ? DataUriBytes(text)
                                        : std::optional(ReadWholeFile(path.parent_path() / text));
    }
    const uint64_t stride = unsigned_member(view, "byteStride").value_or(size);
    const uint64_t start = unsigned_member(view, "byteOffset").value_or(0) +
                           unsigned_member(accessor, "byteOffset").value_or(0);
    if (!bytes || stride < size || stride > 255 || *count > bytes->size() ||
        start > bytes->size() ||
        (*count > 0 && (*count - 1) * stride + size > bytes->size() - start)) {
      return std::nullopt;
    }
    uint64_t largest = 0;
    for (uint64_t i = 0; i < *count; ++i) {
      uint64_t value = 0;
      for (uint64_t k = size; k-- > 0;) {
        value = value << 8 | static_cast<unsigned char>((*bytes)[start + i * stride + k]);
      }
      largest = std::max(largest, value);
    }
    return largest;
  };

  // A skin that a node uses must name its inverse bind matrices. glTF lets it leave them out
  // (identity matrices), but assimp then reads through a null pointer.
  if (const Json* nodes = member(&document, "nodes"); nodes != nullptr && nodes->is_array()) {
    for (const Json& node : *nodes) {
      const Json* skin_index = member(&node, "skin");
      const Json* skin = element("skins", skin_index);
      if (skin != nullptr && skin->is_object() && member(skin, "inverseBindMatrices") == nullptr) {
        FailMeshFile(path,
                     fmt::format("skin {} has no \"inverseBindMatrices\" (skins without them are "
                                 "not supported)",
                                 skin_index->get<uint64_t>()));
      }
    }
  }

  // Texture transforms, wherever a texture is named (materials and their extensions): a
  // walk with its own stack, since the JSON may nest deeper than the call stack goes.
  std::vector<const Json*> pending = {&document};
  while (!pending.empty()) {
    const Json* value = pending.back();
    pending.pop_back();
    if (value->is_array()) {
      for (const Json& item : *value) pending.push_back(&item);
      continue;
    }
    if (!value->is_object()) continue;
    for (const auto& [key, item] : value->items()) {
      if (key == "KHR_texture_transform" && item.is_object()) {
        for (const char* name : {"offset", "scale"}) {
          const Json* pair = member(&item, name);
          if (pair != nullptr && pair->is_array() &&
              (pair->size() < 2 || !(*pair)[0].is_number() || !(*pair)[1].is_number())) {
            FailMeshFile(path, fmt::format("a KHR_texture_transform \"{}\" must be an array of two "
                                           "numbers",
                                           name));
          }
        }
      }
      pending.push_back(&item);
    }
  }

  // Every accessor within its buffer view (the glTF rule; assimp misses the accessor's own
  // byteOffset and reads past the end of the buffer).
  if (const Json* accessors = member(&document, "accessors");
      accessors != nullptr && accessors->is_array()) {
    for (size_t a = 0; a < accessors->size(); ++a) {
      const Json* accessor = &(*accessors)[a];
      const Json* view = element("bufferViews", member(accessor, "bufferView"));
      const std::optional<uint64_t> count = unsigned_member(accessor, "count");
      const std::optional<uint64_t> component = unsigned_member(accessor, "componentType");
      const Json* type = member(accessor, "type");
      const std::optional<uint64_t> view_length = unsigned_member(view, "byteLength");
      if (view == nullptr || !count || *count == 0 || !component || type == nullptr ||
          !type->is_string() || !view_length) {
        continue;
      }
      const uint64_t component_size = *component == 5120 || *component == 5121   ? 1
                                      : *component == 5122 || *component == 5123 ? 2
                                      : *component == 5125 || *component == 5126 ? 4
                                                                                 : 0;
      const std::string& name = type->get_ref<const std::string&>();
      const uint64_t components = name == "SCALAR"                   ? 1
                                  : name == "VEC2"                   ? 2
                                  : name == "VEC3"                   ? 3
                                  : name == "VEC4" || name == "MAT2" ? 4
                                  : name == "MAT3"                   ? 9
                                  : name == "MAT4"                   ? 16
                                                                     : 0;
      const uint64_t size = component_size * components;
      if (size == 0 || *count > (uint64_t(1) << 32)) continue;
      const uint64_t stride = unsigned_member(view, "byteStride").value_or(size);
      const uint64_t end = unsigned_member(accessor, "byteOffset").value_or(0) +
                           (*count - 1) * std::max(stride, size) + size;
      if (end > *view_length) {
        FailMeshFile(
            path, fmt::format("accessor {} needs {} bytes of its buffer view, which has {}", a, end,
                              *view_length));
      }
    }
  }

  // Whether the accessor's data is in a separate file that is not there (assimp says so).
  const auto external_buffer_missing = [&](const Json* accessor) {
    const Json* view = element("bufferViews", member(accessor, "bufferView"));
    const Json* uri = member(element("buffers", member(view, "buffer")), "uri");
    if (uri == nullptr || !uri->is_string()) return false;
    const std::string& text = uri->get_ref<const std::string&>();
    std::error_code error;
    return !text.starts_with("data:") &&
           !std::filesystem::is_regular_file(path.parent_path() / text, error);
  };

  const Json* meshes = member(&document, "meshes");
  if (meshes == nullptr || !meshes->is_array()) return;
  for (size_t m = 0; m < meshes->size(); ++m) {
    const Json* primitives = member(&(*meshes)[m], "primitives");
    if (primitives == nullptr || !primitives->is_array()) continue;
    for (size_t p = 0; p < primitives->size(); ++p) {
      const Json* primitive = &(*primitives)[p];
      const std::optional<uint64_t> mode = unsigned_member(primitive, "mode");
      // LINE_LOOP, LINE_STRIP, TRIANGLE_STRIP, TRIANGLE_FAN
      const uint64_t needed = mode == 2u || mode == 3u ? 2 : mode == 5u || mode == 6u ? 3 : 0;
      if (needed == 0) continue;
      const Json* positions =
          element("accessors", member(member(primitive, "attributes"), "POSITION"));
      const Json* indices = member(primitive, "indices");
      const Json* index_accessor = element("accessors", indices);
      if (indices != nullptr && index_accessor == nullptr) continue;  // assimp says so
      const std::optional<uint64_t> count =
          unsigned_member(indices != nullptr ? index_accessor : positions, "count");
      const uint64_t vertices = unsigned_member(positions, "count").value_or(0);
      if (indices == nullptr && !count && positions != nullptr) continue;
      if (count.value_or(0) < needed) {
        FailMeshFile(path,
                     fmt::format("primitive {} of mesh {} has {} vertices, too few for its mode "
                                 "{} (at least {})",
                                 p, m, count.value_or(0), *mode, needed));
      }
      if (index_accessor != nullptr && (mode == 2u || mode == 6u) &&
          !external_buffer_missing(index_accessor)) {
        const std::optional<uint64_t> largest = largest_index(index_accessor);
        if (!largest) {
          FailMeshFile(path,
                       fmt::format("primitive {} of mesh {} is an indexed {} whose indices cannot "
                                   "be read (a sparse or broken accessor)",
                                   p, m, mode == 2u ? "line loop" : "triangle fan"));
        }
        if (*largest >= vertices) {
          FailMeshFile(path,
                       fmt::format("primitive {} of mesh {} refers to vertex {}, but it has only "
                                   "{} vertices",
                                   p, m, *largest, vertices));
        }
      }
    }
  }
}

}  // namespace adaptrace
