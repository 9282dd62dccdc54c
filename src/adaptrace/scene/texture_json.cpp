#include <adaptrace/scene/texture_json.h>
#include <adaptrace/scene/texture_loading.h>
#include <fmt/format.h>

namespace adaptrace::scene_file {

namespace {

Texture ReadChecker(const LocatedValue& value) {
  ExpectObject(value, "\"checker\"");
  const CheckedObject object(value, "checker", {"scale", "colours"});
  float scale = 8;
  ReadOptional(object, "scale", scale, ReadPositiveFloat);
  std::array<Rgb, 2> colours{Rgb(0.1f), Rgb(0.9f)};
  if (const LocatedValue* list = object.Optional("colours")) {
    const std::vector<LocatedValue>& pair = ExpectArrayOfSize(*list, "\"colours\"", 2, "colours");
    for (size_t i = 0; i < 2; ++i) colours[i] = ReadColour(pair[i], Element("\"colours\"", i));
  }
  return MakeCheckerTexture(scale, colours[0], colours[1]);
}

}  // namespace

Rgb ReadColourOrTexture(const LocatedValue& value, std::string_view what, SceneReader& reader,
                        int* texture) {
  if (!value.is_object()) return ReadColour(value, what);
  const CheckedObject object(value, std::string(what), {"texture", "checker", "factor"});
  const LocatedValue* file = object.Optional("texture");
  const LocatedValue* checker = object.Optional("checker");
  if ((file != nullptr) == (checker != nullptr)) {
    object.Fail(
        fmt::format("{} as an object needs exactly one of \"texture\" (an image file) and "
                    "\"checker\"",
                    what));
  }
  Texture loaded;
  if (file) {
    const std::string& relative = ExpectString(*file, "\"texture\"");
    if (relative.empty()) file->Fail("\"texture\" must not be empty");
    try {
      loaded = LoadTextureFile(reader.base_dir() / relative, TextureEncoding::kSrgb);
    } catch (const TextureFileError& error) {
      file->Fail(fmt::format("cannot load texture {}: {}", Quoted(relative), error.problem()));
    }
  } else {
    loaded = ReadChecker(*checker);
  }
  Rgb factor(1.0f);
  ReadOptional(object, "factor", factor, ReadColour);
  reader.scene().textures.push_back(std::move(loaded));
  *texture = static_cast<int>(reader.scene().textures.size()) - 1;
  return factor;
}

}  // namespace adaptrace::scene_file
