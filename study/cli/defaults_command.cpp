#include "study/cli/defaults_command.hpp"

#include <cstdio>

#include "engine/model/model_config.hpp"
#include "study/cli/cli_support.hpp"

namespace tkasim::study::cli {

void addDefaultsCommand(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "defaults", "Print the complete default model (every parameter, unit and range) as TOML");
  command->callback([] {
    runCommand([] {
      std::fputs(formatModelToml(defaultModelConfig(), true).c_str(), stdout);
      return 0;
    });
  });
}

}  // namespace tkasim::study::cli
