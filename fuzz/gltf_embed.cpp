// Seed-corpus helper (not a fuzzer): rewrites a .gltf whose buffers are separate files into
// one that embeds them as base64 data URIs, so that the glTF fuzzer, which sees a single
// file, starts from models whose geometry actually loads.
//   gltf_embed IN.gltf OUT.gltf     exits 1 (writing nothing) if a buffer cannot be read
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

namespace {

std::string Base64(const std::string& bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t n = std::min<size_t>(3, bytes.size() - i);
    unsigned int chunk = 0;
    for (size_t k = 0; k < 3; ++k) {
      chunk = chunk << 8 | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    }
    for (size_t k = 0; k < 4; ++k) {
      out += k <= n ? kDigits[(chunk >> (18 - 6 * k)) & 63] : '=';
    }
  }
  return out;
}

bool ReadFile(const std::filesystem::path& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: gltf_embed IN.gltf OUT.gltf\n");
    return 2;
  }
  const std::filesystem::path in = argv[1];
  std::string text;
  if (!ReadFile(in, text)) return 1;
  nlohmann::json document = nlohmann::json::parse(text, nullptr, false);
  if (document.is_discarded() || !document.is_object()) return 1;
  const auto buffers = document.find("buffers");
  if (buffers != document.end() && buffers->is_array()) {
    for (nlohmann::json& buffer : *buffers) {
      if (!buffer.is_object() || !buffer.contains("uri") || !buffer["uri"].is_string()) continue;
      const std::string uri = buffer["uri"];
      if (uri.starts_with("data:")) continue;
      std::string bytes;
      if (!ReadFile(in.parent_path() / uri, bytes)) return 1;
      buffer["uri"] = "data:application/octet-stream;base64," + Base64(bytes);
    }
  }
  std::ofstream(argv[2], std::ios::binary) << document.dump(1) << '\n';
  return 0;
}
