#include "common/program.hpp"

#include "common/closest_name.hpp"
#include "common/text_digits.hpp"
#include "pta_version.hpp"

#include <spdlog/cfg/env.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

namespace pta::program {
namespace {

/// The level for this process; a more verbose one than info also for the processes it starts (a harness's
/// children, through SPDLOG_LEVEL), whose logs are files: -q quietens the terminal, not the record of a run.
void use_level(spdlog::level::level_enum level) {
  spdlog::set_level(level);
  if (level >= spdlog::level::info) return;
  const auto name = spdlog::level::to_string_view(level);
  ::setenv("SPDLOG_LEVEL", std::string(name.data(), name.size()).c_str(), 1);
}

/// The words bash may complete after `app`'s name: its options' names, then its subcommands'.
std::string words_of(const CLI::App& app) {
  std::set<std::string> words;
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& name : option->get_lnames()) words.insert("--" + name);
    for (const std::string& name : option->get_snames()) words.insert("-" + name);
  }
  if (const CLI::App* parent = app.get_parent(); parent != nullptr)
    for (const CLI::Option* option : parent->get_options())
      for (const std::string& name : option->get_lnames()) words.insert("--" + name);
  std::string text;
  for (const std::string& word : words) text += (text.empty() ? "" : " ") + word;
  for (const CLI::App* sub : app.get_subcommands({})) text += " " + sub->get_name();
  return text;
}

} // namespace

std::string version() { return std::string(PTA_VERSION) + " (commit " + PTA_GIT_COMMIT + ")"; }

namespace {

/// The help's formatter: a number option's type is its range ("NUMBER in [0, 3600] s", from `within`), whatever C++
/// type holds it (the exact readers keep a number's text, so CLI11 would call it TEXT).
class NumberTypeFormatter : public CLI::Formatter {
public:
  std::string make_option_opts(const CLI::Option* option) const override {
    std::string text = CLI::Formatter::make_option_opts(option);
    if (const size_t range = text.find(":NUMBER in "); range != std::string::npos) {
      const size_t type = text.rfind(' ', range) + 1; // the type name starts after a space, or at 0
      text.erase(type, range + 1 - type);
    }
    return text;
  }
};

} // namespace

void set_up(CLI::App& app, const std::string& name) {
  app.formatter(std::make_shared<NumberTypeFormatter>());
  spdlog::set_default_logger(spdlog::stderr_color_mt(name));
  spdlog::cfg::load_env_levels(); // SPDLOG_LEVEL; an option below overrides it
  app.fallthrough();              // -v after a subcommand's name is still the program's
  app.footer(exit_codes_help);
  app.add_flag_callback(
      "--version",
      [name] {
        std::printf("%s %s\n", name.c_str(), version().c_str());
        throw CLI::Success();
      },
      "print the version and the git commit of this build, then exit");
  app.add_flag_callback(
      "-v,--verbose", [] { use_level(spdlog::level::debug); }, "log debug messages too");
  app.add_flag_callback(
      "-q,--quiet", [] { use_level(spdlog::level::warn); }, "log only warnings and errors");
  static const std::map<std::string, spdlog::level::level_enum> levels{
      {"trace", spdlog::level::trace}, {"debug", spdlog::level::debug}, {"info", spdlog::level::info},
      {"warn", spdlog::level::warn},   {"error", spdlog::level::err},   {"critical", spdlog::level::critical},
      {"off", spdlog::level::off}};
  app.add_option_function<std::string>(
         "--log-level", [](const std::string& level) { use_level(levels.at(level)); },
         "log messages of this level and above (default info, or SPDLOG_LEVEL)")
      ->check(CLI::IsMember(levels));
  app.add_flag_callback(
         "--bash-completion",
         [&app, name] {
           std::printf("%s", bash_completion(app, name).c_str());
           throw CLI::Success();
         },
         "print a bash completion script for this program, then exit")
      ->group(""); // not in --help: the build installs the script
}

std::string unknown_command(const CLI::App& app) {
  const std::vector<std::string> words = app.remaining();
  if (words.empty() || words.front().starts_with("-")) return {};
  std::vector<std::string> commands;
  for (const CLI::App* sub : app.get_subcommands({})) commands.push_back(sub->get_name());
  if (commands.empty()) return {};
  std::string text = "unknown command '" + words.front() + "'";
  if (const std::string closest = common::closest_name(words.front(), commands); !closest.empty())
    text += " (did you mean '" + closest + "'?)";
  text += "; the commands are:";
  for (size_t i = 0; i < commands.size(); ++i) text += (i == 0 ? " " : ", ") + commands[i];
  return text;
}

std::string bash_completion(const CLI::App& app, const std::string& name) {
  std::string function = "_";
  for (const char c : name) function += (c == '-' ? '_' : c);
  std::string text = "# bash completion for " + name + ", generated from its options (" + name +
                     " --bash-completion)\n" + function + "() {\n  local cur=${COMP_WORDS[COMP_CWORD]} sub= w\n" +
                     "  for w in \"${COMP_WORDS[@]:1:COMP_CWORD-1}\"; do\n    case $w in\n";
  const std::vector<const CLI::App*> subs = app.get_subcommands({});
  for (const CLI::App* sub : subs) text += "      " + sub->get_name() + ") sub=" + sub->get_name() + "; break ;;\n";
  text += "    esac\n  done\n  # a file or a value: bash's own completion (complete -o default)\n"
          "  [[ -n $sub && $cur != -* ]] && return\n  local words\n  case $sub in\n";
  for (const CLI::App* sub : subs) text += "    " + sub->get_name() + ") words=\"" + words_of(*sub) + "\" ;;\n";
  text += "    *) words=\"" + words_of(app) + "\" ;;\n  esac\n" +
          "  COMPREPLY=($(compgen -W \"$words\" -- \"$cur\"))\n}\ncomplete -o default -F " + function + " " + name +
          "\n";
  return text;
}

CLI::Validator within(double low, double high, const std::string& unit) {
  const std::string range =
      "[" + common::exact_text(low) + ", " + common::exact_text(high) + "]" + (unit.empty() ? "" : " " + unit);
  return CLI::Validator(
      [low, high, range](std::string& text) -> std::string {
        const std::optional<double> value = common::exact_number(text);
        if (!value) return "'" + text + "' is not a finite number (range " + range + ")";
        if (*value < low || *value > high) return text + " is outside " + range;
        return "";
      },
      "NUMBER in " + range);
}

} // namespace pta::program
