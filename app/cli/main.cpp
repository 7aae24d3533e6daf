// pillarlab-cli: headless runs of the PillarLab engine.
#include <iostream>
#include <string>
#include <vector>

#include "cli_args.h"
#include "commands.h"
#include "pillar/errors.h"
#include "pillar/version.h"

namespace {
const char* kHelp = R"(usage: pillarlab-cli <command> [options]   (each command has --help)

commands:
  run      generate or load a packing and compress it; writes run.h5 and run.csv
  resume   continue a run from the last frame of its trajectory
  pack     generate a jammed packing and save it
  analyze  compute the study's measurements from a trajectory (CSV + HDF5 tables)
  report   write a folder of figures (PNG, PDF) from one or more trajectories
  render   frames of a trajectory to PNG and MP4 with no display (OSMesa)
  export   write a trajectory as LAMMPS dump text (OVITO) or 3D H5MD (MDAnalysis)
  campaign plan, run and follow a sweep of runs described in one file
  version  print the program version
)";
}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> words(argv + 1, argv + argc);
  if (words.empty() || words[0] == "--help" || words[0] == "-h" || words[0] == "help") {
    std::cout << kHelp;
    return words.empty() ? 2 : 0;
  }
  const std::string command = words[0];
  words.erase(words.begin());
  try {
    if (command == "run") return cli::run_command(words);
    if (command == "resume") return cli::resume_command(words);
    if (command == "pack") return cli::pack_command(words);
    if (command == "analyze") return cli::analyze_command(words);
    if (command == "export") return cli::export_command(words);
    if (command == "report") return cli::report_command(words);
    if (command == "render") return cli::render_command(words);
    if (command == "campaign") return cli::campaign_command(words);
    if (command == "version" || command == "--version") {
      std::cout << "PillarLab " << pillar::version() << "\n";
      return 0;
    }
    std::cerr << "error: unknown command '" << command << "'\n" << kHelp;
    return 2;
  } catch (const cli::UsageError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const pillar::ParamError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const pillar::FileError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
