#pragma once
// Usage errors that say what to type (docs/robustness.md, "Errors and exit codes"): an unknown command or
// option gets the closest valid name, an integer option given a non-integer says so.
#include <CLI/CLI.hpp>
#include <string>

namespace rendeq::cli {

// Makes every integer option of every subcommand of `app` refuse a value that is not an integer
// with "'many' is not an integer" (CLI11's range check would say "Value many not in range 1 to
// ..."), and drops the "=[]" that --help would show for an empty list. Call after the subcommands
// are added (main.cpp sets always_capture_default before, so --help shows every default).
void prepare_options(CLI::App& app);

// The message for a parse error that deserves a better one than CLI11's: an unknown command ("unknown
// command 'rendr' (did you mean 'render'?)"), unknown options of the command given ("render: unknown
// option '--sp' (did you mean '--spp'?)"); "" for any other error.
std::string usage_message(CLI::App& app, const CLI::ParseError& e, int argc, char** argv);

}  // namespace rendeq::cli
