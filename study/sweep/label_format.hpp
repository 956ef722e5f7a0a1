// Label formats of study files: text with placeholders, e.g. "pivot {design.insert.pivot_ml_mm:+g}
// mm". A placeholder is {NAME} or {NAME:SPEC}; {{ and }} stand for literal braces. SPEC formats a
// number: an optional '+' (always show the sign), an optional precision '.N' (N <= 17) and an
// optional type 'f' (fixed), 'e' (exponent) or 'g' (general, the default with a precision).
// Without SPEC a number is written in its shortest exact form.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

namespace tkasim::study {

class LabelFormat {
 public:
  // Throws InputError(message) for an unclosed brace, an empty name or a bad SPEC.
  explicit LabelFormat(std::string_view format);

  // Names used by the placeholders, in order (repeats kept).
  std::vector<std::string> listNames() const;
  // The label: lookup(name) gives each placeholder's value (text, or a number node).
  // Throws InputError(message) when a SPEC is applied to something that is not a number.
  std::string format(const std::function<const toml::node&(const std::string&)>& lookup) const;

 private:
  struct Piece {
    bool is_placeholder = false;
    std::string text;  // literal text, or the placeholder's name
    std::string spec;
  };
  std::vector<Piece> pieces_;
};

// A number formatted with a SPEC as above ("" gives the shortest exact form).
std::string formatNumber(double value, std::string_view spec);

}  // namespace tkasim::study
