#include "study/cli/cli_support.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "engine/common/input_error.hpp"
#include "engine/model/knee_model.hpp"
#include "engine/sim/output_channels.hpp"

namespace tkasim::study::cli {

void runCommand(const std::function<int()>& body) {
  int code = 0;
  try {
    code = body();
  } catch (const InputError& error) {
    std::fprintf(stderr, "tkasim: error: %s\n", error.what());
    code = kExitError;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "tkasim: error: %s\n", error.what());
    code = kExitError;
  }
  std::fflush(stdout);
  if (code != 0) throw CLI::RuntimeError(code);
}

CLI::Option* addThreadsOption(CLI::App* command, int& threads, const std::string& description) {
  return command->add_option("--threads", threads, description)
      ->check(
          CLI::Range(1, kMaxThreads, "a thread count from 1 to " + std::to_string(kMaxThreads)));
}

std::filesystem::path makeDefaultOutput(const std::string& name) {
  return std::filesystem::path("results") / (name + ".h5");
}

void createParentFolder(const std::filesystem::path& output) {
  const std::filesystem::path folder = output.parent_path();
  if (folder.empty() || std::filesystem::is_directory(folder)) return;
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) {
    throw InputError("cannot create the folder '" + folder.string() + "': " + error.message());
  }
}

std::filesystem::path prepareOutputFile(const std::string& given, const std::string& name,
                                        bool continuing, bool overwrite,
                                        const std::string& resume_effect) {
  const std::filesystem::path output =
      given.empty() ? makeDefaultOutput(name) : std::filesystem::path(given);
  if (std::filesystem::exists(output) && !continuing && !overwrite) {
    throw InputError(output.string() + " exists: pass --resume to " + resume_effect +
                     ", or --overwrite to start afresh");
  }
  createParentFolder(output);
  return output;
}

void requireModestOutput(const std::vector<ResolvedCase>& cases, const std::string& source,
                         bool allowed) {
  if (allowed) return;
  // The case with the most samples; its model gives the channel count (ligament and contact
  // sets may differ between cases, so every case with that many samples is counted).
  double most_samples = 0;
  for (const ResolvedCase& c : cases) {
    if (!c.config) continue;
    const ActivityParams& a = c.config->activity;
    most_samples =
        std::max(most_samples, (a.settle_s + a.duration_s) * c.config->output.sample_rate_Hz + 1);
  }
  for (const ResolvedCase& c : cases) {
    if (!c.config) continue;
    const ActivityParams& a = c.config->activity;
    const double samples = (a.settle_s + a.duration_s) * c.config->output.sample_rate_Hz + 1;
    if (samples < most_samples) continue;
    const double channels =
        static_cast<double>(listOutputChannels(KneeModel::build(*c.config)).size());
    const double bytes = samples * channels * 8;
    if (bytes > kMaxCaseOutputBytes) {
      char text[256];
      std::snprintf(text, sizeof text,
                    "case %s would write %.0f samples of %.0f channels, %.2g GB (more than "
                    "%.2g GB): lower output.sample_rate_Hz or the duration, or pass "
                    "--large-output",
                    c.spec.id.c_str(), samples, channels, bytes / 1e9, kMaxCaseOutputBytes / 1e9);
      throw InputError(text, source);
    }
    return;  // one model of the largest sample count is enough
  }
}

std::string readCommandLine() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string line;
  for (const char c : raw) line += c == '\0' ? ' ' : c;
  while (!line.empty() && line.back() == ' ') line.pop_back();
  return line;
}

}  // namespace tkasim::study::cli
