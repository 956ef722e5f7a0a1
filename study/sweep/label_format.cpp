#include "study/sweep/label_format.hpp"

#include <cctype>
#include <cstdio>

#include "engine/common/input_error.hpp"
#include "study/sweep/toml_util.hpp"

namespace tkasim::study {
namespace {

// Checks SPEC and returns the printf conversion for it ("" for the shortest form).
std::string toPrintfConversion(std::string_view spec) {
  std::size_t at = 0;
  std::string conversion = "%";
  if (at < spec.size() && spec[at] == '+') {
    conversion += '+';
    ++at;
  }
  bool has_precision = false;
  if (at < spec.size() && spec[at] == '.') {
    ++at;
    const std::size_t digits_begin = at;
    while (at < spec.size() && std::isdigit(static_cast<unsigned char>(spec[at]))) ++at;
    const std::string_view digits = spec.substr(digits_begin, at - digits_begin);
    if (digits.empty() || digits.size() > 2 || std::stoi(std::string(digits)) > 17) {
      throw InputError("label format: precision in '{...:" + std::string(spec) +
                       "}' must be .0 to .17");
    }
    conversion += '.';
    conversion += digits;
    has_precision = true;
  }
  char type = has_precision ? 'g' : '\0';
  if (at < spec.size() && (spec[at] == 'f' || spec[at] == 'e' || spec[at] == 'g')) {
    type = spec[at];
    ++at;
  }
  if (at != spec.size()) {
    throw InputError("label format: '" + std::string(spec) +
                     "' is no number format (use e.g. .1f, +g, .3e)");
  }
  if (type == '\0') return conversion == "%+" ? "%+" : "";
  return conversion + type;
}

}  // namespace

std::string formatNumber(double value, std::string_view spec) {
  const std::string conversion = toPrintfConversion(spec);
  if (conversion.empty()) return formatShortest(value);
  if (conversion == "%+") {
    std::string text = formatShortest(value);
    if (value >= 0) text.insert(text.begin(), '+');
    return text;
  }
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, conversion.c_str(), value);
  return buffer;
}

LabelFormat::LabelFormat(std::string_view format) {
  std::string literal;
  for (std::size_t at = 0; at < format.size(); ++at) {
    const char c = format[at];
    if ((c == '{' || c == '}') && at + 1 < format.size() && format[at + 1] == c) {
      literal += c;
      ++at;
      continue;
    }
    if (c == '}') throw InputError("label format: '}' without '{' (write }} for a brace)");
    if (c != '{') {
      literal += c;
      continue;
    }
    const std::size_t close = format.find('}', at);
    if (close == std::string_view::npos) {
      throw InputError("label format: '{' without '}' (write {{ for a brace)");
    }
    const std::string_view inside = format.substr(at + 1, close - at - 1);
    const std::size_t colon = inside.find(':');
    Piece placeholder{true, std::string(inside.substr(0, colon)),
                      colon == std::string_view::npos ? "" : std::string(inside.substr(colon + 1))};
    if (placeholder.text.empty()) throw InputError("label format: empty placeholder {}");
    toPrintfConversion(placeholder.spec);  // checks it
    if (!literal.empty()) pieces_.push_back({false, std::move(literal), ""});
    literal.clear();
    pieces_.push_back(std::move(placeholder));
    at = close;
  }
  if (!literal.empty()) pieces_.push_back({false, std::move(literal), ""});
}

std::vector<std::string> LabelFormat::listNames() const {
  std::vector<std::string> names;
  for (const Piece& piece : pieces_) {
    if (piece.is_placeholder) names.push_back(piece.text);
  }
  return names;
}

std::string LabelFormat::format(
    const std::function<const toml::node&(const std::string&)>& lookup) const {
  std::string label;
  for (const Piece& piece : pieces_) {
    if (!piece.is_placeholder) {
      label += piece.text;
      continue;
    }
    const toml::node& value = lookup(piece.text);
    if (isNumber(value)) {
      label += formatNumber(toDouble(value), piece.spec);
    } else if (piece.spec.empty()) {
      label += formatPlainValue(value);
    } else {
      throw InputError("label format: {" + piece.text + ":" + piece.spec +
                       "} formats a number, but the value is " + formatTomlValue(value));
    }
  }
  return label;
}

}  // namespace tkasim::study
