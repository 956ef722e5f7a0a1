#include "engine/common/input_error.hpp"

#include <sstream>

namespace tkasim {
namespace {
std::string formatInputError(const std::string& message, const std::string& file, int line,
                             const std::string& key) {
  std::ostringstream out;
  if (!file.empty()) {
    out << file;
    if (line > 0) out << ':' << line;
    out << ": ";
  }
  if (!key.empty()) out << "key '" << key << "': ";
  out << message;
  return out.str();
}
}  // namespace

InputError::InputError(std::string message, std::string file, int line, std::string key)
    : std::runtime_error(formatInputError(message, file, line, key)),
      message_(std::move(message)),
      file_(std::move(file)),
      key_(std::move(key)),
      line_(line) {}

void failDemand(const char* condition, const char* file, int line) {
  std::ostringstream out;
  out << "internal error (a bug in tkasim): " << condition << " failed at " << file << ':' << line;
  throw std::logic_error(out.str());
}

}  // namespace tkasim
