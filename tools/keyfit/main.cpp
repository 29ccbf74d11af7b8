// keyfit: clean motion capture and reduce it to editable key frames.
#include <fmt/format.h>

#include <vector>

#include "cli.h"

int main(int argc, char** argv) {
  using namespace keyfit::cli;
  CLI::App app{
      "keyfit: removes jitter from motion capture and reduces it to a few editable key "
      "frames with tangents.",
      "keyfit"};
  app.set_version_flag("--version", std::string("keyfit ") + KEYFIT_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);

  std::vector<Command> commands;
  commands.push_back(add_info_command(app));
  commands.push_back(add_convert_command(app));
  commands.push_back(add_sample_command(app));
  commands.push_back(add_reduce_command(app));
  commands.push_back(add_compare_command(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string command;
    for (const Command& c : commands) {
      if (c.app->parsed()) command = c.app->get_name();
    }
    // "A subcommand is required" would hide the word that was wrong: name it.
    if (const std::vector<std::string> rest = app.remaining(); command.empty() && !rest.empty()) {
      const bool option = rest.front().starts_with('-');
      return report_usage_error(
          fmt::format("unknown {} '{}'", option ? "option" : "command", rest.front()), "");
    }
    return report_usage_error(e.what(), command);
  }

  for (const Command& c : commands) {
    if (c.app->parsed()) {
      try {
        return c.run();
      } catch (const std::exception& e) {
        // Only reached through a bug or resource exhaustion: never crash without a word.
        return report_failure(keyfit::Error{fmt::format("internal error: {}", e.what())});
      }
    }
  }
  return report_usage_error("no command given", "");
}
