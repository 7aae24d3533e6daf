// `export`: LAMMPS dump text for OVITO, or a 3D H5MD copy for MDAnalysis.
#include <cmath>
#include <filesystem>
#include <iostream>

#include "cli_args.h"
#include "commands.h"
#include "pillar/export.h"
#include "pillar/measure.h"
#include "output_paths.h"
#include "progress_bar.h"

namespace cli {

namespace {
const char* kExportHelp = R"(usage: pillarlab-cli export <run.h5> --format lammps-dump|h5md3d [--out FILE]

  --format lammps-dump  text frames "ITEM: ATOMS id type x y vx vy radius omega fn d2min j2" with no
                        z column: OVITO opens it as a 2D system (SI units; type 1 large, 2 small;
                        d2min and j2 over the interval --affine-dt, 0 where undefined)
  --format h5md3d       H5MD copy with z = 0 and a 3D box, for readers that accept only 3D
  --affine-dt <tau>     interval of d2min and j2 in R/v_c, rounded to whole frames (default 2/15)
  --out <file>          default: <run>.dump or <run>.3d.h5
)";
}  // namespace

int export_command(const std::vector<std::string>& words) {
  Args args(words, {"help", "quiet"});
  if (args.flag("help")) {
    std::cout << kExportHelp;
    return 0;
  }
  args.check_known({"format", "out", "affine-dt"}, false);
  if (args.positional().size() != 1) throw UsageError("export takes one trajectory file (see --help)");
  const std::string path = args.positional()[0];
  const std::string format = args.get("format").value_or("");
  if (format != "lammps-dump" && format != "h5md3d")
    throw UsageError("--format must be lammps-dump or h5md3d");
  std::filesystem::path out(path);
  out.replace_extension(format == "h5md3d" ? ".3d.h5" : ".dump");
  const std::string out_path = args.get("out").value_or(out.string());
  refuse_clashing_paths({{"trajectory", path}}, {{"--out", out_path}});
  pillar::TrajectoryReader in(path);
  ProgressBar bar("exporting", !args.flag("quiet"));
  auto progress = [&](double f) { bar.update(f, 1.0); };
  if (format == "lammps-dump") {
    const pillar::Params& p = in.params();
    const double steps = pillar::measure::interval_s(p, args.number("affine-dt", 2.0 / 15)) / p.dt_s;
    const auto interval = std::max<std::int64_t>(1, in.setting_int("frame_interval_steps", 1));
    const int frames = std::max(1, int(std::llround(steps / double(interval))));
    pillar::export_lammps_dump(in, out_path, frames, progress);
  } else {
    pillar::export_h5md3d(in, out_path, progress);
  }
  bar.finish(args.flag("quiet") ? "" : "wrote '" + out_path + "'");
  return 0;
}

}  // namespace cli
