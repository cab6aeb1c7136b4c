#include "cli/usage.hpp"
#include <algorithm>
#include "rendeq/input/input.hpp"

namespace rendeq::cli {

namespace {

std::vector<CLI::App*> commands(CLI::App& app) {
  return app.get_subcommands([](CLI::App*) { return true; });
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// "unknown option '--sp' (did you mean '--spp'?)" for each argument of `extras` that looks like an
// option; "" if none does.
std::string unknown_options(CLI::App& cmd, const std::vector<std::string>& extras) {
  std::vector<std::string> names;
  for (const CLI::Option* o : cmd.get_options()) {
    for (const auto& l : o->get_lnames()) names.push_back("--" + l);
    for (const auto& s : o->get_snames()) names.push_back("-" + s);
  }
  std::string msg;
  for (const std::string& arg : extras) {
    if (arg.size() < 2 || arg[0] != '-' || (arg[1] >= '0' && arg[1] <= '9') || arg[1] == '.') continue;
    const std::string name = arg.substr(0, arg.find('='));
    const std::string hint = suggest_name(name, names);
    msg += std::string(msg.empty() ? "" : "; ") + "unknown option '" + shown(name) + "'" +
           (hint.empty() ? "" : " (did you mean '" + hint + "'?)");
  }
  return msg;
}

}  // namespace

void prepare_options(CLI::App& app) {
  for (CLI::App* cmd : commands(app))
    for (CLI::Option* o : cmd->get_options([](CLI::Option*) { return true; })) {
      if (o->get_default_str() == "[]") o->default_str("");  // an empty list: no "=[]" in --help
      const std::string type = o->get_type_name();
      const bool is_uint = type.rfind("UINT", 0) == 0, is_int = type.rfind("INT", 0) == 0;
      if (!is_uint && !is_int) continue;
      // A transform runs before the checks (CLI::Range) and CLI11's conversion.
      o->transform(CLI::Validator(
          [is_uint](std::string& s) -> std::string {
            std::size_t i = !is_uint && !s.empty() && s[0] == '-';
            const bool digits = i < s.size() && std::all_of(s.begin() + std::ptrdiff_t(i), s.end(),
                                                            [](char c) { return c >= '0' && c <= '9'; });
            return digits ? std::string() : "'" + shown(s) + "' is not an integer";
          },
          ""));
    }
}

std::string usage_message(CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  if (e.get_exit_code() == int(CLI::ExitCodes::Success)) return "";
  // The command: the first argument that is not an option (the top level has only --help, --version).
  std::vector<std::string> names;
  for (CLI::App* c : commands(app)) names.push_back(c->get_name());
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.empty() || arg[0] == '-') continue;
    if (std::find(names.begin(), names.end(), arg) == names.end()) {
      const std::string hint = suggest_name(arg, names);
      return "unknown command '" + shown(arg) + "'" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
             "; the commands: " + join(names);
    }
    break;
  }
  if (dynamic_cast<const CLI::ExtrasError*>(&e) == nullptr) return "";
  for (CLI::App* cmd : app.get_subcommands()) {
    std::string msg = unknown_options(*cmd, app.remaining(true));
    if (!msg.empty()) return cmd->get_name() + ": " + msg;
  }
  return "";
}

}  // namespace rendeq::cli
