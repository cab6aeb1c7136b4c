// rendeq: the command-line tool, a thin layer over the library.
#include <csignal>
#include <iostream>
#include <new>
#include <vector>
#include "cli/commands.hpp"
#include "cli/signals.hpp"
#include "cli/usage.hpp"
#include "rendeq/app/render_options.hpp"
#include "rendeq/dist/mpi.hpp"
#include "rendeq/io/output.hpp"
#include "rendeq/input/input.hpp"
#include "rendeq/scene/loader.hpp"

namespace rendeq::cli {
namespace {
std::string g_command_line;
std::unique_ptr<SampleShare> g_share;
}
const std::string& command_line() { return g_command_line; }
SampleShare* mpi_share() { return g_share && g_share->size() > 1 ? g_share.get() : nullptr; }
}  // namespace rendeq::cli

namespace {
int run_cli(int argc, char** argv);
}

int main(int argc, char** argv) {
  using namespace rendeq;
  if (launched_by_mpi()) {
    cli::g_share = mpi_init(&argc, &argv);
    if (!cli::g_share) {
      const char* n = std::getenv("OMPI_COMM_WORLD_SIZE");
      if (n && std::atoi(n) > 1) {
        std::cerr << "rendeq: started by mpirun, but this build has no MPI support (install libopenmpi-dev and rebuild)\n";
        return 2;
      }
    }
  }
  cli::exit_cleanly_on_signals();
  // Past a file-size limit (ulimit -f) a write fails with EFBIG, reported as a failed write (exit 1,
  // no temporary left), instead of SIGXFSZ killing the process mid-write [setrlimit(2)].
  std::signal(SIGXFSZ, SIG_IGN);
  int rc = run_cli(argc, argv);
  if (cli::g_share) {
    cli::g_share.reset();
    mpi_finalize();
  }
  return rc;
}

namespace {
int run_cli(int argc, char** argv) {
  using namespace rendeq;
  for (int i = 0; i < argc; ++i) cli::g_command_line += (i ? " " : "") + std::string(argv[i]);

  CLI::App app{"rendeq: a Monte Carlo path tracer, ground truth for the local lighting models"};
  app.set_version_flag("--version", RENDEQ_VERSION);
  app.require_subcommand(1);
  app.option_defaults()->always_capture_default();  // --help shows each option's default
  std::vector<cli::Command> commands{
      cli::add_render_command(app),
      cli::add_converge_command(app),
      cli::add_ladder_command(app),
      cli::add_merge_command(app),
      cli::add_compare_command(app),
      cli::add_brdf_test_command(app),
      cli::add_report_command(app),
  };
  cli::prepare_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (const std::string msg = cli::usage_message(app, e, argc, argv); !msg.empty()) {
      std::cerr << "rendeq: " << printable(msg) << "\nRun with --help for more information.\n";
      return 2;
    }
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;  // CLI11's own codes (106, 109, ...) map to 2: bad usage
  }
  try {
    for (auto& c : commands)
      if (*c.app) return c.run();
  } catch (const CLI::Error& e) {
    // Messages echo file names and values: control bytes and invalid UTF-8 are escaped (input.hpp).
    std::cerr << "rendeq: " << printable(e.what()) << "\n";
    return 2;
  } catch (const SceneError& e) {
    std::cerr << "rendeq: " << printable(e.what()) << "\n";
    return 2;
  } catch (const OptionError& e) {  // app/render_options.hpp: a bad option value is bad usage
    std::cerr << "rendeq: " << printable(e.what()) << "\n";
    return 2;
  } catch (const IoError& e) {
    std::cerr << "rendeq: " << printable(e.what()) << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    // A failure during the work (docs/robustness.md, "Size limits"): nothing half-written is left,
    // outputs are written by rename only.
    std::cerr << "rendeq: out of memory: an allocation failed (the input or the render needs more memory than is "
                 "available)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "rendeq: error: " << printable(e.what()) << "\n";
    return 1;
  }
  return 0;
}
}  // namespace
