#include <adaptrace/scene/scene_file_reader.h>
#include <fmt/format.h>

#include <cmath>

namespace adaptrace::scene_file {

namespace {
// sin of the smallest angle between two edges that still spans an area.
constexpr float kMinEdgeSine = 1e-6f;

constexpr std::string_view kDefaultMaterialName = "default";
}  // namespace

std::string Element(std::string_view what, size_t index) {
  return fmt::format("{}[{}]", what, index);
}

// Finite as a float, which is what the renderer stores: 1e39 is fine JSON but not a float.
float ReadFloat(const LocatedValue& value, std::string_view what) {
  const double number = ExpectNumber(value, what);
  const float converted = static_cast<float>(number);
  if (!std::isfinite(converted)) {
    value.Fail(fmt::format("{} must be a finite number, got {}", what, FormatNumber(number)));
  }
  return converted;
}

float ReadPositiveFloat(const LocatedValue& value, std::string_view what) {
  const float number = ReadFloat(value, what);
  if (!(number > 0)) value.Fail(fmt::format("{} must be > 0, got {}", what, FormatNumber(number)));
  return number;
}

float ReadNonNegativeFloat(const LocatedValue& value, std::string_view what) {
  const float number = ReadFloat(value, what);
  if (number < 0) value.Fail(fmt::format("{} must be >= 0, got {}", what, FormatNumber(number)));
  return number;
}

long long ReadInteger(const LocatedValue& value, std::string_view what, long long min,
                      long long max) {
  const double number = ExpectNumber(value, what);
  if (std::floor(number) != number) {
    value.Fail(fmt::format("{} must be a whole number, got {}", what, FormatNumber(number)));
  }
  if (number < double(min)) {
    value.Fail(fmt::format("{} must be >= {}, got {}", what, min, FormatNumber(number)));
  }
  if (number > double(max)) {
    value.Fail(fmt::format("{} must be <= {}, got {}", what, max, FormatNumber(number)));
  }
  return static_cast<long long>(number);
}

// "string", "object", "an array of 2": what a value is, for "got ..." messages.
std::string DescribeShape(const LocatedValue& value) {
  return value.is_array() ? fmt::format("an array of {}", value.elements().size())
                          : std::string(JsonKindName(value.kind()));
}

const std::vector<LocatedValue>& ExpectArrayOfSize(const LocatedValue& value, std::string_view what,
                                                   size_t size, std::string_view element_kind) {
  if (!value.is_array() || value.elements().size() != size) {
    value.Fail(fmt::format("{} must be an array of {} {}, got {}", what, size, element_kind,
                           DescribeShape(value)));
  }
  return value.elements();
}

Vec3 ReadVec3(const LocatedValue& value, std::string_view what) {
  const std::vector<LocatedValue>& xyz = ExpectArrayOfSize(value, what, 3, "numbers");
  return {ReadFloat(xyz[0], Element(what, 0)), ReadFloat(xyz[1], Element(what, 1)),
          ReadFloat(xyz[2], Element(what, 2))};
}

// [r, g, b] or one number for grey; negative light or reflectance makes no sense.
Rgb ReadColour(const LocatedValue& value, std::string_view what) {
  if (value.is_number()) return Rgb(ReadNonNegativeFloat(value, what));
  if (!value.is_array()) {
    value.Fail(fmt::format("{} must be a colour, [r, g, b] or one number, got {}", what,
                           JsonKindName(value.kind())));
  }
  const std::vector<LocatedValue>& rgb = ExpectArrayOfSize(value, what, 3, "numbers");
  return {ReadNonNegativeFloat(rgb[0], Element(what, 0)),
          ReadNonNegativeFloat(rgb[1], Element(what, 1)),
          ReadNonNegativeFloat(rgb[2], Element(what, 2))};
}

bool SpansArea(const Vec3& u, const Vec3& v) {
  return Length(Cross(u, v)) > kMinEdgeSine * Length(u) * Length(v);
}

// The shortest text that reads back as the float, "nan" whatever its sign.
std::string FloatText(float value) {
  return std::isnan(value) ? std::string("nan") : fmt::format("{}", value);
}

std::string DescribeVec3(const Vec3& v) {
  return fmt::format("[{}, {}, {}]", FloatText(v.x), FloatText(v.y), FloatText(v.z));
}

// Fails at `where` unless `point` (a value derived from finite input, e.g. by a transform)
// is finite: "<what> is [inf, 0, 0]<how>, which is not finite".
void CheckFinite(const Vec3& point, const LocatedValue& where, std::string_view what,
                 std::string_view how) {
  if (!IsFinite(point)) {
    where.Fail(fmt::format("{} is {}{}, which is not finite", what, DescribeVec3(point), how));
  }
}

// ---- SceneReader -----------------------------------------------------------------------

int SceneReader::MaterialOf(const CheckedObject& object) {
  const LocatedValue* reference = object.Optional("material");
  if (!reference) return DefaultMaterial();
  const std::string& name = ExpectString(*reference, "\"material\"");
  if (name == kDefaultMaterialName) return DefaultMaterial();
  if (const std::optional<int> index = FindMaterial(name)) return *index;
  if (scene_.materials.empty()) {
    reference->Fail(
        fmt::format("undefined material {}: the scene has no \"materials\"", Quoted(name)));
  }
  std::vector<std::string_view> defined;
  for (const Material& material : scene_.materials) defined.push_back(material.name);
  const std::string_view closest = ClosestMatch(name, defined);
  if (!closest.empty()) {
    reference->Fail(
        fmt::format("undefined material {} (did you mean {}?)", Quoted(name), Quoted(closest)));
  }
  std::string list;
  for (std::string_view known : defined) list += (list.empty() ? "" : ", ") + Quoted(known);
  reference->Fail(fmt::format("undefined material {} (defined: {})", Quoted(name), list));
}

std::optional<int> SceneReader::FindMaterial(std::string_view name) const {
  for (size_t i = 0; i < scene_.materials.size(); ++i) {
    if (scene_.materials[i].name == name) return int(i);
  }
  return std::nullopt;
}

int SceneReader::DefaultMaterial() {
  if (const std::optional<int> index = FindMaterial(kDefaultMaterialName)) return *index;
  Material grey;  // Material's defaults: diffuse 0.5, nothing else
  grey.name = kDefaultMaterialName;
  scene_.materials.push_back(grey);
  return int(scene_.materials.size() - 1);
}

}  // namespace adaptrace::scene_file
