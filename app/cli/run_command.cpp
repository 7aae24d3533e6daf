// `run`, `resume` and `pack`: generate or load a packing, compress it, write the trajectory and
// the stress-strain table, with a progress bar. SIGINT/SIGTERM/SIGHUP stop between steps: the
// current state is written as a last frame, so the file stays complete and resumable.
#include <fstream>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli_args.h"
#include "commands.h"
#include "output_paths.h"
#include "progress_bar.h"
#include "pillar/errors.h"
#include "pillar/packing.h"
#include "pillar/preset.h"
#include "pillar/run_plan.h"
#include "pillar/trajectory.h"
#include "pillar/units.h"
#include "pillar/world.h"
#include "stress_table.h"
#include "run_movie.h"
#include "stop_signals.h"

namespace cli {

namespace {

// A trajectory, its table or a packing may have cost hours: an existing one is replaced only
// when asked (--overwrite). `instead` says what else the user can do.
void keep_existing(const std::string& path, const Args& args, const std::string& instead) {
  if (args.flag("overwrite") || !std::filesystem::exists(path)) return;
  throw UsageError("'" + path + "' exists; pass --overwrite to replace it" + instead);
}

std::string strain_text(double e) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "strain %.4f", e);
  return buf;
}

// --threads: 0 (the default) means all cores; results never depend on it.
int thread_count(const Args& args, int fallback) {
  const double t = args.number("threads", fallback);
  if (!(t >= 0 && t <= 64 && t == std::floor(t))) throw UsageError("--threads must be a whole number from 0 (all cores) to 64");
  return int(t);
}

pillar::Packing make_packing(const pillar::Params& p, bool quiet, int threads, bool certify = false) {
  pillar::PackingOptions opt = pillar::packing_options_for(p);
  opt.threads = threads;
  opt.certify_jammed_neighbour = certify;
  ProgressBar bar("packing", !quiet);
  auto packing = pillar::generate_packing(opt, p.diameter_large_m, [&](double f, const std::string& s) {
    bar.update(f, 1.0, s);
  });
  std::ostringstream msg;
  msg << "packing: N = " << packing.n << ", seed " << packing.seed << ", area fraction "
      << packing.area_fraction << ", p = " << packing.pressure_eps_per_D2 << " eps/D^2 after "
      << packing.minimisations << " minimisations; W0 = " << packing.width0_m / p.diameter_large_m
      << " D, H0 = " << packing.height0_m / p.diameter_large_m << " D; the state 1e-5 smaller is jammed at p = "
      << packing.jammed_neighbour_pressure_eps_per_D2 << " eps/D^2"
      << (packing.jammed_neighbour_certified ? " (certified at the study's tolerance)" : "");
  bar.finish(quiet ? "" : msg.str());
  return packing;
}

// Steps the world to plan.end_step, writing frames and samples when due. Returns the exit code.
int drive(pillar::World& world, pillar::TrajectoryWriter& out, StressTable& table,
          const pillar::RunPlan& plan, double target_strain, bool quiet, RunMovie* movie = nullptr) {
  install_stop_signals();
  ProgressBar bar("compressing", !quiet);
  const std::int64_t first = world.step_count();
  try {
    while (world.step_count() < plan.end_step && !stop_requested()) {
      const std::int64_t next = plan.next_event(world.step_count());
      // Slices of at most 2000 steps keep the progress bar and Ctrl-C responsive.
      while (world.step_count() < next && !stop_requested()) {
        world.advance(std::min<std::int64_t>(2000, next - world.step_count()));
        bar.update(double(world.step_count() - first), double(plan.end_step - first),
                   strain_text(world.strain()));
      }
      if (world.step_count() < next) break;  // stopped by a signal mid-slice
      const std::int64_t s = world.step_count();
      if (plan.sample_due(s)) {
        const pillar::Observables o = world.observe();
        out.write_sample(o);
        table.add(o);
      }
      if (plan.frame_due(s)) {
        world.check_health();  // never write a broken state
        out.write_frame(world);
        if (movie) movie->add(world);
      }
    }
  } catch (const pillar::BlowUpError& e) {
    bar.finish();
    std::cerr << "error: " << e.what() << "\nThe file '" << out.path() << "' keeps the "
              << out.frame_count() << " frames written before the instability.\n";
    return 3;
  }
  if (stop_requested()) {
    world.check_health();
    const pillar::Observables o = world.observe();
    out.write_sample(o);
    table.add(o);
    out.write_frame(world);
    bar.finish();
    std::cerr << "interrupted at " << strain_text(world.strain()) << "; '" << out.path()
              << "' is complete up to here. Continue with: pillarlab-cli resume " << out.path()
              << " --strain " << target_strain << "\n";
    return 130;
  }
  bar.finish();
  if (!quiet) {
    const auto& pr = world.profile();
    const double total = pr.contacts_s + pr.integrate_s + pr.neighbour_s + pr.substrate_s;
    const double steps = double(world.step_count() - first);
    std::cerr << "done: " << strain_text(world.strain()) << ", " << out.frame_count()
              << " frames in '" << out.path() << "', table '" << table.path() << "'; "
              << steps << " steps, " << (steps > 0 ? 1e9 * total / (steps * world.size()) : 0)
              << " ns per grain-step";
    // The World's counters start when it is made, just before drive() (run and resume alike).
    const double made_steps = std::max(1.0, steps);
    std::cerr << "; grains asleep " << 100.0 * double(world.sleepable_grain_steps()) / (made_steps * world.size())
              << " % of the time, skipped " << 100.0 * double(world.asleep_grain_steps()) / (made_steps * world.size())
              << " % (where the clock found skipping faster)";
    if (world.threads() > 1)
      std::cerr << ", " << 100.0 * double(world.pooled_step_count()) / made_steps << " % of steps on "
                << world.threads() << " threads (the rest on one, by the clock)";
    std::cerr << "\n";
  }
  return 0;
}

std::string default_csv(const std::string& h5) {
  std::filesystem::path p(h5);
  p.replace_extension(".csv");
  return p.string();
}

const char* kRunHelp = R"(usage: pillarlab-cli run [options]

Generates (or loads) a jammed pillar and compresses it with the top bar, writing an HDF5
trajectory (H5MD layout) and a stress-strain table (CSV).

  --out <file.h5>         trajectory to write (default run.h5)
  --csv <file.csv>        stress-strain table (default: the trajectory's name with .csv)
  --overwrite             replace an existing trajectory or table (refused otherwise)
  --packing <file.h5>     start from this packing (from 'pillarlab-cli pack', or a trajectory's
                          first frame) instead of generating one from N and the seed
  --preset <file>         start from a preset (resources/presets/); other options override it
  --strain <e>            target strain epsilon = bar travel / H0 (default 0.05)
  --every <e>             strain between frames (default 0.001)
  --samples-per-frame <k> stress-strain samples per frame interval (default 10)
  --movie <file.mp4>      also render an H.264 movie while simulating, one picture per frame
  --field <name>          the movie's colouring: species, v (default), fn, ft, friction
  --fps <n>               the movie's frame rate (default 25)
  --threads <t>           threads for the packing and the step (0: all cores); the results
                          are the same, bit for bit, for any count (default: one for the
                          packing, where two are not faster; all cores for the step)
  --no-sleep              compute every grain every step (sleeping grains, on by default,
                          skip stuck grains that touch only stuck ones; the results are the
                          same bit for bit)
  --quiet                 no progress bar or summary
  --help                  this text

Model parameters (SI; the study's values are the defaults):
)";

const char* kResumeHelp = R"(usage: pillarlab-cli resume <run.h5> --strain <e> [--threads <t>] [--quiet]

Continues a run from the last complete frame of its trajectory, with the contact history
restored, appending to the same file and rewriting its stress-strain table. The result is the
same, bit for bit, as a run that was never interrupted.
)";

const char* kPackHelp = R"(usage: pillarlab-cli pack --n <N> --seed <s> --out <packing.h5> [--threads <t>] [--certify] [--overwrite] [--quiet]

Generates the jammed packing of N grains (O'Hern protocol, docs/model.md section 2) and saves the
pillar, to start several runs from one packing with 'run --packing'.

The search decides jammed or not on states minimised to a relative energy change of 1e-7; the
packing itself is minimised to the study's 1e-12. --certify also minimises the last jammed
state (1e-5 smaller in box size) to 1e-12 and checks that it stays jammed. That never changes
the packing when it passes, and costs the slowest minimisation of all (at N = 16000, 110 s on
top of 23 s). An existing --out file is kept unless --overwrite is given.
)";

}  // namespace

int run_command(const std::vector<std::string>& words) {
  Args args(words, {"quiet", "help", "no-sleep", "overwrite"});
  if (args.flag("help")) {
    std::cout << kRunHelp << param_help();
    return 0;
  }
  args.check_known({"out", "csv", "packing", "strain", "every", "samples-per-frame", "movie", "field", "fps", "preset", "threads"}, true);
  pillar::Params params;
  if (auto file = args.get("preset")) {  // a preset first; options given as well override it
    std::ifstream in(*file);
    if (!in) throw pillar::FileError("cannot read preset '" + *file + "'");
    std::stringstream text;
    text << in.rdbuf();
    params = pillar::parse_preset(text.str()).params;
  }
  args.apply_params(params);
  const bool quiet = args.flag("quiet");
  const std::string out_path = args.get("out").value_or("run.h5");
  const std::string csv_path = args.get("csv").value_or(default_csv(out_path));
  const double strain = args.number("strain", 0.05), every = args.number("every", 0.001);
  const int per_frame = args.whole_number("samples-per-frame", 10, 1, 10000);
  if (!(strain > 0 && strain < 0.9)) throw UsageError("--strain must lie in (0, 0.9)");
  if (!(every > 0 && every <= strain)) throw UsageError("--every must lie in (0, --strain]");
  if (!args.has("packing")) pillar::validate(params);  // bad parameters first, and before minutes of packing work
  refuse_clashing_paths({{"packing", args.get("packing").value_or("")}, {"preset", args.get("preset").value_or("")}},
                        {{"--out", out_path}, {"--csv", csv_path}, {"--movie", args.get("movie").value_or("")}});
  keep_existing(out_path, args, ", choose another --out, or continue it: pillarlab-cli resume " + out_path + " --strain <e>");
  keep_existing(csv_path, args, " or choose another --csv");

  pillar::Packing packing;
  if (auto file = args.get("packing")) {
    packing = pillar::read_packing(*file);
    if (args.has("n") && params.n_grains != packing.n)
      throw pillar::ParamError("--n " + std::to_string(params.n_grains) + " disagrees with the " +
                               std::to_string(packing.n) + " grains of '" + *file + "'");
    params.n_grains = packing.n;
    params.seed = packing.seed;
    pillar::validate(params);
  } else {
    packing = make_packing(params, quiet, thread_count(args, 1));
  }
  for (const std::string& w : pillar::warnings(params)) std::cerr << "warning: " << w << "\n";
  pillar::World world(params, packing);
  world.set_threads(thread_count(args, 0));
  world.set_sleeping(!args.flag("no-sleep"));
  pillar::TrajectoryWriter out(out_path, world);
  out.set_setting("sleeping", world.sleeping() ? 1 : 0);  // a resume keeps it, to stay exact
  const auto plan = pillar::RunPlan::make(params, world.height0_m(), strain, every, per_frame);
  out.set_setting("frame_interval_steps", plan.frame_interval);
  out.set_setting("sample_interval_steps", plan.sample_interval);
  out.set_setting("stress_table", csv_path);
  StressTable table(csv_path, params);
  std::unique_ptr<RunMovie> movie;
  if (auto path = args.get("movie"))
    movie = std::make_unique<RunMovie>(*path, args.get("field").value_or("v"), args.whole_number("fps", 25, 1, 120));
  const pillar::Observables o = world.observe();
  out.write_sample(o);
  table.add(o);
  out.write_frame(world);
  if (movie) movie->add(world);
  if (!quiet)
    std::cerr << "compressing to strain " << strain << ": " << plan.end_step << " steps of "
              << params.dt_s << " s, bar speed " << params.bar_velocity_m_per_s() << " m/s (S = "
              << params.bar_speedup << ")\n";
  return drive(world, out, table, plan, strain, quiet, movie.get());
}

int resume_command(const std::vector<std::string>& words) {
  Args args(words, {"quiet", "help"});
  if (args.flag("help")) {
    std::cout << kResumeHelp;
    return 0;
  }
  args.check_known({"strain", "csv", "threads"}, false);
  if (args.positional().size() != 1) throw UsageError("resume takes one trajectory file (see --help)");
  if (!args.has("strain")) throw UsageError("resume needs --strain, the new target strain");
  const std::string path = args.positional()[0];
  const bool quiet = args.flag("quiet");
  pillar::WorldState state;
  pillar::RunPlan plan;
  std::vector<pillar::Observables> previous;
  std::string csv_path;
  bool sleeping = true;
  {
    pillar::TrajectoryReader reader(path);
    if (reader.frame_count() == 0) throw pillar::FileError("'" + path + "' has no complete frame to resume from");
    state = reader.state(reader.frame_count() - 1);
    plan.frame_interval = reader.setting_int("frame_interval_steps", 1);
    plan.sample_interval = reader.setting_int("sample_interval_steps", 1);
    sleeping = reader.setting_int("sleeping", 1) != 0;
    csv_path = args.get("csv").value_or(reader.setting_string("stress_table", default_csv(path)));
    for (const auto& o : reader.samples())
      if (o.step <= state.step) previous.push_back(o);
  }
  refuse_clashing_paths({{"trajectory", path}}, {{"--csv", csv_path}});
  pillar::World world(state);
  world.set_threads(thread_count(args, 0));
  world.set_sleeping(sleeping);
  const double strain = args.number("strain", 0);
  plan.end_step = pillar::RunPlan::steps_for_strain(world.params(), world.height0_m(), strain);
  if (plan.end_step <= world.step_count()) {
    std::cerr << "'" << path << "' already reached " << strain_text(world.strain())
              << "; nothing to do (ask for a larger --strain)\n";
    return 0;
  }
  pillar::TrajectoryWriter out = pillar::TrajectoryWriter::append(path);
  StressTable table(csv_path, world.params(), previous);
  if (!quiet)
    std::cerr << "resuming '" << path << "' at " << strain_text(world.strain()) << " (step "
              << world.step_count() << ") to strain " << strain << "\n";
  return drive(world, out, table, plan, strain, quiet);
}

int pack_command(const std::vector<std::string>& words) {
  Args args(words, {"quiet", "help", "certify", "overwrite"});
  if (args.flag("help")) {
    std::cout << kPackHelp;
    return 0;
  }
  args.check_known({"out", "n", "seed", "threads"}, false);
  pillar::Params params;
  args.apply_params(params);
  pillar::validate(params);
  const std::string out = args.get("out").value_or("packing.h5");
  keep_existing(out, args, " or choose another --out");
  pillar::write_packing(out, make_packing(params, args.flag("quiet"), thread_count(args, 1), args.flag("certify")));
  return 0;
}

}  // namespace cli
