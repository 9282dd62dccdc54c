#include <adaptrace/scene/mesh_loader.h>
#include <adaptrace/scene/render_settings.h>
#include <adaptrace/scene/scene_file.h>
#include <adaptrace/scene/smooth_normals.h>
#include <adaptrace/util/located_json.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>

namespace adaptrace {

namespace {

// Limits that keep a typo from asking for a terabyte framebuffer.
constexpr int kMaxImageSide = 32768;
constexpr long long kMaxImagePixels = 268435456;  // 2^28, 16384 x 16384
// Beyond this the recursion only burns time (and stack) with nothing left to reflect.
constexpr int kMaxDepthLimit = 1000;
// sin of the smallest angle between two edges that still spans an area.
constexpr float kMinEdgeSine = 1e-6f;

constexpr std::string_view kDefaultMaterialName = "default";

std::string Element(std::string_view what, size_t index) {
  return fmt::format("{}[{}]", what, index);
}

// ---- Scalars, vectors and colours ------------------------------------------------------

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

// Reads the member `key` into `target` if present; `read` gets the value and its name.
template <typename T, typename Reader>
void ReadOptional(const CheckedObject& object, std::string_view key, T& target, Reader read) {
  if (const LocatedValue* value = object.Optional(key)) target = read(*value, Quoted(key));
}

bool SpansArea(const Vec3& u, const Vec3& v) {
  return Length(Cross(u, v)) > kMinEdgeSine * Length(u) * Length(v);
}

// ---- The scene being read --------------------------------------------------------------

class SceneReader {
 public:
  SceneReader(std::string name, std::filesystem::path base_dir) : base_dir_(std::move(base_dir)) {
    scene_.name = std::move(name);
  }

  SceneDescription& scene() { return scene_; }
  const std::filesystem::path& base_dir() const { return base_dir_; }

  // The object's "material", or the default one: the material named "default" if the
  // file defines it, else a grey diffuse material added on first use. Naming "default"
  // explicitly means the same, whether or not an earlier object has added it.
  int MaterialOf(const CheckedObject& object) {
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

 private:
  std::optional<int> FindMaterial(std::string_view name) const {
    for (size_t i = 0; i < scene_.materials.size(); ++i) {
      if (scene_.materials[i].name == name) return int(i);
    }
    return std::nullopt;
  }
  int DefaultMaterial() {
    if (const std::optional<int> index = FindMaterial(kDefaultMaterialName)) return *index;
    Material grey;  // Material's defaults: diffuse 0.5, nothing else
    grey.name = kDefaultMaterialName;
    scene_.materials.push_back(grey);
    return int(scene_.materials.size() - 1);
  }

  SceneDescription scene_;
  std::filesystem::path base_dir_;
};

// ---- Sections --------------------------------------------------------------------------

void ReadCamera(const LocatedValue& value, SceneReader& reader) {
  ExpectObject(value, "\"camera\"");
  const CheckedObject object(
      value, "camera", {"eye", "target", "up", "fov", "aperture", "focus_distance", "shutter"});
  CameraDescription& camera = reader.scene().camera;
  ReadOptional(object, "eye", camera.eye, ReadVec3);
  ReadOptional(object, "target", camera.target, ReadVec3);
  ReadOptional(object, "up", camera.up, ReadVec3);
  if (const LocatedValue* fov = object.Optional("fov")) {
    camera.vertical_fov_degrees = ReadFloat(*fov, "\"fov\"");
    if (!(camera.vertical_fov_degrees > 0 && camera.vertical_fov_degrees < 180)) {
      fov->Fail(fmt::format("\"fov\" must be between 0 and 180 degrees (exclusive), got {}",
                            FormatNumber(camera.vertical_fov_degrees)));
    }
  }
  ReadOptional(object, "aperture", camera.aperture_radius, ReadNonNegativeFloat);
  ReadOptional(object, "focus_distance", camera.focus_distance, ReadNonNegativeFloat);
  if (const LocatedValue* shutter = object.Optional("shutter")) {
    const std::vector<LocatedValue>& times =
        ExpectArrayOfSize(*shutter, "\"shutter\"", 2, "numbers [open, close]");
    camera.shutter_open = ReadFloat(times[0], "\"shutter\"[0]");
    camera.shutter_close = ReadFloat(times[1], "\"shutter\"[1]");
    if (camera.shutter_close < camera.shutter_open) {
      shutter->Fail(
          fmt::format("\"shutter\" must be [open, close] with open <= close, got [{}, {}]",
                      FormatNumber(camera.shutter_open), FormatNumber(camera.shutter_close)));
    }
  }

  // The orientation needs all three vectors; blame the last one given.
  const auto blame = [&](std::initializer_list<std::string_view> keys) -> const LocatedValue& {
    const LocatedValue* culprit = &value;
    for (std::string_view key : keys) {
      if (const LocatedValue* given = object.Optional(key)) culprit = given;
    }
    return *culprit;
  };
  const Vec3 view = camera.target - camera.eye;
  if (!(Length(view) > 0)) {
    blame({"eye", "target"})
        .Fail("camera \"eye\" and \"target\" are the same point, so there is no view direction");
  }
  if (!(Length(camera.up) > 0)) blame({"up"}).Fail("camera \"up\" must not be zero-length");
  if (!SpansArea(view, camera.up)) {
    blame({"eye", "target", "up"})
        .Fail(
            "camera \"up\" is parallel to the view direction (target - eye), so the image "
            "orientation is undefined");
  }
}

void ReadImage(const LocatedValue& value, SceneReader& reader) {
  ExpectObject(value, "\"image\"");
  const CheckedObject object(value, "image", {"width", "height"});
  ImageSettings& image = reader.scene().image;
  const auto read_side = [](const LocatedValue& side, const std::string& what) {
    return int(ReadInteger(side, what, 1, kMaxImageSide));
  };
  ReadOptional(object, "width", image.width, read_side);
  ReadOptional(object, "height", image.height, read_side);
  if (static_cast<long long>(image.width) * image.height > kMaxImagePixels) {
    value.Fail(fmt::format("image of {} x {} pixels is too large (at most {} pixels)", image.width,
                           image.height, kMaxImagePixels));
  }
}

void ReadBackground(const LocatedValue& value, SceneReader& reader) {
  reader.scene().background = ReadColour(value, "\"background\"");
}

void ReadAmbient(const LocatedValue& value, SceneReader& reader) {
  reader.scene().ambient = ReadColour(value, "\"ambient\"");
}

void ReadMaxDepth(const LocatedValue& value, SceneReader& reader) {
  reader.scene().max_depth = int(ReadInteger(value, "\"max_depth\"", 0, kMaxDepthLimit));
}

void ReadMaterials(const LocatedValue& value, SceneReader& reader) {
  ExpectObject(value, "\"materials\"");
  for (const LocatedMember& member : value.members()) {
    if (member.key.empty()) member.FailAtKey("material name must not be empty");
    const std::string context = "material " + Quoted(member.key);
    ExpectObject(member.value, context);
    const CheckedObject object(member.value, context,
                               {"diffuse", "specular", "shininess", "reflective", "emission",
                                "roughness", "transmissive", "ior"});
    Material material;
    material.name = member.key;
    ReadOptional(object, "diffuse", material.diffuse, ReadColour);
    ReadOptional(object, "specular", material.specular, ReadColour);
    ReadOptional(object, "shininess", material.shininess, ReadNonNegativeFloat);
    ReadOptional(object, "reflective", material.reflective, ReadColour);
    ReadOptional(object, "emission", material.emission, ReadColour);
    if (const LocatedValue* roughness = object.Optional("roughness")) {
      material.roughness = ReadFloat(*roughness, "\"roughness\"");
      if (!(material.roughness >= 0 && material.roughness <= 1)) {
        roughness->Fail(fmt::format("\"roughness\" must be between 0 and 1, got {}",
                                    FormatNumber(material.roughness)));
      }
    }
    ReadOptional(object, "transmissive", material.transmissive, ReadColour);
    ReadOptional(object, "ior", material.ior, ReadPositiveFloat);
    reader.scene().materials.push_back(std::move(material));
  }
}

// Reads one part of the file (a top-level value, a light, an object) into the scene.
using SectionReader = void (*)(const LocatedValue& value, SceneReader& reader);

// Entries of "lights" and "objects" are objects told apart by their "type".
struct TypedEntry {
  std::string_view type;
  SectionReader read;
};

void ReadTypedArray(const LocatedValue& value, std::string_view array_key,
                    std::string_view entry_noun, const std::vector<TypedEntry>& types,
                    SceneReader& reader) {
  std::vector<std::string_view> type_names;
  for (const TypedEntry& entry : types) type_names.push_back(entry.type);
  const std::vector<LocatedValue>& entries = ExpectArray(value, Quoted(array_key));
  for (size_t i = 0; i < entries.size(); ++i) {
    const LocatedValue& entry = entries[i];
    ExpectObject(entry, Element(Quoted(array_key), i));
    const LocatedValue* type = entry.Find("type");
    if (!type) {
      std::string list;
      for (std::string_view name : type_names) list += (list.empty() ? "" : ", ") + Quoted(name);
      entry.Fail(fmt::format("{} is missing required key \"type\" (one of {})", entry_noun, list));
    }
    const std::string& type_name = ExpectString(*type, "\"type\"");
    const auto known = std::find_if(types.begin(), types.end(),
                                    [&](const TypedEntry& t) { return t.type == type_name; });
    if (known == types.end()) {
      type->Fail(fmt::format("unknown {} type {}{}", entry_noun, Quoted(type_name),
                             SuggestionSuffix(type_name, type_names)));
    }
    known->read(entry, reader);
  }
}

void ReadPointLight(const LocatedValue& value, SceneReader& reader) {
  const CheckedObject object(value, "point light", {"type", "position", "intensity"});
  PointLight light;
  light.position = ReadVec3(object.Required("position"), "\"position\"");
  ReadOptional(object, "intensity", light.intensity, ReadColour);
  reader.scene().point_lights.push_back(light);
}

struct Parallelogram {
  Vec3 corner, edge_u, edge_v;
};

Parallelogram ReadParallelogram(const CheckedObject& object) {
  Parallelogram shape{ReadVec3(object.Required("corner"), "\"corner\""),
                      ReadVec3(object.Required("edge_u"), "\"edge_u\""),
                      ReadVec3(object.Required("edge_v"), "\"edge_v\"")};
  if (!SpansArea(shape.edge_u, shape.edge_v)) {
    object.Fail(object.context() +
                " is degenerate: \"edge_u\" and \"edge_v\" must be non-zero and not parallel");
  }
  return shape;
}

void ReadQuadLight(const LocatedValue& value, SceneReader& reader) {
  const CheckedObject object(value, "quad light",
                             {"type", "corner", "edge_u", "edge_v", "radiance"});
  const Parallelogram shape = ReadParallelogram(object);
  QuadLight light{shape.corner, shape.edge_u, shape.edge_v};
  ReadOptional(object, "radiance", light.radiance, ReadColour);
  reader.scene().quad_lights.push_back(light);
}

void ReadLights(const LocatedValue& value, SceneReader& reader) {
  ReadTypedArray(value, "lights", "light", {{"point", ReadPointLight}, {"quad", ReadQuadLight}},
                 reader);
}

Vec3 ReadVelocity(const CheckedObject& object) {
  Vec3 velocity(0.0f);
  ReadOptional(object, "velocity", velocity, ReadVec3);
  return velocity;
}

void ReadSphere(const LocatedValue& value, SceneReader& reader) {
  const CheckedObject object(value, "sphere", {"type", "center", "radius", "material", "velocity"});
  Sphere sphere;
  sphere.center = ReadVec3(object.Required("center"), "\"center\"");
  sphere.radius = ReadPositiveFloat(object.Required("radius"), "\"radius\"");
  sphere.material = reader.MaterialOf(object);
  sphere.velocity = ReadVelocity(object);
  reader.scene().spheres.push_back(sphere);
}

void ReadQuad(const LocatedValue& value, SceneReader& reader) {
  const CheckedObject object(value, "quad",
                             {"type", "corner", "edge_u", "edge_v", "material", "velocity"});
  const Parallelogram shape = ReadParallelogram(object);
  Quad quad{shape.corner, shape.edge_u, shape.edge_v};
  quad.material = reader.MaterialOf(object);
  quad.velocity = ReadVelocity(object);
  reader.scene().quads.push_back(quad);
}

void ReadTriangle(const LocatedValue& value, SceneReader& reader) {
  const CheckedObject object(value, "triangle", {"type", "vertices", "material", "velocity"});
  const LocatedValue& vertices_value = object.Required("vertices");
  const std::vector<LocatedValue>& vertices =
      ExpectArrayOfSize(vertices_value, "\"vertices\"", 3, "points");
  TriangleMesh mesh;
  mesh.source = "triangle at " + FormatLocation(value.location());
  for (size_t i = 0; i < 3; ++i) {
    mesh.positions.push_back(ReadVec3(vertices[i], Element("\"vertices\"", i)));
  }
  // A lone triangle with no area is a mistake; inside meshes such slivers are common.
  if (!SpansArea(mesh.positions[1] - mesh.positions[0], mesh.positions[2] - mesh.positions[0])) {
    vertices_value.Fail("triangle is degenerate (zero area): its \"vertices\" are collinear");
  }
  mesh.triangles.push_back({0, 1, 2});
  mesh.material = reader.MaterialOf(object);
  mesh.velocity = ReadVelocity(object);
  reader.scene().meshes.push_back(std::move(mesh));
}

Transform ReadTransform(const LocatedValue& value, std::string_view what) {
  ExpectObject(value, what);
  const CheckedObject object(value, "transform", {"translate", "rotate", "scale"});
  Transform transform;
  ReadOptional(object, "translate", transform.translate, ReadVec3);
  ReadOptional(object, "rotate", transform.rotate_degrees, ReadVec3);
  if (const LocatedValue* scale = object.Optional("scale")) {
    // A zero factor flattens the mesh and makes its normals undefined.
    if (scale->is_number()) {
      transform.scale = Vec3(ReadFloat(*scale, "\"scale\""));
      if (transform.scale.x == 0) scale->Fail("\"scale\" must not be 0");
    } else if (!scale->is_array() || scale->elements().size() != 3) {
      scale->Fail("\"scale\" must be one number or an array of 3 numbers, got " +
                  DescribeShape(*scale));
    } else {
      transform.scale = ReadVec3(*scale, "\"scale\"");
      for (size_t i = 0; i < 3; ++i) {
        if (transform.scale[int(i)] == 0)
          scale->elements()[i].Fail(Element("\"scale\"", i) + " must not be 0");
      }
    }
  }
  return transform;
}

// Normals go through the inverse transpose: divide by the scale, then rotate. Unit input
// with no transform comes out bit-identical, so written files read back equal.
Vec3 TransformNormal(const Transform& transform, const Vec3& normal) {
  Transform rotation;
  rotation.rotate_degrees = transform.rotate_degrees;
  const Vec3 scaled = {normal.x / transform.scale.x, normal.y / transform.scale.y,
                       normal.z / transform.scale.z};
  const Vec3 turned = rotation.ApplyToPoint(scaled);
  return std::abs(Dot(turned, turned) - 1) > 1e-6f ? Normalize(turned) : turned;
}

void ReadMeshFile(const CheckedObject& object, const LocatedValue& file, SceneReader& reader,
                  TriangleMesh& mesh) {
  for (std::string_view inline_key : {"positions", "triangles", "normals"}) {
    if (const LocatedMember* conflict = object.value().FindMember(inline_key)) {
      conflict->FailAtKey(
          fmt::format("mesh {} cannot be combined with \"file\"", Quoted(inline_key)));
    }
  }
  const std::string& relative = ExpectString(file, "\"file\"");
  if (relative.empty()) file.Fail("\"file\" must not be empty");
  Transform transform;
  if (const LocatedValue* value = object.Optional("transform")) {
    transform = ReadTransform(*value, "\"transform\"");
  }
  const int material = reader.MaterialOf(object);
  try {
    mesh = LoadMeshFile(reader.base_dir() / relative, transform, material);
  } catch (const MeshFileError& error) {
    // Located where the scene names the mesh file, which is said once.
    file.Fail(fmt::format("cannot load mesh {}: {}", Quoted(relative), error.problem()));
  }
}

void ReadInlineMesh(const CheckedObject& object, SceneReader& reader, TriangleMesh& mesh) {
  if (!object.Optional("positions") && !object.Optional("triangles")) {
    object.Fail("mesh needs either \"file\" or inline \"positions\" and \"triangles\"");
  }
  mesh.source = "mesh at " + FormatLocation(object.value().location());
  Transform transform;
  if (const LocatedValue* value = object.Optional("transform")) {
    transform = ReadTransform(*value, "\"transform\"");
  }

  const LocatedValue& positions_value = object.Required("positions");
  const std::vector<LocatedValue>& positions = ExpectArray(positions_value, "\"positions\"");
  if (positions.empty()) positions_value.Fail("mesh \"positions\" must not be empty");
  for (size_t i = 0; i < positions.size(); ++i) {
    mesh.positions.push_back(
        transform.ApplyToPoint(ReadVec3(positions[i], Element("\"positions\"", i))));
  }

  const LocatedValue& triangles_value = object.Required("triangles");
  const std::vector<LocatedValue>& triangles = ExpectArray(triangles_value, "\"triangles\"");
  if (triangles.empty()) triangles_value.Fail("mesh \"triangles\" must not be empty");
  const long long last_index = static_cast<long long>(positions.size()) - 1;
  for (size_t t = 0; t < triangles.size(); ++t) {
    const std::string what = Element("\"triangles\"", t);
    const std::vector<LocatedValue>& corners =
        ExpectArrayOfSize(triangles[t], what, 3, "position indices");
    std::array<uint32_t, 3> triangle;
    for (size_t c = 0; c < 3; ++c) {
      const std::string index_what = Element(what, c);
      const double index = ExpectNumber(corners[c], index_what);
      if (index > double(last_index) && std::floor(index) == index) {
        corners[c].Fail(fmt::format("{} is {}, out of range: the mesh has {} positions (0 to {})",
                                    index_what, FormatNumber(index), positions.size(), last_index));
      }
      triangle[c] = uint32_t(ReadInteger(corners[c], index_what, 0, last_index));
    }
    mesh.triangles.push_back(triangle);
  }

  if (const LocatedValue* normals_value = object.Optional("normals")) {
    const std::vector<LocatedValue>& normals = ExpectArray(*normals_value, "\"normals\"");
    if (normals.size() != positions.size()) {
      normals_value->Fail(fmt::format("\"normals\" must have one normal per position ({}), got {}",
                                      positions.size(), normals.size()));
    }
    for (size_t i = 0; i < normals.size(); ++i) {
      const std::string what = Element("\"normals\"", i);
      const Vec3 normal = ReadVec3(normals[i], what);
      if (!(Length(normal) > 0)) normals[i].Fail(what + " must not be zero-length");
      mesh.normals.push_back(TransformNormal(transform, normal));
    }
  }
  mesh.material = reader.MaterialOf(object);
}

// "smooth" (normals computed from the triangles, smooth_normals.h) and its "crease_angle":
// the crease angle when the mesh is to be smoothed.
std::optional<float> ReadSmoothNormalKeys(const CheckedObject& object) {
  const LocatedValue* smooth = object.Optional("smooth");
  const bool on = smooth && ExpectBoolean(*smooth, "\"smooth\"");
  if (const LocatedMember* normals = object.value().FindMember("normals"); on && normals) {
    normals->FailAtKey("mesh \"normals\" cannot be combined with \"smooth\"");
  }
  float crease_angle = TriangleMesh{}.crease_angle_degrees;
  if (const LocatedValue* crease = object.Optional("crease_angle")) {
    if (!on) crease->Fail("\"crease_angle\" applies only with \"smooth\": true");
    crease_angle = ReadFloat(*crease, "\"crease_angle\"");
    if (!(crease_angle >= 0 && crease_angle <= 180)) {
      crease->Fail(fmt::format("\"crease_angle\" must be between 0 and 180 degrees, got {}",
                               FormatNumber(crease_angle)));
    }
  }
  return on ? std::optional(crease_angle) : std::nullopt;
}

void ReadMesh(const LocatedValue& value, SceneReader& reader) {
  const CheckedObject object(value, "mesh",
                             {"type", "file", "positions", "triangles", "normals", "transform",
                              "material", "velocity", "smooth", "crease_angle"});
  TriangleMesh mesh;
  const std::optional<float> crease_angle = ReadSmoothNormalKeys(object);
  if (const LocatedValue* file = object.Optional("file")) {
    ReadMeshFile(object, *file, reader, mesh);
  } else {
    ReadInlineMesh(object, reader, mesh);
  }
  if (crease_angle) {
    mesh.smooth = true;
    mesh.crease_angle_degrees = *crease_angle;
    ComputeSmoothNormals(mesh, *crease_angle);
  }
  mesh.velocity = ReadVelocity(object);
  reader.scene().meshes.push_back(std::move(mesh));
}

void ReadObjects(const LocatedValue& value, SceneReader& reader) {
  ReadTypedArray(
      value, "objects", "object",
      {{"sphere", ReadSphere}, {"quad", ReadQuad}, {"triangle", ReadTriangle}, {"mesh", ReadMesh}},
      reader);
}

// ---- render ----------------------------------------------------------------------------

// Which keys an effect's object takes follows from its methods: "eps" only means something
// to an effect with an adaptive method, the sqm_ keys only to one with SQM.
bool HasAdaptiveMethod(Effect effect) {
  for (std::string_view name : MethodNames(effect)) {
    if (IsAdaptive(*ParseMethod(effect, name))) return true;
  }
  return false;
}

bool HasSqm(Effect effect) { return ParseMethod(effect, "sqm").has_value(); }

std::vector<std::string_view> EffectKeys(Effect effect) {
  std::vector<std::string_view> keys = {"method", "rays"};
  if (HasAdaptiveMethod(effect)) keys.push_back("eps");
  if (HasSqm(effect)) keys.insert(keys.end(), {"sqm_depth", "sqm_reuse"});
  return keys;
}

// "aa and shadows": the effects for which `has` holds, for messages.
template <typename Predicate>
std::string EffectsWhere(Predicate has) {
  std::vector<std::string_view> names;
  for (Effect effect : kAllEffects) {
    if (has(effect)) names.push_back(EffectName(effect));
  }
  std::string text;
  for (size_t i = 0; i < names.size(); ++i) {
    text += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + std::string(names[i]);
  }
  return text;
}

std::string QuotedList(const std::vector<std::string_view>& words) {
  std::string list;
  for (std::string_view word : words) list += (list.empty() ? "" : ", ") + Quoted(word);
  return list;
}

Method ReadMethod(const LocatedValue& value, Effect effect) {
  const std::string_view effect_name = EffectName(effect);
  const std::string& name = ExpectString(value, fmt::format("{} \"method\"", effect_name));
  if (const std::optional<Method> method = ParseMethod(effect, name)) return *method;
  const std::vector<std::string_view> names = MethodNames(effect);
  // A method of another effect ("tpm" for aa) says more than the closest spelling.
  std::string hint = EffectsWhere(
      [&](Effect other) { return other != effect && ParseMethod(other, name).has_value(); });
  if (!hint.empty()) {
    hint = fmt::format(" ({} is a {} method)", Quoted(name), hint);
  } else if (const std::string_view closest = ClosestMatch(name, names); !closest.empty()) {
    hint = fmt::format(" (did you mean {}?)", Quoted(closest));
  }
  value.Fail(fmt::format("unknown {} method {}{}; {} methods are {}", effect_name, Quoted(name),
                         hint, effect_name, QuotedList(names)));
}

void ReadEffect(const LocatedValue& value, Effect effect, EffectSettings& settings) {
  const std::string_view name = EffectName(effect);
  const std::string context = fmt::format("render.{}", name);
  ExpectObject(value, context);
  // Keys that exist, but not for this effect, get a reason rather than "unknown key".
  for (const LocatedMember& member : value.members()) {
    if ((member.key == "sqm_depth" || member.key == "sqm_reuse") && !HasSqm(effect)) {
      member.FailAtKey(fmt::format("{} does not apply to {}: it has no SQM method (only {} do)",
                                   Quoted(member.key), name, EffectsWhere(HasSqm)));
    }
    if (member.key == "eps" && !HasAdaptiveMethod(effect)) {
      member.FailAtKey(fmt::format(
          "\"eps\" does not apply to {}: it has no adaptive method, so nothing to threshold",
          name));
    }
  }
  const CheckedObject object(value, context, EffectKeys(effect));
  const auto what = [&](std::string_view key) { return fmt::format("{} {}", name, Quoted(key)); };
  if (const LocatedValue* method = object.Optional("method")) {
    settings.method = ReadMethod(*method, effect);
  }
  if (const LocatedValue* rays = object.Optional("rays")) {
    settings.rays = int(ReadInteger(*rays, what("rays"), 1, kMaxRaysPerPoint));
  }
  if (const LocatedValue* eps = object.Optional("eps")) {
    settings.eps = ReadNonNegativeFloat(*eps, what("eps"));
  }
  if (const LocatedValue* depth = object.Optional("sqm_depth")) {
    settings.sqm_depth = int(ReadInteger(*depth, what("sqm_depth"), 0, 8));
  }
  if (const LocatedValue* reuse = object.Optional("sqm_reuse")) {
    settings.sqm_reuse = ExpectBoolean(*reuse, what("sqm_reuse"));
  }
  // The rules the CLI flags obey too, should they ever say more than the checks above.
  try {
    ValidateEffectSettings(effect, settings, context);
  } catch (const InputError& error) {
    value.Fail(error.what());
  }
}

bool Later(TextPosition a, TextPosition b) {
  return a.line != b.line ? a.line > b.line : a.column > b.column;
}

void ReadRender(const LocatedValue& value, SceneReader& reader) {
  ExpectObject(value, "\"render\"");
  std::vector<std::string_view> effects;
  for (Effect effect : kAllEffects) effects.push_back(EffectName(effect));
  const CheckedObject object(value, "render", effects);
  RenderSettings& render = reader.scene().render;
  for (Effect effect : kAllEffects) {
    if (const LocatedValue* settings = object.Optional(EffectName(effect))) {
      ReadEffect(*settings, effect, render[effect]);
    }
  }
  // Rules between effects (two adaptive methods deciding the same camera rays): blame the
  // adaptive method given last in the file, the one that broke the rule.
  try {
    ValidateRenderSettings(render, "render");
  } catch (const InputError& error) {
    const LocatedValue* culprit = &value;
    for (Effect effect : kAllEffects) {
      const LocatedValue* given = object.Optional(EffectName(effect));
      const LocatedValue* method = given ? given->Find("method") : nullptr;
      if (!method || !IsAdaptive(render[effect].method)) continue;
      if (culprit == &value || Later(method->position(), culprit->position())) culprit = method;
    }
    culprit->Fail(error.what());
  }
}

// Every top-level key and what reads it, in the order they are read: materials before the
// objects that refer to them. A new section is one more row here.
struct TopLevelSection {
  std::string_view key;
  SectionReader read;
};
constexpr TopLevelSection kTopLevelSections[] = {
    {"camera", ReadCamera},       {"image", ReadImage},        {"background", ReadBackground},
    {"ambient", ReadAmbient},     {"max_depth", ReadMaxDepth}, {"render", ReadRender},
    {"materials", ReadMaterials}, {"lights", ReadLights},      {"objects", ReadObjects},
};

// ---- Writing ---------------------------------------------------------------------------

using OrderedJson = nlohmann::ordered_json;

// The shortest decimal that reads back as the same float (through double, as the reader
// does), so files say 0.1 rather than 0.10000000149011612, and 40 rather than 40.0.
OrderedJson FloatJson(float value) {
  if (!std::isfinite(value)) throw std::invalid_argument("SceneToJson: non-finite number");
  // Whole numbers as integers: "fov": 40, not 40.0. Every float this size is exact.
  if (std::floor(value) == value && std::abs(value) < 1e15f) return static_cast<long long>(value);
  double number = std::strtod(fmt::format("{}", value).c_str(), nullptr);
  if (static_cast<float>(number) != value) {
    number = std::strtod(fmt::format("{:.9g}", value).c_str(), nullptr);  // always exact
  }
  return number;
}

OrderedJson Vec3Json(const Vec3& v) { return {FloatJson(v.x), FloatJson(v.y), FloatJson(v.z)}; }

// Arrays of plain values on one line ([0, 1, 5]); everything else one entry per line.
void WritePretty(const OrderedJson& value, int indent, std::string& out) {
  const auto dump = [](const OrderedJson& v) {
    return v.dump(-1, ' ', false, OrderedJson::error_handler_t::replace);
  };
  const std::string inner(size_t(indent + 2), ' ');
  if (value.is_object() && !value.empty()) {
    out += "{\n";
    bool first = true;
    for (const auto& [key, member] : value.items()) {
      out += (first ? "" : ",\n") + inner + dump(key) + ": ";
      WritePretty(member, indent + 2, out);
      first = false;
    }
    out += "\n" + std::string(size_t(indent), ' ') + "}";
  } else if (value.is_array() && !value.empty()) {
    const bool flat = std::none_of(value.begin(), value.end(),
                                   [](const OrderedJson& v) { return v.is_structured(); });
    out += flat ? "[" : "[\n";
    bool first = true;
    for (const OrderedJson& element : value) {
      out += first ? (flat ? "" : inner) : (flat ? ", " : ",\n" + inner);
      WritePretty(element, indent + 2, out);
      first = false;
    }
    out += flat ? "]" : "\n" + std::string(size_t(indent), ' ') + "]";
  } else {
    out += dump(value);
  }
}

// Names that identify each material, renaming empty and repeated ones.
std::vector<std::string> UniqueMaterialNames(const std::vector<Material>& materials) {
  std::set<std::string> taken;
  for (const Material& material : materials) taken.insert(material.name);
  std::set<std::string> used;
  std::vector<std::string> names;
  for (size_t i = 0; i < materials.size(); ++i) {
    std::string name = materials[i].name;
    if (name.empty() || used.count(name)) {
      int suffix = int(i);
      do {
        name = fmt::format("material_{}", suffix++);
      } while (taken.count(name) || used.count(name));
    }
    used.insert(name);
    names.push_back(name);
  }
  return names;
}

}  // namespace

SceneDescription ParseSceneText(std::string_view text, const std::string& file_name,
                                const std::filesystem::path& base_dir) {
  const LocatedJson document = ParseLocatedJson(text, file_name);
  const LocatedValue& root = document.root();
  if (!root.is_object()) {
    root.Fail(fmt::format("a scene file must contain a JSON object {{...}}, got {}",
                          JsonKindName(root.kind())));
  }
  std::vector<std::string_view> keys;
  for (const TopLevelSection& section : kTopLevelSections) keys.push_back(section.key);
  const CheckedObject top_level(root, "the scene", keys);

  SceneReader reader(file_name, base_dir);
  for (const TopLevelSection& section : kTopLevelSections) {
    if (const LocatedValue* value = top_level.Optional(section.key)) section.read(*value, reader);
  }
  return std::move(reader.scene());
}

SceneDescription LoadSceneFile(const std::filesystem::path& path) {
  const SourceLocation whole_file{path.string(), 0, 0};
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw InputError(whole_file, "this is a directory, not a scene file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(whole_file, fmt::format("cannot open scene file: {}", std::strerror(errno)));
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(whole_file, "error while reading the scene file");
  return ParseSceneText(text, path.string(), path.parent_path());
}

std::string SceneToJson(const SceneDescription& scene) {
  const std::vector<std::string> material_names = UniqueMaterialNames(scene.materials);
  const auto material_name = [&](int index) -> const std::string& {
    if (index < 0 || size_t(index) >= material_names.size()) {
      throw std::invalid_argument(
          fmt::format("SceneToJson: material index {} out of range", index));
    }
    return material_names[size_t(index)];
  };
  const auto add_velocity = [](OrderedJson& object, const Vec3& velocity) {
    if (velocity != Vec3(0.0f)) object["velocity"] = Vec3Json(velocity);
  };

  OrderedJson root = OrderedJson::object();
  const CameraDescription& camera = scene.camera;
  root["camera"] = {{"eye", Vec3Json(camera.eye)},
                    {"target", Vec3Json(camera.target)},
                    {"up", Vec3Json(camera.up)},
                    {"fov", FloatJson(camera.vertical_fov_degrees)},
                    {"aperture", FloatJson(camera.aperture_radius)},
                    {"focus_distance", FloatJson(camera.focus_distance)},
                    {"shutter", {FloatJson(camera.shutter_open), FloatJson(camera.shutter_close)}}};
  root["image"] = {{"width", scene.image.width}, {"height", scene.image.height}};
  root["background"] = Vec3Json(scene.background);
  root["ambient"] = Vec3Json(scene.ambient);
  root["max_depth"] = scene.max_depth;

  OrderedJson render = OrderedJson::object();
  for (Effect effect : kAllEffects) {
    const EffectSettings& settings = scene.render[effect];
    const std::string_view method = MethodName(effect, settings.method);
    if (!ParseMethod(effect, method)) {
      throw std::invalid_argument(
          fmt::format("SceneToJson: {} has no such method", EffectName(effect)));
    }
    OrderedJson json = {{"method", std::string(method)}, {"rays", settings.rays}};
    if (HasAdaptiveMethod(effect)) json["eps"] = FloatJson(settings.eps);
    if (HasSqm(effect)) {
      json["sqm_depth"] = settings.sqm_depth;
      json["sqm_reuse"] = settings.sqm_reuse;
    }
    render[std::string(EffectName(effect))] = json;
  }
  root["render"] = render;

  OrderedJson materials = OrderedJson::object();
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& m = scene.materials[i];
    materials[material_names[i]] = {
        {"diffuse", Vec3Json(m.diffuse)},           {"specular", Vec3Json(m.specular)},
        {"shininess", FloatJson(m.shininess)},      {"reflective", Vec3Json(m.reflective)},
        {"emission", Vec3Json(m.emission)},         {"roughness", FloatJson(m.roughness)},
        {"transmissive", Vec3Json(m.transmissive)}, {"ior", FloatJson(m.ior)}};
  }
  root["materials"] = materials;

  OrderedJson lights = OrderedJson::array();
  for (const PointLight& light : scene.point_lights) {
    lights.push_back({{"type", "point"},
                      {"position", Vec3Json(light.position)},
                      {"intensity", Vec3Json(light.intensity)}});
  }
  for (const QuadLight& light : scene.quad_lights) {
    lights.push_back({{"type", "quad"},
                      {"corner", Vec3Json(light.corner)},
                      {"edge_u", Vec3Json(light.edge_u)},
                      {"edge_v", Vec3Json(light.edge_v)},
                      {"radiance", Vec3Json(light.radiance)}});
  }
  root["lights"] = lights;

  OrderedJson objects = OrderedJson::array();
  for (const Sphere& sphere : scene.spheres) {
    OrderedJson object = {{"type", "sphere"},
                          {"center", Vec3Json(sphere.center)},
                          {"radius", FloatJson(sphere.radius)},
                          {"material", material_name(sphere.material)}};
    add_velocity(object, sphere.velocity);
    objects.push_back(object);
  }
  for (const Quad& quad : scene.quads) {
    OrderedJson object = {{"type", "quad"},
                          {"corner", Vec3Json(quad.corner)},
                          {"edge_u", Vec3Json(quad.edge_u)},
                          {"edge_v", Vec3Json(quad.edge_v)},
                          {"material", material_name(quad.material)}};
    add_velocity(object, quad.velocity);
    objects.push_back(object);
  }
  for (const TriangleMesh& mesh : scene.meshes) {
    OrderedJson positions = OrderedJson::array();
    for (const Vec3& p : mesh.positions) positions.push_back(Vec3Json(p));
    OrderedJson triangles = OrderedJson::array();
    for (const auto& t : mesh.triangles) triangles.push_back({t[0], t[1], t[2]});
    OrderedJson object = {{"type", "mesh"}, {"positions", positions}, {"triangles", triangles}};
    if (!mesh.normals.empty()) {
      OrderedJson normals = OrderedJson::array();
      for (const Vec3& n : mesh.normals) normals.push_back(Vec3Json(n));
      object["normals"] = normals;
    }
    object["material"] = material_name(mesh.material);
    add_velocity(object, mesh.velocity);
    objects.push_back(object);
  }
  root["objects"] = objects;

  std::string out;
  WritePretty(root, 0, out);
  out += "\n";
  return out;
}

}  // namespace adaptrace
