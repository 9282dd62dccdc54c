#pragma once
// What the parts of the scene file reader (scene_file.h) share, internal to scene/: checked
// reading of numbers, vectors and colours with located errors, the scene being built, and
// the section readers that live in files of their own:
//   scene_file_reader.cpp   the top level: camera, image, materials...; ParseSceneText
//   scene_file_objects.cpp  lights and objects (shapes, meshes, transforms, motion)
//   scene_file_render.cpp   the "render" section: effects, methods and their keys
//   scene_file_values.cpp   the value readers and SceneReader below
//   scene_file_writer.cpp   SceneToJson
//   scene_file.cpp          reading the file itself, bounded (LoadSceneFile)

#include <adaptrace/scene/render_settings.h>
#include <adaptrace/scene/scene_description.h>
#include <adaptrace/util/located_json.h>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace adaptrace::scene_file {

// "\"center\"[1]": element `index` of `what`, for messages.
std::string Element(std::string_view what, size_t index);

// ---- Scalars, vectors and colours: each fails at the value, naming it `what` ----------

// Finite as a float, which is what the renderer stores: 1e39 is fine JSON but not a float.
float ReadFloat(const LocatedValue& value, std::string_view what);
float ReadPositiveFloat(const LocatedValue& value, std::string_view what);
float ReadNonNegativeFloat(const LocatedValue& value, std::string_view what);
long long ReadInteger(const LocatedValue& value, std::string_view what, long long min,
                      long long max);
// "string", "object", "an array of 2": what a value is, for "got ..." messages.
std::string DescribeShape(const LocatedValue& value);
const std::vector<LocatedValue>& ExpectArrayOfSize(const LocatedValue& value, std::string_view what,
                                                   size_t size, std::string_view element_kind);
Vec3 ReadVec3(const LocatedValue& value, std::string_view what);
// [r, g, b] or one number for grey; negative light or reflectance makes no sense.
Rgb ReadColour(const LocatedValue& value, std::string_view what);

// Reads the member `key` into `target` if present; `read` gets the value and its name.
template <typename T, typename Reader>
void ReadOptional(const CheckedObject& object, std::string_view key, T& target, Reader read) {
  if (const LocatedValue* value = object.Optional(key)) target = read(*value, Quoted(key));
}

// Whether two edges span an area (neither zero nor parallel).
bool SpansArea(const Vec3& u, const Vec3& v);

// The shortest text that reads back as the float, "nan" whatever its sign.
std::string FloatText(float value);
std::string DescribeVec3(const Vec3& v);
// Fails at `where` unless `point` (a value derived from finite input, e.g. by a transform)
// is finite: "<what> is [inf, 0, 0]<how>, which is not finite".
void CheckFinite(const Vec3& point, const LocatedValue& where, std::string_view what,
                 std::string_view how = "");

// ---- The scene being read --------------------------------------------------------------

class SceneReader {
 public:
  SceneReader(std::string name, std::filesystem::path base_dir) : base_dir_(std::move(base_dir)) {
    scene_.name = std::move(name);
  }

  SceneDescription& scene() { return scene_; }
  const SceneDescription& scene() const { return scene_; }
  const std::filesystem::path& base_dir() const { return base_dir_; }

  // The object's "material", or the default one: the material named "default" if the
  // file defines it, else a grey diffuse material added on first use. Naming "default"
  // explicitly means the same, whether or not an earlier object has added it.
  int MaterialOf(const CheckedObject& object);

 private:
  std::optional<int> FindMaterial(std::string_view name) const;
  int DefaultMaterial();

  SceneDescription scene_;
  std::filesystem::path base_dir_;
};

// Reads one part of the file (a top-level value, a light, an object) into the scene.
using SectionReader = void (*)(const LocatedValue& value, SceneReader& reader);

// The sections with files of their own.
void ReadLights(const LocatedValue& value, SceneReader& reader);   // scene_file_objects.cpp
void ReadObjects(const LocatedValue& value, SceneReader& reader);  // scene_file_objects.cpp
void ReadEnvironment(const LocatedValue& value, SceneReader& reader);  // scene_file_objects.cpp
void ReadRender(const LocatedValue& value, SceneReader& reader);   // scene_file_render.cpp

// Which keys an effect's "render" object takes follows from its methods: "eps" only means
// something to an effect with an adaptive method, the sqm_ keys only to one with SQM. The
// writer writes exactly these.
bool HasAdaptiveMethod(Effect effect);
bool HasSqm(Effect effect);

}  // namespace adaptrace::scene_file
