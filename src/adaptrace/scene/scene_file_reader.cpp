#include <adaptrace/scene/scene_file.h>
#include <adaptrace/scene/scene_file_reader.h>
#include <adaptrace/scene/texture_json.h>
#include <fmt/format.h>

#include <initializer_list>

namespace adaptrace {

namespace scene_file {
namespace {

// Limits that keep a typo from asking for a terabyte framebuffer.
constexpr int kMaxImageSide = 32768;
constexpr long long kMaxImagePixels = 268435456;  // 2^28, 16384 x 16384
// Beyond this the recursion only burns time (and stack) with nothing left to reflect.
constexpr int kMaxDepthLimit = 1000;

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
    // Moving objects are placed at open + (close - open) * t.
    if (!std::isfinite(camera.shutter_close - camera.shutter_open)) {
      shutter->Fail(fmt::format("\"shutter\" is open for {} - {}, which is not finite",
                                FloatText(camera.shutter_close), FloatText(camera.shutter_open)));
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
  // Far apart enough to overflow, the view direction is not "parallel to up" but infinite.
  CheckFinite(view, blame({"eye", "target"}), "camera \"target\" - \"eye\"");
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
    // Colours that may be textures (texture_json.h).
    const auto colour = [&](std::string_view key, Rgb& target, int& texture) {
      if (const LocatedValue* v = object.Optional(key))
        target = ReadColourOrTexture(*v, Quoted(key), reader, &texture);
    };
    colour("diffuse", material.diffuse, material.textures.diffuse);
    colour("specular", material.specular, material.textures.specular);
    ReadOptional(object, "shininess", material.shininess, ReadNonNegativeFloat);
    colour("reflective", material.reflective, material.textures.reflective);
    colour("emission", material.emission, material.textures.emission);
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

// Every top-level key and what reads it, in the order they are read: materials before the
// objects that refer to them. A new section is one more row here.
struct TopLevelSection {
  std::string_view key;
  SectionReader read;
};
constexpr TopLevelSection kTopLevelSections[] = {
    {"camera", ReadCamera},           {"image", ReadImage},        {"background", ReadBackground},
    {"ambient", ReadAmbient},         {"max_depth", ReadMaxDepth}, {"render", ReadRender},
    {"materials", ReadMaterials},     {"lights", ReadLights},      {"objects", ReadObjects},
    {"environment", ReadEnvironment},
};

}  // namespace
}  // namespace scene_file

SceneDescription ParseSceneText(std::string_view text, const std::string& file_name,
                                const std::filesystem::path& base_dir) {
  using namespace scene_file;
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

}  // namespace adaptrace
