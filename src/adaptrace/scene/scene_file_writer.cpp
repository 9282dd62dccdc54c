#include <adaptrace/scene/scene_file.h>
#include <adaptrace/scene/scene_file_reader.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

namespace adaptrace {

namespace {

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
    out += '\n';
    out.append(size_t(indent), ' ');
    out += '}';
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
    if (!flat) {
      out += '\n';
      out.append(size_t(indent), ' ');
    }
    out += ']';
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

std::string SceneToJson(const SceneDescription& scene) {
  using scene_file::HasAdaptiveMethod;
  using scene_file::HasSqm;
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
  render["sampler"] = std::string(SamplerName(scene.render.sampler));
  render["light_sampling"] = std::string(LightSamplingName(scene.render.light_sampling));
  render["glossy_mis"] = scene.render.glossy_mis;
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
  render["target_error"] = FloatJson(scene.render.target_error);
  render["target_scope"] = std::string(TargetScopeName(scene.render.target_scope));
  root["render"] = render;

  OrderedJson materials = OrderedJson::object();
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& m = scene.materials[i];
    // Textures and glTF's parameters have no JSON form yet: refuse rather than lose them.
    if (m.textures.Any())
      throw std::invalid_argument(fmt::format(
          "SceneToJson: material \"{}\" is textured, which a scene file cannot hold yet", m.name));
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
  for (const TriangleLight& light : scene.triangle_lights) {  // a mesh light's one by one
    lights.push_back(
        {{"type", "triangle"},
         {"vertices",
          {Vec3Json(light.vertices[0]), Vec3Json(light.vertices[1]), Vec3Json(light.vertices[2])}},
         {"radiance", Vec3Json(light.radiance)}});
  }
  for (const SpotLight& light : scene.spot_lights) {
    lights.push_back({{"type", "spot"},
                      {"position", Vec3Json(light.position)},
                      {"direction", Vec3Json(light.direction)},
                      {"intensity", Vec3Json(light.intensity)},
                      {"inner_cone_angle", FloatJson(light.inner_cone_degrees)},
                      {"outer_cone_angle", FloatJson(light.outer_cone_degrees)}});
  }
  for (const DirectionalLight& light : scene.directional_lights) {
    lights.push_back({{"type", "directional"},
                      {"direction", Vec3Json(light.direction)},
                      {"irradiance", Vec3Json(light.irradiance)}});
  }
  root["lights"] = lights;
  if (const std::optional<EnvironmentLight>& environment = scene.environment) {
    OrderedJson object = OrderedJson::object();
    if (environment->map.empty()) {
      object["colour"] = Vec3Json(environment->colour);
    } else {  // the file it was read from, relative to the scene file
      object["map"] = environment->map;
      object["intensity"] = FloatJson(environment->intensity);
      object["rotation"] = FloatJson(environment->rotation_degrees);
    }
    root["environment"] = object;
  }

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
    if (mesh.smooth) {
      // The reader computes the same normals again from the same positions and triangles
      // (it refuses "normals" together with "smooth").
      object["smooth"] = true;
      object["crease_angle"] = FloatJson(mesh.crease_angle_degrees);
    } else if (!mesh.normals.empty()) {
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
