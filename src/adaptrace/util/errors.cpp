#include <adaptrace/util/errors.h>
#include <fmt/format.h>

namespace adaptrace {

std::string FormatLocation(const SourceLocation& where) {
  if (where.line <= 0) return where.file;
  if (where.column <= 0) return fmt::format("{}:{}", where.file, where.line);
  return fmt::format("{}:{}:{}", where.file, where.line, where.column);
}

}  // namespace adaptrace
