#pragma once
// The rendeq subcommands. Each lives in its own cmd_*.cpp and registers itself with add_*_command,
// returning the function that runs it once the command line is parsed. Exit codes: 0 success,
// 1 failure during the work, 2 bad usage or bad input (docs/robustness.md, "Errors and exit codes").
#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>
#include "rendeq/integrators/render.hpp"

namespace rendeq::cli {

struct Command {
  CLI::App* app;
  std::function<int()> run;
};

// The whole command line, for the EXR header.
const std::string& command_line();
// This process's share of an MPI run with more than one rank, or nullptr.
SampleShare* mpi_share();

// "WxH" for --resolution, each side a whole number in [1, 65536] written in decimal digits only (no
// sign or spaces; overflow detected); throws CLI::ValidationError naming the option and the value.
std::pair<int, int> parse_resolution(const std::string& s);
// --allow-path DIR (repeatable) on a command that loads a scene: directories besides the scene's own
// that it may read files from (docs/scene-format.md, "Files a scene reads").
void add_allow_path_option(CLI::App* c, std::vector<std::string>& dirs);
// Prints each warning as "rendeq: warning: ..." on stderr (escaped; docs/robustness.md, "Warnings").
void print_warnings(const std::vector<std::string>& warnings);
// Removes the temporaries a killed run left beside `output` (output.hpp) and says so on stderr.
void remove_stale_temporaries_of(const std::string& output);
// Is every pixel of the image 0 (a render that saw no light)?
bool is_black_image(const Image& img);
// rendeq's data: the source tree for the binary in its build tree, else (installed)
// PREFIX/share/rendeq beside PREFIX/bin/rendeq, found from /proc/self/exe.
std::filesystem::path data_dir();
// Runs /usr/bin/python3 DATA/scripts/NAME ARGS... (python3-matplotlib) as an argument vector (no shell)
// and waits; false, and a message naming the script and its exit status, unless it exited with 0.
bool run_plot_script(const std::string& name, const std::vector<std::string>& args);

Command add_render_command(CLI::App& app);
Command add_converge_command(CLI::App& app);
Command add_ladder_command(CLI::App& app);
Command add_merge_command(CLI::App& app);
Command add_compare_command(CLI::App& app);
Command add_brdf_test_command(CLI::App& app);
Command add_report_command(CLI::App& app);  // cmd_report.cpp (docs/report.md, "The HTML report")

}  // namespace rendeq::cli
