#include <adaptrace/util/located_json.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <unordered_set>

namespace adaptrace {

namespace {

using Json = nlohmann::json;

bool IsJsonWhitespace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool IsUtf8Continuation(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

// Walks the text the parser has already accepted, token by token, keeping line and column.
// nlohmann's SAX callbacks arrive in source order right after each token, and the only
// tokens without a callback are ',' and ':', so skipping those and whitespace always lands
// on the start of the token being reported. (That is simpler and more exact than deriving
// positions from the lexer's read count, which includes look-ahead.)
class TokenCursor {
 public:
  explicit TokenCursor(std::string_view text) : text_(text) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") offset_ = 3;  // nlohmann skips a BOM too
  }

  size_t offset() const { return offset_; }
  TextPosition position() const { return {line_, column_}; }
  bool AtEnd() const { return offset_ >= text_.size(); }
  char Peek() const { return AtEnd() ? '\0' : text_[offset_]; }

  void Advance(size_t bytes) {
    const size_t end = std::min(text_.size(), offset_ + bytes);
    for (; offset_ < end; ++offset_) {
      const char c = text_[offset_];
      if (c == '\n') {
        ++line_;
        column_ = 1;
      } else if (!IsUtf8Continuation(c)) {
        ++column_;
      }
    }
  }
  void AdvanceTo(size_t offset) {
    if (offset > offset_) Advance(offset - offset_);
  }
  void SkipWhitespace() {
    size_t end = offset_;
    while (end < text_.size() && IsJsonWhitespace(text_[end])) ++end;
    AdvanceTo(end);
  }
  // Moves to the next token that has a callback and returns where it starts.
  TextPosition StartOfNextValueToken() {
    SkipWhitespace();
    while (Peek() == ',' || Peek() == ':') {
      Advance(1);
      SkipWhitespace();
    }
    return position();
  }
  // The cursor is on the first character of a token the parser accepted.
  void SkipString() {
    size_t end = offset_ + 1;
    while (end < text_.size() && text_[end] != '"') end += text_[end] == '\\' ? 2 : 1;
    AdvanceTo(end + 1);
  }
  // Exactly the JSON number grammar: "01" is two tokens, so stopping early matters.
  void SkipNumber() {
    size_t end = offset_;
    const auto digits = [&] {
      while (end < text_.size() && std::isdigit(static_cast<unsigned char>(text_[end]))) ++end;
    };
    if (end < text_.size() && text_[end] == '-') ++end;
    if (end < text_.size() && text_[end] == '0') {
      ++end;
    } else {
      digits();
    }
    if (end + 1 < text_.size() && text_[end] == '.') {
      ++end;
      digits();
    }
    if (end < text_.size() && (text_[end] == 'e' || text_[end] == 'E')) {
      ++end;
      if (end < text_.size() && (text_[end] == '+' || text_[end] == '-')) ++end;
      digits();
    }
    AdvanceTo(end);
  }
  // A run of characters up to the next delimiter, to quote an invalid literal.
  std::string_view Word() const {
    size_t end = offset_;
    while (end < text_.size() && end - offset_ < 24 && !IsJsonWhitespace(text_[end]) &&
           std::string_view(",:[]{}\"").find(text_[end]) == std::string_view::npos) {
      ++end;
    }
    return text_.substr(offset_, std::max<size_t>(end - offset_, AtEnd() ? 0 : 1));
  }

 private:
  std::string_view text_;
  size_t offset_ = 0;
  int line_ = 1;
  int column_ = 1;
};

struct ParseFailure {
  TextPosition where;
  std::string message;
};

// nlohmann's message parts: "syntax error while parsing <context> - <head>; last read:
// '<token>'; expected <expected>", with "last read" and "expected" both optional.
struct NlohmannSyntaxError {
  std::string context;
  std::string head;
  std::string expected;
};

std::optional<NlohmannSyntaxError> SplitNlohmannMessage(const std::string& what) {
  constexpr std::string_view kIntro = "syntax error while parsing ";
  const size_t intro = what.find(kIntro);
  if (intro == std::string::npos) return std::nullopt;
  const size_t dash = what.find(" - ", intro);
  if (dash == std::string::npos) return std::nullopt;
  NlohmannSyntaxError parts;
  parts.context = what.substr(intro + kIntro.size(), dash - intro - kIntro.size());
  std::string detail = what.substr(dash + 3);
  constexpr std::string_view kLastRead = "; last read: '";
  const size_t last_read = detail.find(kLastRead);
  if (last_read != std::string::npos) {
    const size_t expected_after = detail.find("'; expected ", last_read + kLastRead.size());
    if (expected_after != std::string::npos) parts.expected = detail.substr(expected_after + 12);
    detail.resize(last_read);
  }
  const size_t expected = detail.find("; expected ");
  if (expected != std::string::npos) {
    if (parts.expected.empty()) parts.expected = detail.substr(expected + 11);
    if (detail.starts_with("unexpected ")) detail.resize(expected);
  }
  parts.head = detail;
  return parts;
}

std::string DescribeUnexpectedToken(std::string_view nlohmann_name) {
  if (nlohmann_name == "end of input") return "end of file";
  if (nlohmann_name == "string literal") return "string";
  if (nlohmann_name == "number literal") return "number";
  if (nlohmann_name == "true literal") return "'true'";
  if (nlohmann_name == "false literal") return "'false'";
  if (nlohmann_name == "null literal") return "'null'";
  return std::string(nlohmann_name);  // already quoted punctuation, e.g. '}'
}

// What the grammar wanted where it failed, in the user's terms.
std::string DescribeExpectation(const NlohmannSyntaxError& parts) {
  if (parts.expected == "end of input") return "expected end of file after the JSON value";
  if (parts.context == "object key") return "expected a key in double quotes";
  if (parts.context == "object separator") return "expected ':' after the key";
  if (parts.context == "object") return "expected ',' or '}'";
  if (parts.context == "array") return "expected ',' or ']'";
  return "expected a value";
}

std::string DescribeInvalidLiteral(std::string_view word, const NlohmannSyntaxError& parts) {
  if (word.starts_with("/")) return "comments are not allowed in JSON";
  if (word.starts_with("'")) return "strings must be in double quotes in JSON";
  if (word.empty()) return "unexpected end of file, " + DescribeExpectation(parts);
  const std::string quoted = fmt::format("'{}'", word);
  if (parts.expected == "end of input") return "unexpected " + quoted + " after the JSON value";
  if (word == "NaN" || word == "Infinity" || word == "nan" || word == "inf") {
    return "invalid value " + quoted + " (JSON has no NaN or infinity)";
  }
  return "invalid value " + quoted +
         " (expected a number, a string in double quotes, true, false, null, [ or {)";
}

class DuplicateKeyTracker {
 public:
  // False if the innermost open object already has `key`.
  bool Insert(const std::string& key) { return open_objects_.back().insert(key).second; }
  void OpenObject() { open_objects_.emplace_back(); }
  void CloseObject() { open_objects_.pop_back(); }

 private:
  std::vector<std::unordered_set<std::string>> open_objects_;
};

}  // namespace

// nlohmann SAX handler that builds the LocatedValue tree, like json_sax_dom_parser does for
// nlohmann::json. Parents stay at fixed addresses while their children are added: only
// the innermost open container grows.
class LocatedJsonBuilder {
 public:
  LocatedJsonBuilder(std::string_view text, const std::string& file_name, LocatedJson& document)
      : cursor_(text), document_(document) {
    document_.file_name_ = std::make_unique<const std::string>(file_name);
  }

  bool null() { return AddNull(); }
  bool boolean(bool value) {
    AddValue(value);
    cursor_.Advance(value ? 4 : 5);
    return true;
  }
  bool number_integer(Json::number_integer_t value) { return AddNumber(double(value)); }
  bool number_unsigned(Json::number_unsigned_t value) { return AddNumber(double(value)); }
  bool number_float(Json::number_float_t value, const Json::string_t&) { return AddNumber(value); }
  bool string(Json::string_t& value) {
    AddValue(std::move(value));
    cursor_.SkipString();
    return true;
  }
  bool binary(Json::binary_t&) { return false; }  // JSON text has no binary values

  bool start_object(std::size_t) {
    if (TooDeep()) return false;
    open_.push_back(&AddValue(LocatedValue::Object()));
    duplicate_keys_.OpenObject();
    cursor_.Advance(1);
    return true;
  }
  bool key(Json::string_t& key) {
    const TextPosition where = cursor_.StartOfNextValueToken();
    LocatedValue& object = *open_.back();
    if (!duplicate_keys_.Insert(key)) {
      const LocatedMember& first = *object.FindMember(key);
      failure_ = ParseFailure{
          where, fmt::format("duplicate key {} (first defined at line {}, "
                             "column {})",
                             Quoted(key), first.key_position.line, first.key_position.column)};
      return false;
    }
    std::get<LocatedValue::Object>(object.data_)
        .push_back(LocatedMember{std::move(key), where, LocatedValue()});
    cursor_.SkipString();
    return true;
  }
  bool end_object() {
    duplicate_keys_.CloseObject();
    return EndContainer();
  }
  bool start_array(std::size_t) {
    if (TooDeep()) return false;
    open_.push_back(&AddValue(LocatedValue::Array()));
    cursor_.Advance(1);
    return true;
  }
  bool end_array() { return EndContainer(); }

  bool parse_error(std::size_t position, const std::string&, const Json::exception& error) {
    failure_ = DescribeParseError(position, error);
    return false;
  }

  const std::optional<ParseFailure>& failure() const { return failure_; }

 private:
  template <typename Data>
  LocatedValue& AddValue(Data&& data) {
    const TextPosition where = cursor_.StartOfNextValueToken();
    LocatedValue* added;
    if (open_.empty()) {
      added = &document_.root_;
    } else if (open_.back()->is_array()) {
      added = &std::get<LocatedValue::Array>(open_.back()->data_).emplace_back();
    } else {
      added = &std::get<LocatedValue::Object>(open_.back()->data_).back().value;  // from key()
    }
    added->data_ = std::forward<Data>(data);
    added->position_ = where;
    added->file_name_ = document_.file_name_.get();
    return *added;
  }
  // True (with the failure set) if one more array or object would nest deeper than the
  // limit. nlohmann parses without recursion, but destroying the tree recurses (and so
  // would any code walking it); the limit bounds both.
  bool TooDeep() {
    if (open_.size() < size_t(kMaxJsonNesting)) return false;
    failure_ = ParseFailure{
        cursor_.StartOfNextValueToken(),
        fmt::format("arrays and objects nested deeper than {} levels", kMaxJsonNesting)};
    return true;
  }
  bool AddNull() {
    AddValue(std::monostate());
    cursor_.Advance(4);
    return true;
  }
  bool AddNumber(double value) {
    AddValue(value);
    cursor_.SkipNumber();
    return true;
  }
  bool EndContainer() {
    cursor_.StartOfNextValueToken();
    cursor_.Advance(1);
    open_.pop_back();
    return true;
  }

  // `position` is nlohmann's count of bytes read when it failed, i.e. the end of the bad
  // token. Its start is the first token after the cursor that ends before that.
  ParseFailure DescribeParseError(size_t position, const Json::exception& error) {
    TokenCursor at = cursor_;
    at.SkipWhitespace();
    std::optional<TextPosition> skipped_comma;
    while ((at.Peek() == ',' || at.Peek() == ':') && at.offset() + 1 < position) {
      skipped_comma = at.Peek() == ',' ? std::optional(at.position()) : std::nullopt;
      at.Advance(1);
      at.SkipWhitespace();
    }
    if (error.id == 406) {  // out_of_range: a number too large for a double, e.g. 1e999
      return {at.position(), fmt::format("number {} is out of range", at.Word())};
    }
    const std::optional<NlohmannSyntaxError> parts = SplitNlohmannMessage(error.what());
    if (!parts) return {at.position(), error.what()};
    const std::string& head = parts->head;
    if (head.starts_with("unexpected ")) {
      const std::string token = DescribeUnexpectedToken(head.substr(11));
      if (skipped_comma && (token == "'}'" || token == "']'")) {
        return {*skipped_comma, "trailing comma before " + token + " is not allowed in JSON"};
      }
      return {at.position(), "unexpected " + token + ", " + DescribeExpectation(*parts)};
    }
    if (head == "invalid literal")
      return {at.position(), DescribeInvalidLiteral(at.Word(), *parts)};
    if (head.starts_with("invalid string: missing closing quote")) {
      return {at.position(), "unterminated string (missing closing '\"')"};
    }
    if (head.starts_with("invalid string")) {
      at.AdvanceTo(position - 1);  // point at the offending character itself
      return {at.position(), head};
    }
    if (head.starts_with("invalid number")) {
      std::string message = head;
      const size_t semicolon = message.find("; ");
      if (semicolon != std::string::npos) message.replace(semicolon, 2, ": ");
      return {at.position(), message};
    }
    return {at.position(), "syntax error: " + head};
  }

  TokenCursor cursor_;
  LocatedJson& document_;
  std::vector<LocatedValue*> open_;
  DuplicateKeyTracker duplicate_keys_;
  std::optional<ParseFailure> failure_;
};

// ---- LocatedValue ----------------------------------------------------------------------

std::string_view JsonKindName(JsonKind kind) {
  switch (kind) {
    case JsonKind::kNull:
      return "null";
    case JsonKind::kBoolean:
      return "boolean";
    case JsonKind::kNumber:
      return "number";
    case JsonKind::kString:
      return "string";
    case JsonKind::kArray:
      return "array";
    case JsonKind::kObject:
      return "object";
  }
  return "?";
}

bool LocatedValue::boolean() const { return std::get<bool>(data_); }
double LocatedValue::number() const { return std::get<double>(data_); }
const std::string& LocatedValue::string() const { return std::get<std::string>(data_); }
const std::vector<LocatedValue>& LocatedValue::elements() const { return std::get<Array>(data_); }
const std::vector<LocatedMember>& LocatedValue::members() const { return std::get<Object>(data_); }

const LocatedMember* LocatedValue::FindMember(std::string_view key) const {
  if (!is_object()) return nullptr;
  for (const LocatedMember& member : members()) {
    if (member.key == key) return &member;
  }
  return nullptr;
}

const LocatedValue* LocatedValue::Find(std::string_view key) const {
  const LocatedMember* member = FindMember(key);
  return member ? &member->value : nullptr;
}

SourceLocation LocatedValue::Locate(TextPosition position) const {
  return SourceLocation{file_name_ ? *file_name_ : std::string(), position.line, position.column};
}

void LocatedValue::Fail(const std::string& message) const { throw InputError(location(), message); }

void LocatedMember::FailAtKey(const std::string& message) const {
  throw InputError(key_location(), message);
}

// ---- Parsing ---------------------------------------------------------------------------

LocatedJson ParseLocatedJson(std::string_view text, const std::string& file_name) {
  LocatedJson document;
  LocatedJsonBuilder builder(text, file_name, document);
  const bool ok = Json::sax_parse(text.begin(), text.end(), &builder);
  if (!ok || builder.failure()) {
    const ParseFailure failure =
        builder.failure().value_or(ParseFailure{TextPosition{}, "invalid JSON"});
    throw InputError(SourceLocation{file_name, failure.where.line, failure.where.column},
                     failure.message);
  }
  return document;
}

// ---- Checked access --------------------------------------------------------------------

std::string Quoted(std::string_view key) { return fmt::format("\"{}\"", key); }

std::string FormatNumber(double number) { return fmt::format("{}", number); }

namespace {
[[noreturn]] void FailWrongKind(const LocatedValue& value, std::string_view what,
                                std::string_view expected) {
  value.Fail(fmt::format("{} must be {}, got {}", what, expected, JsonKindName(value.kind())));
}
}  // namespace

double ExpectNumber(const LocatedValue& value, std::string_view what) {
  if (!value.is_number()) FailWrongKind(value, what, "a number");
  return value.number();
}

const std::string& ExpectString(const LocatedValue& value, std::string_view what) {
  if (!value.is_string()) FailWrongKind(value, what, "a string");
  return value.string();
}

bool ExpectBoolean(const LocatedValue& value, std::string_view what) {
  if (!value.is_boolean()) FailWrongKind(value, what, "true or false");
  return value.boolean();
}

const std::vector<LocatedValue>& ExpectArray(const LocatedValue& value, std::string_view what) {
  if (!value.is_array()) FailWrongKind(value, what, "an array");
  return value.elements();
}

void ExpectObject(const LocatedValue& value, std::string_view what) {
  if (!value.is_object()) FailWrongKind(value, what, "an object");
}

namespace {
// Optimal string alignment distance (Levenshtein plus adjacent transpositions), ignoring
// case: "radus", "raduis" and "Radius" are all one edit from "radius".
size_t TypoDistance(std::string_view a, std::string_view b) {
  const auto lower = [](char c) { return std::tolower(static_cast<unsigned char>(c)); };
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t substitution = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + substitution});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
          lower(a[i - 2]) == lower(b[j - 1])) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

size_t CommonPrefixLength(std::string_view a, std::string_view b) {
  size_t length = 0;
  while (length < a.size() && length < b.size() &&
         std::tolower(static_cast<unsigned char>(a[length])) ==
             std::tolower(static_cast<unsigned char>(b[length]))) {
    ++length;
  }
  return length;
}
}  // namespace

std::string_view ClosestMatch(std::string_view word,
                              const std::vector<std::string_view>& candidates) {
  std::string_view best;
  size_t best_distance = SIZE_MAX;
  for (std::string_view candidate : candidates) {
    const size_t distance = TypoDistance(word, candidate);
    // Longer words tolerate more typos; short ones only one, or "up" would match "x". A
    // long shared beginning also counts: "rotation" for "rotate", "translation".
    const size_t shorter = std::min(word.size(), candidate.size());
    const bool close = distance <= 1 + candidate.size() / 4 ||
                       (shorter >= 4 && CommonPrefixLength(word, candidate) >= shorter - 2);
    if (close && distance < best_distance) {
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
}

std::string SuggestionSuffix(std::string_view word,
                             const std::vector<std::string_view>& candidates) {
  if (candidates.empty()) return "";
  const std::string_view closest = ClosestMatch(word, candidates);
  if (!closest.empty()) return fmt::format(" (did you mean {}?)", Quoted(closest));
  std::string list;
  for (std::string_view candidate : candidates) {
    list += (list.empty() ? "" : ", ") + Quoted(candidate);
  }
  return fmt::format(" (expected one of {})", list);
}

CheckedObject::CheckedObject(const LocatedValue& value, std::string context,
                             std::vector<std::string_view> allowed_keys)
    : value_(value), context_(std::move(context)) {
  for (const LocatedMember& member : value_.members()) {
    if (std::find(allowed_keys.begin(), allowed_keys.end(), member.key) == allowed_keys.end()) {
      member.FailAtKey(fmt::format("unknown key {} in {}{}", Quoted(member.key), context_,
                                   SuggestionSuffix(member.key, allowed_keys)));
    }
  }
}

const LocatedValue& CheckedObject::Required(std::string_view key) const {
  const LocatedValue* found = value_.Find(key);
  if (!found) value_.Fail(fmt::format("{} is missing required key {}", context_, Quoted(key)));
  return *found;
}

}  // namespace adaptrace
