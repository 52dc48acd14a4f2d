// icedem: the command-line program. Parses the command, loads the case, and
// runs, describes or benchmarks it. Errors in the input are one line naming
// the key, the value and the fix, with a non-zero exit and nothing written.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#ifdef _OPENMP
#include <omp.h>
#endif
#include <algorithm>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "icedem/app/commands.hpp"
#include "icedem/comm/communicator.hpp"
#include "icedem/config.hpp"
#include "icedem/io/checkpoint.hpp"
#include "icedem/io/output_error.hpp"
#include "icedem/lab/lab_command.hpp"
#include "icedem/simulation.hpp"

int main(int argc, char** argv) {
  icedem::MpiSession mpi(&argc, &argv);
  const icedem::Communicator comm = icedem::Communicator::world();
  // Every HDF5 failure is reported as one line by the code that met it.
  icedem::silenceHdf5Errors();
#ifdef _OPENMP
  // Ranks sharing a node share its cores: unless told otherwise, each rank
  // takes its share, so 2 ranks on 2 cores do not run 4 spinning threads.
  if (!std::getenv("OMP_NUM_THREADS")) {
    const int local = comm.localSize();
    omp_set_num_threads(std::max(1, omp_get_num_procs() / std::max(1, local)));
  }
#endif

  CLI::App app{"icedem: discrete element simulation of level ice crushing against a monopile"};
  app.require_subcommand(1);
  icedem::CommandOptions opt;
  // One value per --set: `run --set k=v CASE` leaves CASE to the positional.
  auto setOption = [&opt](CLI::App* cmd) {
    cmd->add_option("--set", opt.overrides, "override a key: section.key=value (repeatable)")
        ->expected(1)
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  };

  CLI::App* run = app.add_subcommand("run", "run a case");
  run->add_option("case", opt.case_path, "case file (TOML)")->required();
  run->add_option("--out", opt.out_dir, "output folder (history.h5, checkpoints, snapshots)");
  setOption(run);
  run->add_option("--end-time", opt.end_time, "shorten or extend the run [s]");
  run->add_option("--restart", opt.restart,
                  "continue from this checkpoint (a file, or a run folder: its latest)");
  run->add_flag("--force", opt.force, "restart even if the checkpoint's case differs");
  run->add_flag("--overwrite", opt.overwrite,
                "replace the results of an earlier run in the --out folder (history, "
                "checkpoints, snapshots)");
  run->add_option("--backend", opt.backend, "cpu or cuda (overrides run.backend)");
  run->add_flag("--quiet", opt.quiet, "no progress lines");

  CLI::App* restart = app.add_subcommand(
      "restart", "continue a run from a checkpoint, with the configuration stored in it");
  restart
      ->add_option("checkpoint", opt.restart,
                   "checkpoint file, or a run folder (its latest complete checkpoint)")
      ->required();
  restart->add_option("--out", opt.out_dir,
                      "output folder (default: the run folder of the checkpoint)");
  restart->add_option("--end-time", opt.end_time, "shorten or extend the run [s]");
  restart->add_option("--backend", opt.backend, "cpu or cuda (overrides run.backend)");
  restart->add_flag("--force", opt.force,
                    "continue even if this icedem resolves the stored case to another "
                    "configuration (keys added or defaults changed since)");
  restart->add_flag("--quiet", opt.quiet, "no progress lines");

  CLI::App* info = app.add_subcommand("info", "describe a case without running it");
  info->add_option("case", opt.case_path, "case file (TOML)")->required();
  setOption(info);
  info->add_option("--end-time", opt.end_time, "end time [s]");
  info->add_flag("--json", opt.json, "machine-readable output");

  CLI::App* config = app.add_subcommand("config", "print configuration keys");
  bool defaults = false;
  config->add_flag("--defaults", defaults, "every key with its default, unit and meaning")
      ->required();

  CLI::App* bench = app.add_subcommand("bench", "benchmark a case: particle-steps per second");
  bench->add_option("case", opt.case_path, "case file (TOML)")->required();
  setOption(bench);
  bench->add_option("--steps", opt.bench_steps, "timed steps (after the setup)");
  bench->add_option("--backend", opt.backend, "cpu or cuda");

  // The virtual laboratory (docs/calibration.md).
  icedem::LabOptions lab_opt;
  CLI::App* lab =
      app.add_subcommand("lab", "a laboratory test on a specimen of the case's lattice");
  lab->add_option("specimen", lab_opt.specimen,
                  "tension, compression, bending, cantilever, waves or size")
      ->required();
  CLI::App* calibrate =
      app.add_subcommand("calibrate", "fit the micro-parameters to target ice properties");
  calibrate->add_option("--target", lab_opt.targets, "youngs=PA, compressive=PA, flexural=PA")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->required();
  for (CLI::App* cmd : {lab, calibrate}) {
    cmd->add_option("case", lab_opt.case_path, "case file (TOML)")->required();
    setOption(cmd);
    cmd->add_option("--out", lab_opt.out_dir, "folder of the curves (default out/lab)");
    cmd->add_option("--rate", lab_opt.rate_scale, "factor on the default loading rate");
    cmd->add_flag("--json", lab_opt.json, "machine-readable output");
  }
  lab->add_option("--axis", lab_opt.axis, "x, y or z (tension, compression; default all)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = comm.isRoot() ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 2);
    return code == 0 ? 0 : 2;
  }

  try {
    icedem::checkCommandOptions(opt);
    if (*run) return icedem::commandRun(opt, comm);
    if (*restart) {
      if (restart->count("--out") == 0) opt.out_dir.clear();
      return icedem::commandRestart(opt, comm);
    }
    if (*info) return icedem::commandInfo(opt, comm);
    if (*bench) return icedem::commandBench(opt, comm);
    lab_opt.overrides = opt.overrides;
    if (*lab) return icedem::commandLab(lab_opt, comm);
    if (*calibrate) return icedem::commandCalibrate(lab_opt, comm);
    if (*config) {
      if (comm.isRoot()) std::cout << icedem::defaultsDocumented();
      return 0;
    }
  } catch (const icedem::ConfigError& e) {
    // Every rank read the same input and failed the same way: exit cleanly.
    if (comm.isRoot()) std::fprintf(stderr, "icedem: error: %s\n", e.what());
    return 2;
  } catch (const icedem::CheckpointError& e) {
    // Likewise: rank 0 checked the checkpoint and told every rank.
    if (comm.isRoot()) std::fprintf(stderr, "icedem: error: %s\n", e.what());
    return 2;
  } catch (const icedem::CollectiveError& e) {
    // Every rank found it at the same step: one line, a clean exit, and the
    // history's destructor writes the rows it buffered.
    if (comm.isRoot()) std::fprintf(stderr, "icedem: error: %s\n", e.what());
    return 1;
  } catch (const icedem::OutputError& e) {
    // Every rank agreed that an output cannot be written; files are closed.
    if (comm.isRoot()) std::fprintf(stderr, "icedem: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "icedem: error on rank %d: %s\n", comm.rank(), e.what());
    std::fflush(stderr);
    if (comm.size() > 1) comm.abort(1);
    return 1;
  }
  return 0;
}
