#include "common/program.hpp"

#include "common/closest_name.hpp"
#include "common/exit_codes.hpp"
#include "common/file_output.hpp"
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
  app.add_option_function<std::string>(
         "--man-pages",
         [&app, name](const std::string& folder) {
           common::write_file(folder + "/" + name + ".1", man_page(app, name, nullptr));
           for (const CLI::App* command : app.get_subcommands({}))
             common::write_file(folder + "/" + name + "-" + command->get_name() + ".1", man_page(app, name, command));
           throw CLI::Success();
         },
         "write the man pages of this program and each of its commands into this folder, then exit")
      ->group("");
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

namespace {

/// Text as troff reads it literally: backslashes and hyphens escaped, a leading '.' or '\'' kept from being a request.
std::string troff(std::string_view text) {
  std::string out;
  bool line_start = true;
  for (const char c : text) {
    if (line_start && (c == '.' || c == '\'')) out += "\\&";
    if (c == '\\') out += "\\e";
    else if (c == '-') out += "\\-";
    else out += c;
    line_start = c == '\n';
  }
  return out;
}

/// Each command's examples (add_examples), for its man page.
std::map<const CLI::App*, std::vector<std::string>>& command_examples() {
  static std::map<const CLI::App*, std::vector<std::string>> examples;
  return examples;
}

std::string upper(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::toupper(c); });
  return text;
}

/// The options of `app` as its --help lists them (the same formatter: names, type or range, default), hidden ones
/// apart, each with its description.
std::string man_options(const CLI::App& app, bool positional) {
  const CLI::Formatter& format = *std::dynamic_pointer_cast<CLI::Formatter>(app.get_formatter());
  std::string text;
  for (const CLI::Option* option : app.get_options()) {
    if (option->get_group().empty() || option->get_positional() != positional) continue;
    text += ".TP\n\\fB" + troff(format.make_option_name(option, positional)) + "\\fR" +
            troff(format.make_option_opts(option)) + "\n" + troff(option->get_description()) + "\n";
  }
  return text;
}

} // namespace

void add_examples(CLI::App& command, const std::vector<std::string>& examples) {
  std::string footer = "Examples:\n";
  for (const std::string& example : examples) footer += "  " + example + "\n";
  command.footer(footer + "\n" + exit_codes_help);
  command_examples()[&command] = examples;
}

std::string man_page(const CLI::App& app, const std::string& program, const CLI::App* command) {
  const CLI::App& page = command != nullptr ? *command : app;
  const std::string name = command != nullptr ? program + "-" + command->get_name() : program;
  const std::string invoked = command != nullptr ? program + " " + command->get_name() : program;
  std::string text = ".\\\" " + name + "(1), generated from its CLI11 definitions (" + program + " --man-pages DIR)\n" +
                     ".TH \"" + upper(name) + "\" \"1\" \"\" \"" + troff(program + " " + version()) +
                     "\" \"User Commands\"\n.SH NAME\n" + troff(name) + " \\- " + troff(page.get_description()) +
                     "\n.SH SYNOPSIS\n.B " + troff(invoked) + "\n[OPTIONS]";
  for (const CLI::Option* option : page.get_options())
    if (option->get_positional()) text += " " + troff(option->get_name(true));
  if (command == nullptr && !app.get_subcommands({}).empty()) text += " COMMAND ...";
  text += "\n";
  if (const std::string positionals = man_options(page, true); !positionals.empty())
    text += ".SH ARGUMENTS\n" + positionals;
  text += ".SH OPTIONS\n" + man_options(page, false);
  if (command != nullptr) {
    // The program's own options that a command takes too (fallthrough), named as its page lists them.
    std::string shared;
    for (const CLI::Option* option : app.get_options())
      if (!option->get_group().empty() && !option->get_positional() &&
          command->get_option_no_throw(option->get_name()) == nullptr)
        shared += (shared.empty() ? "" : ", ") + option->get_name(false, true);
    if (!shared.empty()) text += ".PP\nand the options of " + troff(program) + "(1): " + troff(shared) + ".\n";
  }
  if (command == nullptr && !app.get_subcommands({}).empty()) {
    text += ".SH COMMANDS\n";
    for (const CLI::App* sub : app.get_subcommands({}))
      text += ".TP\n\\fB" + troff(sub->get_name()) + "\\fR\n" + troff(sub->get_description()) + " (" +
              troff(program + "-" + sub->get_name()) + "(1))\n";
  }
  if (const auto found = command_examples().find(command); command != nullptr && found != command_examples().end()) {
    text += ".SH EXAMPLES\n.nf\n";
    for (const std::string& example : found->second) text += troff(example) + "\n";
    text += ".fi\n";
  }
  text += ".SH EXIT STATUS\n" + troff(exit_codes_help) + "\n";
  if (command != nullptr) text += ".SH SEE ALSO\n" + troff(program) + "(1)\n";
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
