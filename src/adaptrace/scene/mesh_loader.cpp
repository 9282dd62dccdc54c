#include <adaptrace/scene/mesh_loader.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/memory_budget.h>
#include <assimp/BaseImporter.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/Logger.hpp>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <mutex>
#include <new>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace adaptrace {

namespace {

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& message) {
  throw InputError(SourceLocation{path.string()}, message);
}

// assimp repairs some broken files silently: the glTF 2 importer drops faces whose indices are
// out of range and reports that only as a log warning. This logger prints nothing (assimp is
// quiet by default and stays so) and hands the first such warning to the thread importing.
class DroppedDataLogger final : public Assimp::Logger {
 public:
  // Routes this thread's warnings about dropped data into *sink until the returned guard dies.
  class Capture {
   public:
    explicit Capture(std::string* sink) { sink_ = sink; }
    ~Capture() { sink_ = nullptr; }
    Capture(const Capture&) = delete;
    Capture& operator=(const Capture&) = delete;
  };

  static void InstallOnce() {
    static std::once_flag once;
    // Leave a logger someone else set up alone; we then just lose the extra check.
    std::call_once(once, [] {
      if (Assimp::DefaultLogger::isNullLogger()) Assimp::DefaultLogger::set(new DroppedDataLogger);
    });
  }

  bool attachStream(Assimp::LogStream*, unsigned int) override { return false; }
  bool detachStream(Assimp::LogStream*, unsigned int) override { return false; }

 private:
  DroppedDataLogger() : Assimp::Logger(Assimp::Logger::NORMAL) {}
  void OnDebug(const char*) override {}
  void OnVerboseDebug(const char*) override {}
  void OnInfo(const char*) override {}
  void OnError(const char*) override {}  // failures reach us through GetErrorString()
  void OnWarn(const char* message) override {
    if (sink_ == nullptr || !sink_->empty()) return;
    for (const char* sign : {"were dropped", "out-of-range", "out of range"}) {
      if (std::strstr(message, sign) != nullptr) {
        *sink_ = message;
        return;
      }
    }
  }

  static inline thread_local std::string* sink_ = nullptr;
};

std::string LowerCaseExtension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

// Clear messages for the common mistakes before assimp turns them into vaguer ones.
void CheckMeshFile(const std::filesystem::path& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) Fail(path, "mesh file does not exist");
  if (std::filesystem::is_directory(status)) Fail(path, "is a directory, not a mesh file");
  if (!std::filesystem::is_regular_file(status)) Fail(path, "is not a regular file");

  const std::string extension = LowerCaseExtension(path);
  if (extension != ".obj" && extension != ".ply" && extension != ".gltf" && extension != ".glb") {
    Fail(path, fmt::format("unsupported mesh format \"{}\" (expected .obj, .ply, .gltf or .glb)",
                           path.extension().string()));
  }

  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) Fail(path, fmt::format("cannot read mesh file: {}", std::strerror(errno)));
  std::fclose(file);
  if (std::filesystem::file_size(path, error) == 0) {
    Fail(path, "mesh file is empty (contains no triangles)");
  }
}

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
    Fail(path, fmt::format("binary glTF version {} is not supported (only glTF 2.0)", word(4)));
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
void CheckGltf(const std::filesystem::path& path) {
  const std::string extension = LowerCaseExtension(path);
  if (extension != ".gltf" && extension != ".glb") return;
  const GltfFile file = ReadGltf(path, extension == ".glb");
  if (file.json.empty() && extension == ".glb") return;
  using Json = nlohmann::json;
  const Json document = Json::parse(file.json, nullptr, false);
  if (document.is_discarded()) Fail(path, "is not a glTF file: not valid JSON");
  if (!document.is_object()) Fail(path, "is not a glTF file: the JSON is not an object");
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
    Fail(path, "is not a glTF 2.0 file: it has no \"asset\" \"version\"");
  }
  const std::string& number = version->get_ref<const std::string&>();
  if (!number.starts_with("2.")) {
    Fail(path, fmt::format("glTF version {} is not supported (only glTF 2.0)", number));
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
        Fail(path, fmt::format("skin {} has no \"inverseBindMatrices\" (skins without them are "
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
            Fail(path, fmt::format("a KHR_texture_transform \"{}\" must be an array of two "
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
        Fail(path, fmt::format("accessor {} needs {} bytes of its buffer view, which has {}", a,
                               end, *view_length));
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
        Fail(path, fmt::format("primitive {} of mesh {} has {} vertices, too few for its mode "
                               "{} (at least {})",
                               p, m, count.value_or(0), *mode, needed));
      }
      if (index_accessor != nullptr && (mode == 2u || mode == 6u) &&
          !external_buffer_missing(index_accessor)) {
        const std::optional<uint64_t> largest = largest_index(index_accessor);
        if (!largest) {
          Fail(path, fmt::format("primitive {} of mesh {} is an indexed {} whose indices cannot "
                                 "be read (a sparse or broken accessor)",
                                 p, m, mode == 2u ? "line loop" : "triangle fan"));
        }
        if (*largest >= vertices) {
          Fail(path, fmt::format("primitive {} of mesh {} refers to vertex {}, but it has only "
                                 "{} vertices",
                                 p, m, *largest, vertices));
        }
      }
    }
  }
}

// What assimp's PLY reader does not survive, refused before it sees the file:
//  * a header that never ends: it loops forever. The header must have a line that starts
//    (after spaces or tabs) with the token end_header, as the format requires.
//  * more elements than the file has bytes (each takes at least one): it loops that many
//    times (4294967295 faces in a file of 252 bytes took minutes).
//  * an element declared twice (two "element vertex" lines): it sizes the vertex array by one
//    declaration and fills it by the other, writing past its end.
//  * an element name starting with a digit: it reads the count from the name it did not
//    know ("element 4294967295vertex 8" asked for 100 GB).
//  * in an ASCII body, a list count that is negative, beyond its count type or beyond its
//    line, or a line that ends before its list count: it reserves that many values first
//    (a count of -0.00 asked for 32 GiB).
namespace {
struct PlyProperty {
  bool list = false;
  uint64_t max_count = 0;  // of a list: the largest value its count type holds
};
struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

uint64_t PlyCountTypeMax(std::string_view type) {
  if (type == "char" || type == "int8") return 127;
  if (type == "uchar" || type == "uint8") return 255;
  if (type == "short" || type == "int16") return 32767;
  if (type == "ushort" || type == "uint16") return 65535;
  if (type == "int" || type == "int32") return 2147483647;
  return 4294967295;  // uint, uint32, and types assimp reads as such
}

// Walks the ASCII body as assimp reads it: one element instance per line, a number ending
// where a sign follows a digit, a NUL ending the line. A list count that is negative (it
// wraps to 4294967295), beyond its count type, or more than the values left on its line is
// refused.
void CheckPlyAsciiLists(const std::filesystem::path& path, std::istream& body,
                        const std::vector<PlyElement>& elements, uint64_t header_lines) {
  uint64_t line_number = header_lines;
  const auto is_blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  std::string line;
  for (const PlyElement& element : elements) {
    const bool has_list = std::any_of(element.properties.begin(), element.properties.end(),
                                      [](const PlyProperty& p) { return p.list; });
    for (uint64_t i = 0; i < element.count; ++i) {
      if (!std::getline(body, line)) return;  // a short body is assimp's to report
      ++line_number;
      if (!has_list) continue;
      std::vector<std::string_view> tokens;
      const std::string_view text(line.data(), std::min(line.find('\0'), line.size()));
      for (size_t at = 0; at < text.size();) {
        while (at < text.size() && is_blank(text[at])) ++at;
        const size_t start = at;
        while (at < text.size() && !is_blank(text[at]) &&
               !(at > start && (text[at] == '-' || text[at] == '+') &&
                 (std::isdigit(static_cast<unsigned char>(text[at - 1])) || text[at - 1] == '.')))
          ++at;
        if (at > start) tokens.push_back(text.substr(start, at - start));
      }
      size_t next = 0;
      for (size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& property = element.properties[p];
        if (next >= tokens.size()) {
          // A line that ends before a list's count: assimp reads on into the next line and
          // takes some later number for the count.
          if (std::any_of(element.properties.begin() + p, element.properties.end(),
                          [](const PlyProperty& q) { return q.list; }))
            Fail(path, fmt::format("line {}: is not a valid PLY file: an element \"{}\" ends "
                                   "before its list",
                                   line_number, element.name));
          break;
        }
        const std::string_view token = tokens[next++];
        if (!property.list) continue;
        uint64_t count = 0;
        const auto parsed = std::from_chars(token.data(), token.data() + token.size(), count);
        const bool negative = token.front() == '-';
        if (negative || parsed.ec == std::errc::result_out_of_range ||
            (parsed.ec == std::errc() &&
             (count > property.max_count || count > tokens.size() - next))) {
          Fail(path, fmt::format("line {}: is not a valid PLY file: a list of element \"{}\" "
                                 "says it has {} values",
                                 line_number, element.name, token.substr(0, 40)));
        }
        next += static_cast<size_t>(count);
      }
    }
  }
}
}  // namespace

void CheckPlyHeader(const std::filesystem::path& path) {
  if (LowerCaseExtension(path) != ".ply") return;
  std::ifstream in(path, std::ios::binary);
  std::error_code size_error;
  const uintmax_t file_size = std::filesystem::file_size(path, size_error);
  std::vector<PlyElement> elements;
  std::set<std::string> names;
  bool ascii = false;
  const auto is_blank = [](char c) { return c == ' ' || c == '\t'; };
  uint64_t header_lines = 0;
  for (std::string text; std::getline(in, text);) {
    ++header_lines;
    // assimp ends lines at '\r' too.
    for (size_t begin = 0; begin <= text.size();) {
      const size_t end = std::min(text.find('\r', begin), text.size());
      std::string_view line = std::string_view(text).substr(begin, end - begin);
      begin = end + 1;
      // The line's tokens, split at blanks (a NUL ends a token, as for assimp).
      std::vector<std::string_view> tokens;
      for (size_t at = 0; at < line.size();) {
        while (at < line.size() && is_blank(line[at])) ++at;
        const size_t start = at;
        while (at < line.size() && !is_blank(line[at]) && line[at] != '\0') ++at;
        if (at > start) tokens.push_back(line.substr(start, at - start));
        if (at < line.size() && line[at] == '\0') break;
      }
      if (tokens.empty()) continue;
      if (tokens[0] == "end_header") {
        if (ascii) CheckPlyAsciiLists(path, in, elements, header_lines);
        return;
      }
      if (tokens[0] == "format" && tokens.size() > 1) ascii = tokens[1] == "ascii";
      if (tokens[0] == "property" && tokens.size() > 1 && !elements.empty()) {
        PlyProperty property;
        property.list = tokens[1] == "list";
        if (property.list) property.max_count = PlyCountTypeMax(tokens.size() > 2 ? tokens[2] : "");
        elements.back().properties.push_back(property);
      }
      if (tokens[0] != "element") continue;
      const std::string name(tokens.size() > 1 ? tokens[1] : "");
      // assimp does not skip a name it does not know before reading the count, so the
      // leading digits of "4294967295vertex" became the count.
      if (!name.empty() && std::isdigit(static_cast<unsigned char>(name[0]))) {
        Fail(path, fmt::format("is not a valid PLY file: element name \"{}\" starts with a "
                               "digit",
                               name.substr(0, 40)));
      }
      if (!names.insert(name).second) {
        Fail(path, fmt::format("is not a valid PLY file: element \"{}\" is declared twice", name));
      }
      uint64_t count = 0;
      if (tokens.size() > 2) {
        const auto parsed =
            std::from_chars(tokens[2].data(), tokens[2].data() + tokens[2].size(), count);
        if (parsed.ec == std::errc() && count > file_size) {
          Fail(path, fmt::format("is not a valid PLY file: {} \"{}\" elements cannot fit in "
                                 "its {} bytes",
                                 count, name, file_size));
        }
      }
      elements.push_back({name, count, {}});
    }
  }
  Fail(path, "is not a valid PLY file: its header has no end_header");
}

// assimp falls back to every importer it has when the one for the extension declines a
// file, so a broken .glb could reach, say, the OBJ or the MD5 importer. Only the importers of
// the file's own format stay (for glTF only the 2.0 one: 1.0 is refused in CheckGltf).
void KeepOnlyImportersFor(Assimp::Importer& importer, const std::filesystem::path& path) {
  const std::string format = LowerCaseExtension(path).substr(1);
  std::vector<Assimp::BaseImporter*> others;
  for (size_t i = 0; i < importer.GetImporterCount(); ++i) {
    Assimp::BaseImporter* candidate = importer.GetImporter(i);
    std::set<std::string> extensions;
    candidate->GetExtensionList(extensions);
    const bool gltf1 = std::strcmp(candidate->GetInfo()->mName, "glTF Importer") == 0;
    if (extensions.count(format) == 0 || gltf1) others.push_back(candidate);
  }
  for (Assimp::BaseImporter* other : others) {
    importer.UnregisterLoader(other);
    delete other;  // unregistering hands it back
  }
}

// Row-major 3x4 affine map in double, so chaining node and user transforms loses nothing.
struct Affine {
  std::array<std::array<double, 4>, 3> m{};

  static Affine FromAssimp(const aiMatrix4x4& a) {
    Affine result;
    const ai_real* rows[3] = {a[0], a[1], a[2]};
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) result.m[r][c] = rows[r][c];
    }
    return result;
  }

  // The same map as transform.ApplyToPoint, sampled on the basis vectors (it is affine).
  static Affine FromTransform(const Transform& transform) {
    Transform linear_part = transform;
    linear_part.translate = Vec3(0.0f);
    Affine result;
    for (int c = 0; c < 3; ++c) {
      const Vec3 column = linear_part.ApplyToPoint(Vec3(c == 0, c == 1, c == 2));
      for (int r = 0; r < 3; ++r) result.m[r][c] = column[r];
    }
    for (int r = 0; r < 3; ++r) result.m[r][3] = transform.translate[r];
    return result;
  }

  Affine operator*(const Affine& b) const {
    Affine result;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        double sum = c == 3 ? m[r][3] : 0.0;
        for (int k = 0; k < 3; ++k) sum += m[r][k] * b.m[k][c];
        result.m[r][c] = sum;
      }
    }
    return result;
  }

  double Determinant() const {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  }

  // Cofactor matrix = det * inverse transpose: the normal transform without dividing by det,
  // so it survives a flattening (singular) scale. Its sign is fixed by the caller.
  Affine NormalMatrix() const {
    Affine result;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        const int r1 = (r + 1) % 3, r2 = (r + 2) % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
        result.m[r][c] = m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1];
      }
    }
    return result;
  }

  std::array<double, 3> Linear(const aiVector3D& v) const {
    std::array<double, 3> out;
    for (int r = 0; r < 3; ++r) out[r] = m[r][0] * v.x + m[r][1] * v.y + m[r][2] * v.z;
    return out;
  }
};

std::string MeshLabel(const aiMesh& mesh) {
  return mesh.mName.length > 0 ? fmt::format("mesh \"{}\"", mesh.mName.C_Str()) : "a mesh";
}

// assimp's Triangulate asserts (aborting the program, in Debian's build) that a mesh whose
// primitive types include polygons has some, which importers do not ensure for broken files
// (a PLY face with no corners is typed a polygon) and validation does not check. Faces with no
// corners are refused and the types are recomputed from the faces.
void CheckFacesAndRepairPrimitiveTypes(const std::filesystem::path& path, const aiScene& scene) {
  for (unsigned int i = 0; i < scene.mNumMeshes; ++i) {
    aiMesh* mesh = scene.mMeshes[i];  // owned by the importer, not const
    if (mesh == nullptr) continue;
    unsigned int types = 0;
    for (unsigned int f = 0; f < mesh->mNumFaces; ++f) {
      const unsigned int corners = mesh->mFaces[f].mNumIndices;
      if (corners == 0) {
        Fail(path, fmt::format("face {} of {} has no vertices", f, MeshLabel(*mesh)));
      }
      types |= corners == 1   ? aiPrimitiveType_POINT
               : corners == 2 ? aiPrimitiveType_LINE
               : corners == 3 ? aiPrimitiveType_TRIANGLE
                              : aiPrimitiveType_POLYGON;
    }
    mesh->mPrimitiveTypes = types;
  }
}

// One mesh of the file reduced to the vertices its triangles use, exact duplicates merged.
// assimp's JoinIdenticalVertices does the same with epsilon searches and took 75% of the load
// time of a 2M-triangle file; OBJ files reach us with a vertex per triangle corner.
struct IndexedMesh {
  std::vector<uint32_t> sources;                   // assimp vertex index per unique vertex
  std::vector<std::array<uint32_t, 3>> triangles;  // indices into `sources`
};

// The bits a vertex is compared on; -0 and +0 count as the same.
struct VertexKey {
  std::array<uint32_t, 6> bits{};
  VertexKey(const aiMesh& mesh, uint32_t v, bool with_normals) {
    const aiVector3D& p = mesh.mVertices[v];
    const aiVector3D n = with_normals ? mesh.mNormals[v] : aiVector3D(0, 0, 0);
    const float values[6] = {p.x + 0.0f, p.y + 0.0f, p.z + 0.0f,
                             n.x + 0.0f, n.y + 0.0f, n.z + 0.0f};
    std::memcpy(bits.data(), values, sizeof(values));
  }
  bool operator==(const VertexKey&) const = default;
  uint64_t Hash() const {
    uint64_t h = 0x9E3779B97F4A7C15ull;
    for (uint32_t b : bits) h = (h ^ b) * 0xFF51AFD7ED558CCDull;
    return h ^ (h >> 32);
  }
};

IndexedMesh IndexTriangles(const std::filesystem::path& path, const aiMesh& mesh) {
  const bool with_normals = mesh.HasNormals();
  constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
  IndexedMesh result;
  result.triangles.reserve(mesh.mNumFaces);
  std::vector<uint32_t> unique_of(mesh.mNumVertices, kNone);  // assimp vertex -> unique vertex
  // Open addressing over unique vertex numbers; at most half full.
  size_t capacity = 16;
  while (capacity < 2 * static_cast<size_t>(mesh.mNumVertices)) capacity *= 2;
  std::vector<uint32_t> table(capacity, kNone);

  const auto unique_vertex = [&](uint32_t v) {
    if (unique_of[v] != kNone) return unique_of[v];
    const VertexKey key(mesh, v, with_normals);
    for (size_t slot = key.Hash() & (capacity - 1);; slot = (slot + 1) & (capacity - 1)) {
      const uint32_t candidate = table[slot];
      if (candidate == kNone) {
        table[slot] = unique_of[v] = static_cast<uint32_t>(result.sources.size());
        result.sources.push_back(v);
        return unique_of[v];
      }
      if (VertexKey(mesh, result.sources[candidate], with_normals) == key) {
        return unique_of[v] = candidate;
      }
    }
  };

  for (unsigned int f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices != 3) continue;  // points and lines
    for (unsigned int k = 0; k < 3; ++k) {
      if (face.mIndices[k] >= mesh.mNumVertices) {
        Fail(path, fmt::format("face {} of {} refers to vertex {}, but it has only {} vertices", f,
                               MeshLabel(mesh), face.mIndices[k], mesh.mNumVertices));
      }
    }
    result.triangles.push_back({unique_vertex(face.mIndices[0]), unique_vertex(face.mIndices[1]),
                                unique_vertex(face.mIndices[2])});
  }
  return result;
}

struct MeshInstance {
  unsigned int mesh;  // index into aiScene::mMeshes
  Affine to_scene;    // node hierarchy, then the user transform
};

// Depth-first over the node tree (iteratively: files can nest deeply), in file order.
std::vector<MeshInstance> CollectMeshInstances(const aiScene& scene, const Affine& user) {
  std::vector<MeshInstance> instances;
  if (scene.mRootNode == nullptr) return instances;
  std::vector<std::pair<const aiNode*, aiMatrix4x4>> pending{
      {scene.mRootNode, scene.mRootNode->mTransformation}};
  while (!pending.empty()) {
    const auto [node, to_file] = pending.back();
    pending.pop_back();
    for (unsigned int i = 0; i < node->mNumMeshes; ++i) {
      const unsigned int index = node->mMeshes[i];
      if (index < scene.mNumMeshes && scene.mMeshes[index] != nullptr) {
        instances.push_back({index, user * Affine::FromAssimp(to_file)});
      }
    }
    for (unsigned int i = node->mNumChildren; i-- > 0;) {
      const aiNode* child = node->mChildren[i];
      if (child != nullptr) pending.emplace_back(child, to_file * child->mTransformation);
    }
  }
  return instances;
}

// Appends one placed mesh. Positions and triangles always; normals when `with_normals`.
void AppendInstance(const std::filesystem::path& path, const aiMesh& mesh,
                    const IndexedMesh& indexed, const Affine& to_scene, bool with_normals,
                    TriangleMesh& out) {
  // A mirroring transform reverses the winding; swapping two corners keeps the winding-derived
  // (geometric) normal on the same side as the shading normals.
  const bool mirrors = to_scene.Determinant() < 0;
  Affine normal_matrix = to_scene.NormalMatrix();
  if (mirrors) {
    for (auto& row : normal_matrix.m) {
      for (double& value : row) value = -value;
    }
  }

  const size_t base = out.positions.size();
  for (uint32_t v : indexed.sources) {
    const aiVector3D& p = mesh.mVertices[v];
    const std::array<double, 3> q = to_scene.Linear(p);
    const Vec3 position(static_cast<float>(q[0] + to_scene.m[0][3]),
                        static_cast<float>(q[1] + to_scene.m[1][3]),
                        static_cast<float>(q[2] + to_scene.m[2][3]));
    if (!IsFinite(position)) {
      const bool file_value_finite = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
      Fail(path, fmt::format("vertex {} of {} has a non-finite coordinate ({}, {}, {}){}", v,
                             MeshLabel(mesh), p.x, p.y, p.z,
                             file_value_finite ? " after the transform" : ""));
    }
    out.positions.push_back(position);
  }

  std::vector<uint32_t> bad_normals;  // zero, non-finite or collapsed by the transform
  if (with_normals) {
    for (uint32_t v : indexed.sources) {
      const std::array<double, 3> n = normal_matrix.Linear(mesh.mNormals[v]);
      const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      if (length > 0 && std::isfinite(length)) {
        out.normals.emplace_back(static_cast<float>(n[0] / length),
                                 static_cast<float>(n[1] / length),
                                 static_cast<float>(n[2] / length));
      } else {
        bad_normals.push_back(static_cast<uint32_t>(out.normals.size()));
        out.normals.emplace_back(0.0f, 0.0f, 0.0f);
      }
    }
  }

  const size_t first_triangle = out.triangles.size();
  for (const auto& [a, b, c] : indexed.triangles) {
    const auto pa = static_cast<uint32_t>(base + a);
    const auto pb = static_cast<uint32_t>(base + b);
    const auto pc = static_cast<uint32_t>(base + c);
    out.triangles.push_back(mirrors ? std::array<uint32_t, 3>{pa, pc, pb}
                                    : std::array<uint32_t, 3>{pa, pb, pc});
  }

  // Broken normals fall back to the area-weighted normal of the triangles around the vertex.
  if (!bad_normals.empty()) {
    std::vector<bool> is_bad(indexed.sources.size(), false);
    for (uint32_t v : bad_normals) is_bad[v - base] = true;
    for (size_t t = first_triangle; t < out.triangles.size(); ++t) {
      const auto& [a, b, c] = out.triangles[t];
      const Vec3 area_normal =
          Cross(out.positions[b] - out.positions[a], out.positions[c] - out.positions[a]);
      for (uint32_t corner : {a, b, c}) {
        if (is_bad[corner - base]) out.normals[corner] += area_normal;
      }
    }
    for (uint32_t v : bad_normals) {
      // In double: the sum of huge triangles' area normals can be so long that 1 / length
      // is a subnormal float, and a float division came out 0.7% short of unit length.
      const Vec3& sum = out.normals[v];
      const double x = sum.x, y = sum.y, z = sum.z;
      const double length = std::sqrt(x * x + y * y + z * z);
      // Only zero-area triangles touch this vertex, so any unit vector will do.
      out.normals[v] = length > 0 && std::isfinite(length)
                           ? Vec3(static_cast<float>(x / length), static_cast<float>(y / length),
                                  static_cast<float>(z / length))
                           : Vec3(0.0f, 0.0f, 1.0f);
    }
  }
}

}  // namespace

TriangleMesh LoadMeshFile(const std::filesystem::path& path, const Transform& transform,
                          int material) {
  CheckMeshFile(path);
  DroppedDataLogger::InstallOnce();

  std::string dropped_data_warning;
  Assimp::Importer importer;
  KeepOnlyImportersFor(importer, path);
  // Everything but positions and normals only costs memory.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS,
                              aiComponent_TANGENTS_AND_BITANGENTS | aiComponent_COLORS |
                                  aiComponent_TEXCOORDS | aiComponent_BONEWEIGHTS |
                                  aiComponent_ANIMATIONS | aiComponent_TEXTURES |
                                  aiComponent_LIGHTS | aiComponent_CAMERAS | aiComponent_MATERIALS);

  TriangleMesh result;
  result.source = path.string();
  result.material = material;
  try {
    CheckGltf(path);
    CheckPlyHeader(path);
    const DroppedDataLogger::Capture capture(&dropped_data_warning);
    // Validation runs first, before any other step touches the data. Points and lines survive
    // Triangulate and are skipped below; vertices only they use are never copied.
    // The other steps run once the faces are checked (CheckFacesAndRepairPrimitiveTypes).
    const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
    if (scene != nullptr) {
      CheckFacesAndRepairPrimitiveTypes(path, *scene);
      scene = importer.ApplyPostProcessing(aiProcess_RemoveComponent | aiProcess_Triangulate);
    }
    if (scene == nullptr) {
      const std::string reason = importer.GetErrorString();
      // How validation words a file without faces (e.g. only "v" lines) or without meshes.
      if (reason.find("contains no faces") != std::string::npos ||
          reason.find("mNumMeshes is 0") != std::string::npos) {
        Fail(path, fmt::format("contains no triangles ({})", reason));
      }
      Fail(path, fmt::format("cannot load mesh: {}", reason));
    }
    if (!dropped_data_warning.empty()) {
      Fail(path, fmt::format("malformed mesh: {}", dropped_data_warning));
    }

    const std::vector<MeshInstance> instances =
        CollectMeshInstances(*scene, Affine::FromTransform(transform));
    // Each mesh is indexed once, however many nodes place it.
    std::vector<IndexedMesh> indexed(scene->mNumMeshes);
    std::vector<bool> is_indexed(scene->mNumMeshes, false);
    size_t vertex_count = 0, triangle_count = 0;
    // Normals are all or nothing; a mesh without them is shaded flat by the renderer.
    bool with_normals = true;
    for (const MeshInstance& instance : instances) {
      const aiMesh& mesh = *scene->mMeshes[instance.mesh];
      if (!is_indexed[instance.mesh]) {
        indexed[instance.mesh] = IndexTriangles(path, mesh);
        is_indexed[instance.mesh] = true;
      }
      vertex_count += indexed[instance.mesh].sources.size();
      triangle_count += indexed[instance.mesh].triangles.size();
      if (!indexed[instance.mesh].triangles.empty()) {
        with_normals = with_normals && mesh.HasNormals();
      }
    }
    if (triangle_count == 0) {
      bool any_faces = false;
      for (unsigned int i = 0; i < scene->mNumMeshes; ++i) {
        any_faces = any_faces || scene->mMeshes[i]->mNumFaces > 0;
      }
      Fail(path,
           any_faces ? "contains no triangles (only points or lines)" : "contains no triangles");
    }
    if (vertex_count > std::numeric_limits<uint32_t>::max()) {
      Fail(path,
           fmt::format("has {} vertices, more than 32-bit indices can address", vertex_count));
    }
    // Our copy, Embree's and the BVH are still to come: refuse now if they cannot fit.
    MemoryEstimate estimate;
    estimate.Add(fmt::format("{} triangles and their BVH", triangle_count),
                 MeshBytes(vertex_count, triangle_count));
    CheckMemory(estimate, path.string());
    result.positions.reserve(vertex_count);
    if (with_normals) result.normals.reserve(vertex_count);
    result.triangles.reserve(triangle_count);
    for (const MeshInstance& instance : instances) {
      AppendInstance(path, *scene->mMeshes[instance.mesh], indexed[instance.mesh],
                     instance.to_scene, with_normals, result);
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    Fail(path, "mesh is too large to load (out of memory)");
  } catch (const std::exception& e) {
    Fail(path, fmt::format("cannot load mesh: {}", e.what()));
  }
  return result;
}

}  // namespace adaptrace
