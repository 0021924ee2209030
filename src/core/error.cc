#include <railopt/core/error.h>

namespace railopt {

std::string SourceLocation::ToString() const {
  if (file.empty()) return "";
  if (line > 0) return file + ":" + std::to_string(line);
  return file;
}

namespace {
std::string Compose(const SourceLocation& where, const std::string& key,
                    const std::string& message) {
  std::string text;
  const std::string place = where.ToString();
  if (!place.empty()) text += place + ": ";
  if (!key.empty()) text += "key '" + key + "': ";
  return text + message;
}
}  // namespace

UserError::UserError(const SourceLocation& where, const std::string& key,
                     const std::string& message)
    : std::runtime_error(Compose(where, key, message)),
      where_(where),
      key_(key),
      message_(message) {}

UserError::UserError(const std::string& message) : std::runtime_error(message), message_(message) {}

void InternalCheckFailed(const char* condition, const char* file, int line,
                         const std::string& message) {
  std::fprintf(stderr, "railopt internal error: %s:%d: check '%s' failed: %s\n", file, line,
               condition, message.c_str());
  std::abort();
}

}  // namespace railopt
