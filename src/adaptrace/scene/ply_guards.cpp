// The PLY input guard (mesh_guards.h): what assimp's PLY reader does not survive.

#include <adaptrace/scene/mesh_file_error.h>
#include <adaptrace/scene/mesh_guards.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace adaptrace {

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

// A line number for an error's location (lines beyond int's range are not told apart).
int LineOf(uint64_t line_number) {
  return static_cast<int>(std::min<uint64_t>(line_number, std::numeric_limits<int>::max()));
}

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
            FailMeshFile(path,
                         fmt::format("is not a valid PLY file: an element \"{}\" ends before "
                                     "its list",
                                     element.name),
                         LineOf(line_number));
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
          FailMeshFile(path,
                       fmt::format("is not a valid PLY file: a list of element \"{}\" says it "
                                   "has {} values",
                                   element.name, token.substr(0, 40)),
                       LineOf(line_number));
        }
        next += static_cast<size_t>(count);
      }
    }
  }
}
}  // namespace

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
void CheckPlyFile(const std::filesystem::path& path) {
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
        FailMeshFile(path, fmt::format("is not a valid PLY file: element name \"{}\" starts with a "
                                       "digit",
                                       name.substr(0, 40)));
      }
      if (!names.insert(name).second) {
        FailMeshFile(
            path, fmt::format("is not a valid PLY file: element \"{}\" is declared twice", name));
      }
      uint64_t count = 0;
      if (tokens.size() > 2) {
        const auto parsed =
            std::from_chars(tokens[2].data(), tokens[2].data() + tokens[2].size(), count);
        // A count past 2^64 (which assimp wraps, then reads for ever) cannot fit either.
        if (parsed.ec == std::errc::result_out_of_range ||
            (parsed.ec == std::errc() && count > file_size)) {
          FailMeshFile(path,
                       fmt::format("is not a valid PLY file: {} \"{}\" elements cannot fit in "
                                   "its {} bytes",
                                   std::string(tokens[2].substr(0, 40)), name, file_size));
        }
      }
      elements.push_back({name, count, {}});
    }
  }
  FailMeshFile(path, "is not a valid PLY file: its header has no end_header");
}

}  // namespace adaptrace
