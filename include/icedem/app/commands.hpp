#pragma once
/// \file commands.hpp
/// The subcommands of the icedem program.
#include <string>
#include <vector>

#include "icedem/comm/communicator.hpp"

namespace icedem {

struct CommandOptions {
  std::string case_path;
  std::string out_dir = "out";
  std::vector<std::string> overrides;
  std::string end_time;  ///< --end-time as given; empty: the case's
  std::string restart;
  bool force = false;
  bool overwrite = false;  ///< a fresh run may replace the results in out_dir
  std::string backend;
  bool quiet = false;
  bool json = false;
  long bench_steps = 200;
};

/// Exit codes: 0 done, 2 bad input (also a checkpoint that cannot be used:
/// truncated, corrupt, another format version, another case without
/// --force), 1 error while running (an output that cannot be written: a
/// full disk), 3 stopped by a signal after writing a checkpoint (SLURM's
/// SIGTERM / SIGUSR1, or Ctrl-C): resubmit with `icedem restart OUT`. A run
/// leaves its code in OUT/exit_status (io/run_folder.hpp).
/// `run` with o.restart set continues from that checkpoint (file, or run
/// folder meaning its latest checkpoint) with the case's configuration,
/// refusing another case's checkpoint unless o.force. A fresh run refuses an
/// out_dir that holds a run's results (io/run_folder.hpp) unless o.overwrite.
int commandRun(const CommandOptions& o, const Communicator& comm);
/// Refuses (ConfigError) option values no command can use: --end-time not
/// a finite duration > 0, --steps below 1.
void checkCommandOptions(const CommandOptions& o);
/// Continues from checkpoint o.restart with the configuration stored in it
/// (o.end_time, o.backend may override); output into o.out_dir, or, when
/// empty, the run folder the checkpoint belongs to (OUT of OUT/checkpoints).
int commandRestart(const CommandOptions& o, const Communicator& comm);
int commandInfo(const CommandOptions& o, const Communicator& comm);
int commandBench(const CommandOptions& o, const Communicator& comm);

}  // namespace icedem
