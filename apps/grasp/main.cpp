// grasp — the libgrasp command-line tool. A command table: each sub-command
// lives in its own cmd_*.cpp, parses its options and calls the library.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"

namespace grasp::cli {
Command PlanCommand();
Command HullCommand();
#ifdef GRASP_HAVE_CAMERA
Command CalibrateCommand();
Command ModelCommand();
Command TargetsCommand();
Command PoseCommand();
#endif
#ifdef GRASP_HAVE_SIM
Command SimCommand();
Command RenderCommand();
Command CaptureCommand();
Command ExperimentCommand();
Command ReportCommand();
#endif
}  // namespace grasp::cli

int main(int argc, char** argv) {
  using namespace grasp::cli;
  grasp::RemoveTemporariesOnSignals();  // Ctrl-C leaves no temporary output behind
  const std::vector<Command> commands = {
      PlanCommand(),
      HullCommand(),
#ifdef GRASP_HAVE_CAMERA
      CalibrateCommand(),
      ModelCommand(),
      TargetsCommand(),
      PoseCommand(),
#endif
#ifdef GRASP_HAVE_SIM
      SimCommand(),
      RenderCommand(),
      CaptureCommand(),
      ExperimentCommand(),
      ReportCommand(),
#endif
  };

  if (argc >= 2 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const auto& command : commands) {
      known = known || std::string(argv[1]) == command.name;
      names += (names.empty() ? "" : ", ") + std::string(command.name);
    }
    if (!known) {
      std::cerr << "grasp: unknown command '" << argv[1] << "'; expected one of: " << names << " (see --help)\n";
      return kExitBadInput;
    }
  }

  CLI::App app{"grasp: plan parallel-jaw grasps for unknown objects (libgrasp)"};
  app.require_subcommand(1);
  std::function<int()> run;
  for (const auto& command : commands) {
    CLI::App* sub = app.add_subcommand(command.name, command.summary);
    auto runner = command.setup(*sub);
    sub->callback([&run, runner] { run = runner; });
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "grasp: " << e.what() << " (see --help)\n";
    return kExitBadInput;
  }
  try {
    const int code = run();
    CheckStdout();  // `grasp plan … > /dev/full` is an error, not a silent loss
    return code;
  } catch (const grasp::Error& e) {
    std::cerr << "grasp: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "grasp: internal error: " << e.what() << '\n';
    return kExitInternal;
  }
}
