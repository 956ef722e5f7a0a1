#include "study/cli/cli_support.hpp"

#include <cstdio>
#include <fstream>
#include <iterator>

#include "engine/common/input_error.hpp"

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

std::string readCommandLine() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string line;
  for (const char c : raw) line += c == '\0' ? ' ' : c;
  while (!line.empty() && line.back() == ' ') line.pop_back();
  return line;
}

}  // namespace tkasim::study::cli
