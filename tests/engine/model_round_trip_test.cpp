// Property tests of the model text: generated models (every field at a random value of its
// kind and range, strings of every kind of character, new ligaments and contact pairs, imported
// geometry with odd names and sources) format, parse back and format again to the same text and
// the same values; fuzzed model texts either parse and round-trip or give an InputError.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "engine/common/input_error.hpp"
#include "engine/common/toml_reader.hpp"
#include "engine/model/model_config.hpp"

namespace tkasim {
namespace {

class ModelGenerator {
 public:
  explicit ModelGenerator(unsigned seed) : random_(seed) {}

  std::string text() {
    static const std::vector<std::string> pieces = {
        "a",    "Z",      "0",    " ",       "\t",
        "\n",   "\r",     "\"",   "\\",      "'",
        "#",    "[",      "]",    "=",       ".",
        "\x01", "\x1b",   "\x7f", "é",       "✓",
        "😀",    "\"\"\"", "\\n",  "\\u0041", "\"]\n[geometry.clouds.\"x\"]"};
    std::string out;
    for (int n = uniform(0, 10); n > 0; --n) out += pieces[uniform(0, pieces.size() - 1)];
    return out;
  }
  std::string name() {
    static const std::string chars =
        "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-";
    std::string out;
    for (int n = uniform(1, 8); n > 0; --n) out += chars[uniform(0, chars.size() - 1)];
    return out;
  }
  double number(double lo, double hi) {
    lo = std::max(lo, -1e6);
    hi = std::min(hi, 1e6);
    switch (uniform(0, 4)) {
      case 0:
        return lo;
      case 1:
        return hi;
      case 2:
        return std::clamp(std::round(std::uniform_real_distribution<double>(lo, hi)(random_)), lo,
                          hi);
      default:
        return std::uniform_real_distribution<double>(lo, hi)(random_);
    }
  }
  Vec3mm vec() { return {number(-1e3, 1e3), number(-1e3, 1e3), number(-1e3, 1e3)}; }
  bool coin() { return uniform(0, 1) == 1; }
  int uniform(std::size_t lo, std::size_t hi) {
    return static_cast<int>(std::uniform_int_distribution<std::size_t>(lo, hi)(random_));
  }

  ModelConfig model() {
    ModelConfig m = defaultModelConfig(coin() ? "ps" : "pcr");
    for (int n = uniform(0, 2); n > 0; --n) m.ligaments.try_emplace(name());
    for (int n = uniform(0, 2); n > 0; --n) m.contact.try_emplace(name());
    for (const std::string& key : listModelKeys(m)) {
      if (key == "ligament_set") continue;  // chooses the default ligaments when a model is read
      const FieldInfo& f = *findModelField(key);
      switch (f.kind) {
        case FieldKind::Number:
          setModelValue(m, key, number(f.min, f.max));
          break;
        case FieldKind::Integer:
          setModelValue(m, key,
                        uniform(static_cast<std::size_t>(f.min), static_cast<std::size_t>(f.max)));
          break;
        case FieldKind::Boolean:
          setModelValue(m, key, coin());
          break;
        case FieldKind::Text:
          setModelValue(
              m, key,
              f.choices.empty() ? text() + "x" : f.choices[uniform(0, f.choices.size() - 1)]);
          break;
        case FieldKind::Vector3:
          setModelValue(m, key, vec());
          break;
        case FieldKind::Bundles: {
          std::vector<BundleParams> bundles(uniform(1, 3));
          for (BundleParams& b : bundles) b = {vec(), vec(), number(0, 1e7)};
          setModelValue(m, key, bundles);
          break;
        }
      }
    }
    for (auto& [name, ligament] : m.ligaments) {  // what validateModelConfig demands
      if (ligament.origin_body == ligament.insertion_body) ligament.insertion_body = "tibia";
      if (ligament.origin_body == ligament.insertion_body) ligament.origin_body = "femur";
    }
    for (HillMuscleParams* h :
         {&m.muscles.bflh, &m.muscles.bfsh, &m.muscles.semimem, &m.muscles.semiten}) {
      if (!(h->max_isometric_force_N > 0)) h->max_isometric_force_N = 1;
      if (!(h->optimal_fiber_length_mm > 0)) h->optimal_fiber_length_mm = 1;
      if (h->origin_mm == h->insertion_mm) h->insertion_mm[0] += 1;
    }
    ActivityParams& a = m.activity;
    if (a.kind == "deep_knee_bend" && !(a.end_flexion_deg > a.start_flexion_deg)) {
      a.start_flexion_deg = 5, a.end_flexion_deg = 120;
    }
    if (a.kind == "rise" && !(a.end_flexion_deg < a.start_flexion_deg)) {
      a.start_flexion_deg = 90, a.end_flexion_deg = 5;
    }
    if (a.tibia_axial == "free") a.solver = "dynamic";
    if (a.kind == "passive_flexion") {
      if (!(a.end_flexion_deg > a.start_flexion_deg))
        a.start_flexion_deg = 0, a.end_flexion_deg = 90;
      a.start_pose = "seated";
    }
    for (int n = uniform(0, 2); n > 0; --n) {
      ImportedSurface s;
      s.body = coin() ? "insert" : "femur";
      s.origin_mm = vec();
      s.rotation_deg = vec();
      s.degree = 2;
      s.centre_mm = {number(-10, 10), number(-10, 10)};
      s.scale_mm = {number(1, 30), number(1, 30)};
      for (int k = 0; k < 6; ++k) s.coefficients_mm.push_back(number(-5, 5));
      const double w = number(5, 30);
      s.hull_mm = {{-w, -w}, {w, -w}, {w, w}, {-w, w}};
      s.source = text();
      m.geometry.surfaces[text() + name()] = s;
    }
    for (int n = uniform(0, 2); n > 0; --n) {
      ImportedCloud c;
      c.body = "patella";
      for (int k = uniform(1, 5); k > 0; --k) {
        c.points_mm.push_back(vec());
        c.areas_mm2.push_back(number(0.01, 10));
      }
      c.source = text();
      m.geometry.clouds[text() + name()] = c;
    }
    return m;
  }

 private:
  std::mt19937 random_;
};

void expectSameValues(const ModelConfig& a, const ModelConfig& b) {
  const std::vector<std::string> keys = listModelKeys(a), other = listModelKeys(b);
  for (std::size_t i = 0; i < std::min(keys.size(), other.size()); ++i) {
    ASSERT_EQ(keys[i], other[i]) << i;
  }
  ASSERT_EQ(keys.size(), other.size());
  for (const std::string& key : keys)
    ASSERT_EQ(getModelValue(a, key), getModelValue(b, key)) << key;
  ASSERT_EQ(a.geometry.surfaces.size(), b.geometry.surfaces.size());
  ASSERT_EQ(a.geometry.clouds.size(), b.geometry.clouds.size());
  for (const auto& [name, s] : a.geometry.surfaces) {
    ASSERT_EQ(b.geometry.surfaces.count(name), 1u) << name;
    const ImportedSurface& t = b.geometry.surfaces.at(name);
    EXPECT_EQ(s.source, t.source);
    EXPECT_EQ(s.coefficients_mm, t.coefficients_mm);
    EXPECT_EQ(s.hull_mm, t.hull_mm);
    EXPECT_EQ(s.origin_mm, t.origin_mm);
  }
  for (const auto& [name, c] : a.geometry.clouds) {
    ASSERT_EQ(b.geometry.clouds.count(name), 1u) << name;
    EXPECT_EQ(c.source, b.geometry.clouds.at(name).source);
    EXPECT_EQ(c.points_mm, b.geometry.clouds.at(name).points_mm);
    EXPECT_EQ(c.areas_mm2, b.geometry.clouds.at(name).areas_mm2);
  }
}

TEST(ModelRoundTrip, GeneratedModelsFormatParseAndFormatToTheSameText) {
  for (unsigned seed = 1; seed <= 150; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    ModelGenerator generate(seed);
    const ModelConfig model = generate.model();
    const std::string text = formatModelToml(model, false);
    ModelConfig parsed;
    ASSERT_NO_THROW(parsed = parseModelText(text, "generated.toml")) << text;
    expectSameValues(model, parsed);
    ASSERT_EQ(formatModelToml(parsed, false), text);
    ModelConfig commented;
    ASSERT_NO_THROW(commented = parseModelText(formatModelToml(model, true), "commented.toml"));
    ASSERT_EQ(formatModelToml(commented, false), text);
  }
}

// A source string that closes its quote and opens a section stays a string (issue 19, 5).
TEST(ModelRoundTrip, AStringCannotInjectASection) {
  ModelConfig m = defaultModelConfig();
  ImportedCloud cloud;
  cloud.body = "femur";
  cloud.points_mm = {{0, 0, 0}};
  cloud.areas_mm2 = {1};
  cloud.source =
      "x\"\n[geometry.clouds.\"evil\"]\nbody = \"femur\"\npoints_mm = [[1.0, 2.0, 3.0]]\n"
      "areas_mm2 = [1.0]\n#";
  m.geometry.clouds["femur.medial_condyle"] = cloud;
  m.name = "line one\nline two \"quoted\" \\ back";
  const ModelConfig parsed = parseModelText(formatModelToml(m, false), "injected.toml");
  ASSERT_EQ(parsed.geometry.clouds.size(), 1u);
  EXPECT_EQ(parsed.geometry.clouds.at("femur.medial_condyle").source, cloud.source);
  EXPECT_EQ(parsed.name, m.name);
}

// Mutated model texts: an InputError, or a model whose text round-trips. Never anything else.
TEST(ModelRoundTrip, FuzzedTextsParseOrFailWithAnInputError) {
  std::mt19937 random(99);
  ModelGenerator generate(5);
  const std::string base = formatModelToml(generate.model(), false);
  const std::vector<std::string> keys = listModelKeys(defaultModelConfig("pcr"));
  const std::vector<std::string> values = {"1",
                                           "-3.5",
                                           "1e400",
                                           "nan",
                                           "\"x\"",
                                           "true",
                                           "[1, 2]",
                                           "[]",
                                           "{}",
                                           "\"\\n\"",
                                           "1979-05-27",
                                           "[[1, 2, 3]]",
                                           "999999999999999999999"};
  std::size_t parsed = 0, rejected = 0;
  for (int i = 0; i < 400; ++i) {
    std::vector<std::string> lines;
    std::istringstream in(base);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    for (int m = std::uniform_int_distribution<int>(1, 4)(random); m > 0; --m) {
      const std::size_t at =
          std::uniform_int_distribution<std::size_t>(0, lines.size() - 1)(random);
      switch (std::uniform_int_distribution<int>(0, 3)(random)) {
        case 0:
          lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(at));
          break;
        case 1: {
          const std::string& key =
              keys[std::uniform_int_distribution<std::size_t>(0, keys.size() - 1)(random)];
          lines.insert(
              lines.begin() + static_cast<std::ptrdiff_t>(at),
              "\"" + key + "\" = " +
                  values[std::uniform_int_distribution<std::size_t>(0, values.size() - 1)(random)]);
          break;
        }
        case 2:
          if (!lines[at].empty()) {
            lines[at][std::uniform_int_distribution<std::size_t>(0, lines[at].size() - 1)(random)] =
                "\"=[]#.\\x0"[std::uniform_int_distribution<int>(0, 8)(random)];
          }
          break;
        default:
          lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(at), lines[at]);
          break;
      }
    }
    std::string text;
    for (const std::string& line : lines) text += line + "\n";
    try {
      const ModelConfig model = parseModelText(text, "fuzzed.toml");
      const std::string again = formatModelToml(model, false);
      ASSERT_EQ(formatModelToml(parseModelText(again, "again.toml"), false), again) << text;
      ++parsed;
    } catch (const InputError& error) {
      ASSERT_FALSE(error.file().empty()) << error.what();
      ++rejected;
    }
  }
  EXPECT_GT(parsed, 0u);
  EXPECT_GT(rejected, 0u);
}

}  // namespace
}  // namespace tkasim
