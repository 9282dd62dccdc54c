#include <adaptrace/scene/gltf_scene.h>
#include <adaptrace/scene/mesh_loader.h>
#include <adaptrace/scene/scene_file_reader.h>
#include <adaptrace/scene/smooth_normals.h>
#include <adaptrace/util/errors.h>
#include <adaptrace/util/image_io.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace adaptrace::scene_file {

namespace {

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

// A light's "direction": any non-zero length, stored unit (one already unit within float
// rounding as it is, so that written files read back equal).
Vec3 ReadDirection(const CheckedObject& object, std::string_view key) {
  const LocatedValue& value = object.Required(key);
  const Vec3 direction = ReadVec3(value, Quoted(key));
  if (std::abs(Dot(direction, direction) - 1) <= 1e-6f) return direction;
  const Vec3 unit = Normalize(direction);
  if (direction == Vec3(0.0f) || !IsFinite(unit) || unit == Vec3(0.0f))
    value.Fail(fmt::format("{} must be a non-zero vector of finite length, got {}", Quoted(key),
                           DescribeVec3(direction)));
  return unit;
}

void ReadSpotLight(const LocatedValue& value, SceneReader& reader) {
  const CheckedObject object(
      value, "spot light",
      {"type", "position", "direction", "intensity", "inner_cone_angle", "outer_cone_angle"});
  SpotLight light;
  light.position = ReadVec3(object.Required("position"), "\"position\"");
  light.direction = ReadDirection(object, "direction");
  ReadOptional(object, "intensity", light.intensity, ReadColour);
  ReadOptional(object, "inner_cone_angle", light.inner_cone_degrees, ReadNonNegativeFloat);
  ReadOptional(object, "outer_cone_angle", light.outer_cone_degrees, ReadPositiveFloat);
  // KHR_lights_punctual's limits: 0 <= inner < outer <= 90 degrees.
  if (light.outer_cone_degrees > 90)
    object.Optional("outer_cone_angle")
        ->Fail(fmt::format("\"outer_cone_angle\" must be at most 90 degrees, got {}",
                           FloatText(light.outer_cone_degrees)));
  if (!(light.inner_cone_degrees < light.outer_cone_degrees)) {
    const LocatedValue* inner = object.Optional("inner_cone_angle");
    (inner ? *inner : value)
        .Fail(fmt::format("\"inner_cone_angle\" ({}) must be less than \"outer_cone_angle\" ({})",
                          FloatText(light.inner_cone_degrees),
                          FloatText(light.outer_cone_degrees)));
  }
  reader.scene().spot_lights.push_back(light);
}

void ReadDirectionalLight(const LocatedValue& value, SceneReader& reader) {
  const CheckedObject object(value, "directional light", {"type", "direction", "irradiance"});
  DirectionalLight light;
  light.direction = ReadDirection(object, "direction");
  ReadOptional(object, "irradiance", light.irradiance, ReadColour);
  reader.scene().directional_lights.push_back(light);
}

struct Parallelogram {
  Vec3 corner, edge_u, edge_v;
};

// The four corners, as the accelerator builds them.
std::array<Vec3, 4> Corners(const Parallelogram& shape) {
  const Vec3& base = shape.corner;
  return {base, base + shape.edge_u, base + shape.edge_u + shape.edge_v, base + shape.edge_v};
}
constexpr std::string_view kCornerNames[4] = {"\"corner\"", "\"corner\" + \"edge_u\"",
                                              "\"corner\" + \"edge_u\" + \"edge_v\"",
                                              "\"corner\" + \"edge_v\""};

Parallelogram ReadParallelogram(const CheckedObject& object) {
  Parallelogram shape{ReadVec3(object.Required("corner"), "\"corner\""),
                      ReadVec3(object.Required("edge_u"), "\"edge_u\""),
                      ReadVec3(object.Required("edge_v"), "\"edge_v\"")};
  if (!SpansArea(shape.edge_u, shape.edge_v)) {
    object.Fail(object.context() +
                " is degenerate: \"edge_u\" and \"edge_v\" must be non-zero and not parallel");
  }
  // The renderer's normal: its length overflows for edges longer than about 4e9.
  const Vec3 normal = Normalize(Cross(shape.edge_u, shape.edge_v));
  if (!IsFinite(normal) || normal == Vec3(0.0f)) {
    object.Fail(
        fmt::format("{} normal (\"edge_u\" x \"edge_v\", normalised) is {}: the edges "
                    "are too long for float precision",
                    object.context(), DescribeVec3(normal)));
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

// An object's "velocity" and the points it moves: each must stay finite where the shutter's
// open and close put it (the accelerator's two time steps; the renderer interpolates).
class Motion {
 public:
  Motion(const CheckedObject& object, const SceneReader& reader)
      : value_(object.Optional("velocity")), camera_(reader.scene().camera) {
    if (value_) velocity_ = ReadVec3(*value_, "\"velocity\"");
  }

  const Vec3& velocity() const { return velocity_; }

  // point_at(offset, i) is point i of `count` as the accelerator places it when the object
  // has moved by `offset`; name_of(i) names it for the message.
  template <typename PointAt, typename NameOf>
  void Check(size_t count, PointAt point_at, NameOf name_of) const {
    if (velocity_ == Vec3(0.0f)) return;  // the accelerator gives it no time steps
    const float length = camera_.shutter_close - camera_.shutter_open;
    for (int step = 0; step < 2; ++step) {
      const float time = camera_.shutter_open + length * static_cast<float>(step);
      const Vec3 offset = velocity_ * time;
      for (size_t i = 0; i < count; ++i) {
        const Vec3 moved = point_at(offset, i);
        if (IsFinite(moved)) continue;
        value_->Fail(fmt::format(
            "\"velocity\" moves {} to {} at shutter {} (time {}), which is not finite", name_of(i),
            DescribeVec3(moved), step == 0 ? "open" : "close", FloatText(time)));
      }
    }
  }
  // Points that move as they are: mesh vertices.
  void Check(const std::vector<Vec3>& points, std::string_view noun) const {
    Check(
        points.size(), [&](const Vec3& offset, size_t i) { return points[i] + offset; },
        [&](size_t i) { return fmt::format("{} {}", noun, i); });
  }

 private:
  const LocatedValue* value_;
  const CameraDescription& camera_;
  Vec3 velocity_{0.0f};
};

void ReadSphere(const LocatedValue& value, SceneReader& reader) {
  const CheckedObject object(value, "sphere", {"type", "center", "radius", "material", "velocity"});
  Sphere sphere;
  sphere.center = ReadVec3(object.Required("center"), "\"center\"");
  sphere.radius = ReadPositiveFloat(object.Required("radius"), "\"radius\"");
  sphere.material = reader.MaterialOf(object);
  // Embree bounds a sphere by its (moved) center -/+ radius.
  const float sign[2] = {-1, 1};
  constexpr std::string_view kExtentNames[2] = {"sphere \"center\" - \"radius\"",
                                                "sphere \"center\" + \"radius\""};
  for (int i = 0; i < 2; ++i) {
    CheckFinite(sphere.center + Vec3(sign[i] * sphere.radius), value, kExtentNames[i]);
  }
  const Motion motion(object, reader);
  motion.Check(
      2,
      [&](const Vec3& offset, size_t i) {
        return (sphere.center + offset) + Vec3(sign[i] * sphere.radius);
      },
      [&](size_t i) { return kExtentNames[i]; });
  sphere.velocity = motion.velocity();
  reader.scene().spheres.push_back(sphere);
}

void ReadQuad(const LocatedValue& value, SceneReader& reader) {
  const CheckedObject object(value, "quad",
                             {"type", "corner", "edge_u", "edge_v", "material", "velocity"});
  const Parallelogram shape = ReadParallelogram(object);
  Quad quad{shape.corner, shape.edge_u, shape.edge_v};
  quad.material = reader.MaterialOf(object);
  const Motion motion(object, reader);
  motion.Check(
      4,
      [&](const Vec3& offset, size_t i) {
        Parallelogram moved = shape;
        moved.corner = shape.corner + offset;
        return Corners(moved)[i];
      },
      [&](size_t i) { return fmt::format("quad {}", kCornerNames[i]); });
  quad.velocity = motion.velocity();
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
  const Motion motion(object, reader);
  motion.Check(mesh.positions, "triangle vertex");
  mesh.velocity = motion.velocity();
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
  Vec3 turned = rotation.ApplyToPoint(scaled);
  const float squared = Dot(turned, turned);
  if (std::abs(squared - 1) <= 1e-6f) return turned;
  // A square length that overflows or underflows would normalise to 0 or NaN: bring the
  // vector near unit length first.
  const float largest = MaxAbsComponent(turned);
  if (!std::isnormal(squared) && largest > 0 && std::isfinite(largest)) turned = turned / largest;
  return Normalize(turned);
}

// `emitter`: the mesh of a mesh light, which has no material.
void ReadMeshFile(const CheckedObject& object, const LocatedValue& file, SceneReader& reader,
                  TriangleMesh& mesh, bool emitter = false) {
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
  const int material = emitter ? 0 : reader.MaterialOf(object);
  try {
    mesh = LoadMeshFile(reader.base_dir() / relative, transform, material);
  } catch (const MeshFileError& error) {
    // Located where the scene names the mesh file, which is said once.
    file.Fail(fmt::format("cannot load mesh {}: {}", Quoted(relative), error.problem()));
  }
}

void ReadInlineMesh(const CheckedObject& object, SceneReader& reader, TriangleMesh& mesh,
                    bool emitter = false) {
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
    const std::string what = Element("\"positions\"", i);
    mesh.positions.push_back(transform.ApplyToPoint(ReadVec3(positions[i], what)));
    CheckFinite(mesh.positions.back(), positions[i], what, " after \"transform\"");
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
      if (normal == Vec3(0.0f)) normals[i].Fail(what + " must not be zero-length");
      mesh.normals.push_back(TransformNormal(transform, normal));
      CheckFinite(mesh.normals.back(), normals[i], what, " after \"transform\"");
    }
  }
  if (!emitter) mesh.material = reader.MaterialOf(object);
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
  const Motion motion(object, reader);
  motion.Check(mesh.positions, "mesh vertex");
  mesh.velocity = motion.velocity();
  reader.scene().meshes.push_back(std::move(mesh));
}

// Whether a triangle light has an area and a normal that float holds: what both kinds of
// triangle light need (so a mesh light's triangles, written one by one, read back).
bool HasArea(const TriangleLight& light) {
  const Vec3 normal = light.Normal();
  return SpansArea(light.vertices[1] - light.vertices[0], light.vertices[2] - light.vertices[0]) &&
         IsFinite(normal) && !(normal == Vec3(0.0f)) && light.Area() > 0 &&
         std::isfinite(light.Area());
}

void ReadTriangleLight(const LocatedValue& value, SceneReader& reader) {
  const CheckedObject object(value, "triangle light", {"type", "vertices", "radiance"});
  const LocatedValue& vertices_value = object.Required("vertices");
  const std::vector<LocatedValue>& vertices =
      ExpectArrayOfSize(vertices_value, "\"vertices\"", 3, "points");
  TriangleLight light;
  for (size_t i = 0; i < 3; ++i)
    light.vertices[i] = ReadVec3(vertices[i], Element("\"vertices\"", i));
  if (!HasArea(light)) {
    vertices_value.Fail(
        "triangle light is degenerate: its \"vertices\" must span a finite, non-zero area");
  }
  ReadOptional(object, "radiance", light.radiance, ReadColour);
  reader.scene().triangle_lights.push_back(light);
}

// A mesh light: every triangle of the mesh a one-sided triangle light of the same radiance
// (emitting towards its winding's normal); triangles without area are left out.
void ReadMeshLight(const LocatedValue& value, SceneReader& reader) {
  const CheckedObject object(value, "mesh light",
                             {"type", "file", "positions", "triangles", "transform", "radiance"});
  TriangleMesh mesh;
  if (const LocatedValue* file = object.Optional("file"))
    ReadMeshFile(object, *file, reader, mesh, true);
  else
    ReadInlineMesh(object, reader, mesh, true);
  Rgb radiance(1.0f);
  ReadOptional(object, "radiance", radiance, ReadColour);
  size_t added = 0;
  for (const auto& t : mesh.triangles) {
    TriangleLight light{{mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]},
                        radiance};
    if (!HasArea(light)) continue;
    reader.scene().triangle_lights.push_back(light);
    ++added;
  }
  if (added == 0) object.Fail("mesh light has no triangle with a non-zero area");
}

// {"type": "gltf", "file": ..., "transform": ..., "camera": true or "NAME", "lights": true}:
// a glTF file's meshes with their materials and textures, and its camera and lights if asked.
void ReadGltf(const LocatedValue& value, SceneReader& reader) {
  const CheckedObject object(value, "gltf object",
                             {"type", "file", "transform", "camera", "lights"});
  const LocatedValue& file = object.Required("file");
  const std::string& relative = ExpectString(file, "\"file\"");
  if (relative.empty()) file.Fail("\"file\" must not be empty");
  const std::filesystem::path path = reader.base_dir() / relative;
  if (!IsGltfPath(path))
    file.Fail(fmt::format("{} is not a glTF file (.gltf or .glb)", Quoted(relative)));
  GltfImportOptions options;
  if (const LocatedValue* transform = object.Optional("transform"))
    options.transform = ReadTransform(*transform, "\"transform\"");
  const LocatedValue* camera = object.Optional("camera");
  if (camera && camera->is_string()) {
    options.camera = true;
    options.camera_name = ExpectString(*camera, "\"camera\"");
  } else if (camera) {
    if (!camera->is_boolean())
      camera->Fail("\"camera\" must be true, false or the name of one of the file's cameras, got " +
                   DescribeShape(*camera));
    options.camera = ExpectBoolean(*camera, "\"camera\"");
  }
  if (const LocatedValue* lights = object.Optional("lights"))
    options.lights = ExpectBoolean(*lights, "\"lights\"");
  GltfImportResult result;
  try {
    result = ImportGltf(path, options, reader.scene());
  } catch (const MeshFileError& error) {
    file.Fail(fmt::format("cannot load glTF scene {}: {}", Quoted(relative), error.problem()));
  } catch (const InputError& error) {  // a camera asked for by name that is not there
    (camera ? *camera : file).Fail(error.what());
  }
  if (options.camera && !result.camera_found)
    (camera ? *camera : file).Fail(fmt::format("{} has no usable camera", Quoted(relative)));
  for (std::string& note : result.notes) reader.scene().import_notes.push_back(std::move(note));
}

}  // namespace

void ReadLights(const LocatedValue& value, SceneReader& reader) {
  ReadTypedArray(value, "lights", "light",
                 {{"point", ReadPointLight},
                  {"quad", ReadQuadLight},
                  {"triangle", ReadTriangleLight},
                  {"mesh", ReadMeshLight},
                  {"spot", ReadSpotLight},
                  {"directional", ReadDirectionalLight}},
                 reader);
}

void ReadEnvironment(const LocatedValue& value, SceneReader& reader) {
  ExpectObject(value, "\"environment\"");
  const CheckedObject object(value, "environment", {"colour", "map", "intensity", "rotation"});
  EnvironmentLight light;
  const LocatedValue* colour = object.Optional("colour");
  const LocatedValue* map = object.Optional("map");
  if (colour && map) {
    object.value().FindMember("map")->FailAtKey(
        "environment \"map\" cannot be combined with \"colour\"");
  }
  if (!colour && !map) object.Fail("environment needs either \"colour\" or \"map\"");
  if (colour) light.colour = ReadColour(*colour, "\"colour\"");
  if (map) {
    light.map = ExpectString(*map, "\"map\"");
    if (light.map.empty()) map->Fail("\"map\" must not be empty");
    Image image;
    try {
      image = ReadImage(reader.base_dir() / light.map);
    } catch (const InputError& error) {
      map->Fail(fmt::format("cannot read environment map {}: {}", Quoted(light.map), error.what()));
    }
    for (size_t i = 0; i < image.pixels.size(); ++i) {
      const Rgb& p = image.pixels[i];
      if (IsFinite(p) && p.x >= 0 && p.y >= 0 && p.z >= 0) continue;
      map->Fail(fmt::format(
          "environment map {} has pixel ({}, {}) = {}: radiance must be finite "
          "and >= 0",
          Quoted(light.map), i % size_t(image.width), i / size_t(image.width), DescribeVec3(p)));
    }
    light.map_width = image.width, light.map_height = image.height;
    light.map_pixels = std::move(image.pixels);
  } else if (object.Optional("intensity") || object.Optional("rotation")) {
    const char* key = object.Optional("intensity") ? "intensity" : "rotation";
    object.value().FindMember(key)->FailAtKey(
        fmt::format("environment {} applies only with a \"map\"", Quoted(key)));
  }
  ReadOptional(object, "intensity", light.intensity, ReadNonNegativeFloat);
  ReadOptional(object, "rotation", light.rotation_degrees, ReadFloat);
  reader.scene().environment = std::move(light);
}

void ReadObjects(const LocatedValue& value, SceneReader& reader) {
  ReadTypedArray(value, "objects", "object",
                 {{"sphere", ReadSphere},
                  {"quad", ReadQuad},
                  {"triangle", ReadTriangle},
                  {"mesh", ReadMesh},
                  {"gltf", ReadGltf}},
                 reader);
}

}  // namespace adaptrace::scene_file
