#pragma once
// JSON parsed with the line and column of every value and every object key, so that code
// interpreting a file (scene/scene_file_*.cpp) can report problems the way compilers do:
//   scene.json:12:7: error: "radius" must be > 0, got -1
// Parsing is nlohmann-json's (strict RFC 8259: no comments, no trailing commas, no NaN);
// this file adds the positions, readable syntax errors and rejection of duplicate keys.

#include <adaptrace/util/errors.h>

#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace adaptrace {

// 1-based; columns count characters (UTF-8 code points), a tab counts as one.
struct TextPosition {
  int line = 0;
  int column = 0;
};

enum class JsonKind { kNull, kBoolean, kNumber, kString, kArray, kObject };

// "null", "boolean", "number", "string", "array" or "object", for "got ..." messages.
std::string_view JsonKindName(JsonKind kind);

struct LocatedMember;

// One JSON value and where it starts. Values live inside their LocatedJson (they point to
// its file name), so they are move-only: keep the document alive while you use them.
class LocatedValue {
 public:
  LocatedValue() = default;
  LocatedValue(const LocatedValue&) = delete;
  LocatedValue& operator=(const LocatedValue&) = delete;
  LocatedValue(LocatedValue&&) noexcept = default;
  LocatedValue& operator=(LocatedValue&&) noexcept = default;

  JsonKind kind() const { return static_cast<JsonKind>(data_.index()); }
  bool is_null() const { return kind() == JsonKind::kNull; }
  bool is_boolean() const { return kind() == JsonKind::kBoolean; }
  bool is_number() const { return kind() == JsonKind::kNumber; }
  bool is_string() const { return kind() == JsonKind::kString; }
  bool is_array() const { return kind() == JsonKind::kArray; }
  bool is_object() const { return kind() == JsonKind::kObject; }

  // The accessors below require the matching kind (std::bad_variant_access otherwise); the
  // Expect* helpers further down check and throw a located InputError instead.
  bool boolean() const;
  double number() const;  // integers too; JSON numbers beyond double range never get here
  const std::string& string() const;
  const std::vector<LocatedValue>& elements() const;
  const std::vector<LocatedMember>& members() const;  // in source order

  // The member with this key, or nullptr (also for non-objects).
  const LocatedMember* FindMember(std::string_view key) const;
  // Just the member's value, or nullptr.
  const LocatedValue* Find(std::string_view key) const;

  TextPosition position() const { return position_; }
  SourceLocation location() const { return Locate(position_); }
  SourceLocation Locate(TextPosition position) const;

  // Throws InputError(location(), message).
  [[noreturn]] void Fail(const std::string& message) const;

 private:
  friend class LocatedJsonBuilder;

  using Array = std::vector<LocatedValue>;
  using Object = std::vector<LocatedMember>;  // in source order; small, so searched linearly
  // Alternatives in JsonKind order. One variant rather than a field per kind halves the
  // size of a value, which matters for inline meshes of many thousand numbers.
  std::variant<std::monostate, bool, double, std::string, Array, Object> data_;
  TextPosition position_;
  const std::string* file_name_ = nullptr;  // owned by the LocatedJson
};

struct LocatedMember {
  std::string key;
  TextPosition key_position;  // of the opening quote of the key
  LocatedValue value;

  SourceLocation key_location() const { return value.Locate(key_position); }
  // Throws InputError(key_location(), message): for problems with the key itself.
  [[noreturn]] void FailAtKey(const std::string& message) const;
};

// A parsed document: the root value plus the file name every location refers to.
class LocatedJson {
 public:
  const LocatedValue& root() const { return root_; }
  const std::string& file_name() const { return *file_name_; }

 private:
  friend class LocatedJsonBuilder;
  std::unique_ptr<const std::string> file_name_;  // stable address for the values
  LocatedValue root_;
};

// Arrays and objects nest at most this deep (a scene needs 5 levels). Deeper input is
// refused where the first level too many opens, so that no input can exhaust the stack
// (the tree's destructor recurses once per level).
inline constexpr int kMaxJsonNesting = 256;

// Parses `text`. Malformed JSON, nesting beyond kMaxJsonNesting and duplicate keys in one
// object throw InputError("file_name:line:col: error: <what is wrong>").
LocatedJson ParseLocatedJson(std::string_view text, const std::string& file_name);

// ---- Checked access, for interpreting a document against a schema ---------------------
// `what` names the value in messages and is used verbatim, e.g. "\"radius\"" or
// "\"center\"[1]"; Quoted() makes the usual form.

std::string Quoted(std::string_view key);
// Shortest text that reads back as the same double, e.g. "-1", "0.25", "1e+39".
std::string FormatNumber(double number);

double ExpectNumber(const LocatedValue& value, std::string_view what);
const std::string& ExpectString(const LocatedValue& value, std::string_view what);
bool ExpectBoolean(const LocatedValue& value, std::string_view what);
const std::vector<LocatedValue>& ExpectArray(const LocatedValue& value, std::string_view what);
void ExpectObject(const LocatedValue& value, std::string_view what);

// The candidate closest to `word` if it is plausibly a typo of it (small edit distance,
// ignoring case), else "".
std::string_view ClosestMatch(std::string_view word,
                              const std::vector<std::string_view>& candidates);
// " (did you mean "x"?)" or " (expected one of "a", "b")" to finish an error message.
std::string SuggestionSuffix(std::string_view word,
                             const std::vector<std::string_view>& candidates);

// A JSON object checked against the keys a schema allows: the constructor rejects any other
// key (at the key's location, with a did-you-mean). `context` names the object in messages:
//   unknown key "radus" in sphere (did you mean "radius"?)
//   sphere is missing required key "radius"
class CheckedObject {
 public:
  // `value` must be an object (see ExpectObject).
  CheckedObject(const LocatedValue& value, std::string context,
                std::vector<std::string_view> allowed_keys);

  const LocatedValue& value() const { return value_; }
  const std::string& context() const { return context_; }
  // Throws "<context> is missing required key "<key>"" at the object's location.
  const LocatedValue& Required(std::string_view key) const;
  const LocatedValue* Optional(std::string_view key) const { return value_.Find(key); }
  [[noreturn]] void Fail(const std::string& message) const { value_.Fail(message); }

 private:
  const LocatedValue& value_;
  std::string context_;
};

}  // namespace adaptrace
