#include "icedem/app/commands.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "icedem/config.hpp"
#include "icedem/hcp_lattice.hpp"
#include "icedem/ice_feed.hpp"
#include "icedem/input_limits.hpp"
#include "icedem/io/checkpoint.hpp"
#include "icedem/io/history_writer.hpp"
#include "icedem/io/output_control.hpp"
#include "icedem/io/output_error.hpp"
#include "icedem/io/run_folder.hpp"
#include "icedem/model_parameters.hpp"
#include "icedem/particle_store.hpp"
#include "icedem/simulation.hpp"

namespace icedem {

namespace {

/// The overrides of the command line: --end-time (checked), --backend.
std::vector<std::string> optionOverrides(const CommandOptions& o) {
  std::vector<std::string> ov;
  if (!o.end_time.empty()) {
    std::ostringstream os;
    os.precision(17);
    os << "time.end_time=" << std::strtod(o.end_time.c_str(), nullptr);
    ov.push_back(os.str());
  }
  if (!o.backend.empty()) ov.push_back("run.backend=" + o.backend);
  return ov;
}

Config loadCase(const CommandOptions& o) {
  checkCaseFile(o.case_path);
  std::vector<std::string> ov = o.overrides;
  for (const std::string& s : optionOverrides(o)) ov.push_back(s);
  return loadConfig(o.case_path, ov);
}

/// What no key's range catches (input_limits.hpp), on every rank alike:
/// refusals before anything is allocated; the warnings for rank 0 to print.
std::vector<std::string> checkCase(const Config& c, const Communicator& comm) {
  const ModelParameters m = deriveModel(c);
  checkInputLimits(c, m);
  // The smallest share over the ranks: every rank decides the same.
  checkMemory(c, comm.size(), comm.minAll(availableBytesPerRank(comm.localSize())));
  return inputWarnings(c, m);
}

void printWarnings(const std::vector<std::string>& w, const Communicator& comm) {
  if (!comm.isRoot()) return;
  for (const std::string& line : w) std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

/// The run folder a checkpoint belongs to: OUT of OUT/checkpoints/ckpt_X.h5.
std::string runFolderOf(const std::string& ckpt) {
  const std::filesystem::path dir = std::filesystem::path(ckpt).parent_path();
  if (dir.filename() == "checkpoints")
    return dir.parent_path().empty() ? "." : dir.parent_path().string();
  return "";
}

/// Rank 0 decided about `out_dir`: every rank gets the verdict and throws
/// alike, a refusal (bad input, exit code 2) or an error.
void shareVerdict(std::string refusal, std::string err, const std::string& out_dir,
                  const Communicator& comm) {
  comm.broadcast(refusal, 0);
  comm.broadcast(err, 0);
  if (!refusal.empty()) throw ConfigError("--out", out_dir, refusal);
  if (!err.empty()) throw OutputError(err);
}

/// Why continuing checkpoint `info` into `out_dir`, whose history is
/// `target`, would join two runs in one history; empty when it would not.
/// Only a folder other than the checkpoint's own run folder can hold another
/// run's history (a restart in place continues its own).
std::string foreignHistory(const std::string& out_dir, const std::filesystem::path& target,
                           const CheckpointInfo& info) {
  namespace fs = std::filesystem;
  const std::string run = runFolderOf(info.path);
  std::error_code ec;
  if (!run.empty() && fs::equivalent(run, out_dir, ec)) return std::string();
  const std::string stored = storedHistoryConfig(target.string());
  if (stored.empty()) return std::string();  // an empty history, or none we can read
  uint64_t theirs = 0;
  try {
    const Config c = parseConfig(stored, {}, target.string());
    if (configHashMatches(info.config_hash, c)) return std::string();
    theirs = configHash(c);
  } catch (const ConfigError&) {
    return std::string();  // a history of another icedem version: no verdict
  }
  return "holds the history of another run (configuration hash " + hashHex(theirs) +
         ", the checkpoint's " + hashHex(info.config_hash) +
         "): continuing it there would join two runs in one history; choose another --out "
         "(the checkpoint's own history is copied there)";
}

/// A restart continues OUT/history.h5. Into a folder without one, it takes a
/// copy of the checkpoint's run history (or starts an empty one). A history
/// of another run is refused (foreignHistory).
/// With `check_only`, only the refusal: nothing is written.
void prepareHistory(const std::string& out_dir, const CheckpointInfo& info,
                    const Communicator& comm, bool check_only = false) {
  namespace fs = std::filesystem;
  std::string err, refusal;
  if (comm.isRoot()) {
    try {
      const fs::path target = fs::path(out_dir) / "history.h5";
      if (fs::exists(target)) {
        refusal = foreignHistory(out_dir, target, info);
      } else if (!check_only) {
        fs::create_directories(out_dir);
        const std::string run = runFolderOf(info.path);
        const fs::path source = run.empty() ? fs::path() : fs::path(run) / "history.h5";
        if (!source.empty() && fs::exists(source))
          fs::copy_file(source, target);
        else
          HistoryWriter empty(target.string(), HistoryAttributes{});
      }
    } catch (const std::exception& e) {
      err =
          std::string("cannot prepare the history of the restart in ") + out_dir + ": " + e.what();
    }
  }
  shareVerdict(refusal, err, out_dir, comm);
}

/// A fresh run takes `out_dir` only when it holds no run's results, or
/// replaces them when `overwrite` (rank 0 looks, every rank gets the verdict).
void claimRunFolder(const std::string& out_dir, bool overwrite, const Communicator& comm) {
  std::string refusal, err;
  if (comm.isRoot()) {
    try {
      const RunFolderContents c = inspectRunFolder(out_dir);
      if (!c.empty() && !overwrite)
        refusal = occupiedRunFolderMessage(out_dir, c);
      else if (!c.empty() && !(refusal = unsafeToClear(out_dir)).empty())
        refusal = "--overwrite: " + refusal;
      else if (!c.empty())
        clearRunFolder(out_dir);
    } catch (const std::exception& e) {
      err = std::string("cannot clear the results of the earlier run in ") + out_dir + ": " +
            e.what();
    }
  }
  shareVerdict(refusal, err, out_dir, comm);
}

/// The checkpoint a restart continues, read and verified. A file named on
/// the command line is used or refused; a folder offers its checkpoints
/// newest first, and one that does not verify (corrupt, truncated) is
/// skipped with a warning for the next older one.
/// `before` sees each candidate's header before its particles are read (the
/// case's checks: a refusal there is final, no fallback).
LoadedCheckpoint loadForRestart(const std::string& arg, const Communicator& comm,
                                const std::function<void(const CheckpointInfo&)>& before) {
  std::string list, err;
  bool named = true;
  if (comm.isRoot()) {
    try {
      for (const std::string& p : checkpointCandidates(arg, &named)) list += p + "\n";
    } catch (const CheckpointError& e) {
      err = e.what();
    }
  }
  comm.broadcast(err, 0);
  if (!err.empty()) throw CheckpointError(err);
  comm.broadcast(list, 0);
  std::vector<std::string> candidates;
  std::istringstream is(list);
  for (std::string line; std::getline(is, line);) candidates.push_back(line);
  auto load = [&](const std::string& path) {
    LoadedCheckpoint ck;
    ck.info = readCheckpointInfo(path, comm);
    before(ck.info);
    readCheckpointParticles(ck.info, comm, ck.particles);
    return ck;
  };
  if (candidates.size() == 1) return load(candidates[0]);
  std::string newest;
  for (size_t k = 0; k < candidates.size(); ++k) {
    try {
      return load(candidates[k]);
    } catch (const CheckpointError& e) {
      if (newest.empty()) newest = e.what();
      if (comm.isRoot() && k + 1 < candidates.size())
        std::printf("warning: %s; continuing from the next older checkpoint, %s\n", e.what(),
                    candidates[k + 1].c_str());
      std::fflush(stdout);
    }
  }
  throw CheckpointError(newest + " (and no older checkpoint in " + arg + " verifies either)");
}

/// The key and value that set the end time, for refusals.
std::pair<std::string, std::string> endTimeKey(const CommandOptions& o, const Config& c) {
  if (!o.end_time.empty()) return {"--end-time", o.end_time};
  std::ostringstream os;
  os << c.time.end_time;
  return {"time.end_time", os.str()};
}

/// The step a restart continues at: the checkpoint's, or with another time
/// step (--force with other ice properties) the step nearest the
/// checkpoint's time, so that time continues. Refuses an end time that is
/// not later than the checkpoint's time, and a renumbered continuation into
/// a folder whose checkpoints count the old steps.
int64_t restartStep(const Simulation& sim, const CheckpointInfo& info, const CommandOptions& o,
                    const std::string& out_dir) {
  const double dt = sim.model().dt;
  int64_t step = info.step;
  const bool other_dt = info.time_step > 0.0 && std::fabs(info.time_step - dt) > 1e-12 * dt;
  if (other_dt) step = std::llround(info.time / dt);
  if (sim.model().steps <= step) {
    const auto [key, value] = endTimeKey(o, sim.config());
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9g", info.time);
    throw ConfigError(key, value,
                      std::string("is not later than the time of the checkpoint ") + info.path +
                          " (t = " + buf +
                          " s): nothing would be computed; expected an end time "
                          "after " +
                          buf + " s");
  }
  if (other_dt) {
    if (!listCheckpoints(out_dir + "/checkpoints").empty()) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "the checkpoint's time step (%.6g s, now %.6g s)",
                    info.time_step, dt);
      throw ConfigError("--out", out_dir,
                        std::string("holds checkpoints numbered with ") + buf +
                            "; --force with another time step renumbers the steps: choose "
                            "another --out");
    }
    if (sim.comm().isRoot())
      std::printf(
          "warning: --force: the time step changes from %.6g s to %.6g s; the run continues at "
          "step %lld, t = %.9g s (the checkpoint's t = %.9g s, to within half a step)\n",
          info.time_step, dt, static_cast<long long>(step), static_cast<double>(step) * dt,
          info.time);
  }
  return step;
}

/// Runs case `c` into `out_dir`, from the start or from checkpoint `ck`.
int runCase(const Config& c, const CommandOptions& o, const std::string& out_dir,
            LoadedCheckpoint* ck, const Communicator& comm) {
  // (A restart checked its case before reading the particles.)
  if (!ck) printWarnings(checkCase(c, comm), comm);
  if (!ck) claimRunFolder(out_dir, o.overwrite, comm);
  RunOptions ro;
  ro.out_dir = out_dir;
  ro.progress = !o.quiet;
  Simulation sim(c, comm, ro);
  double read_seconds = 0.0;
  const CheckpointInfo* info = ck ? &ck->info : nullptr;
  if (info) {
    checkCheckpointFits(*info, c, sim.lattice().count(), o.force);
    prepareHistory(out_dir, *info, comm, true);  // refusals first, nothing written yet
    const int64_t step = restartStep(sim, *info, o, out_dir);
    const uint64_t mine = configHash(c);
    if (!configHashMatches(info->config_hash, c) && comm.isRoot())
      std::printf(
          "warning: --force: continuing %s (configuration hash %s) with this case (hash %s)\n",
          info->path.c_str(), hashHex(info->config_hash).c_str(), hashHex(mine).c_str());
    prepareHistory(out_dir, *info, comm);
    comm.barrier();
    const double t0 = Communicator::wtime();
    restoreCheckpoint(sim, *ck, step);
    read_seconds = comm.maxAll(Communicator::wtime() - t0);
  }
  // A stale status of an earlier end must not speak for this run.
  if (comm.isRoot()) std::remove(exitStatusPath(out_dir).c_str());
  try {
    installStopHandlers();
    sim.setup();
    if (comm.isRoot() && !o.quiet) {
      std::printf("icedem %s: %lld particles, %lld bonds, %d ranks, dt = %.4g s, %lld steps\n",
                  ICEDEM_VERSION, static_cast<long long>(sim.lattice().count()),
                  static_cast<long long>(sim.bondsInitial()), comm.size(), sim.model().dt,
                  static_cast<long long>(sim.model().steps));
      if (info)
        std::printf(
            "restarted from %s at step %lld (t = %.6g s), written on %lld ranks, read in %.3f "
            "s%s\n",
            info->path.c_str(), static_cast<long long>(info->step), info->time,
            static_cast<long long>(info->rank_count), read_seconds,
            info->checksummed ? ", checksums verified" : " (format 1: no checksums to verify)");
    }
    OutputControl control(sim, out_dir, o.quiet);
    control.start(sim, info == nullptr);
    sim.addHook([&control](Simulation& s) { return control.afterStep(s); });
    sim.run();
    control.finish(sim);
    // Summed over ranks (every rank takes part): the MPI equality tests check
    // that the runs they compare moved particles between slabs.
    const int64_t migrated = comm.sumAll(sim.timers().migrated);
    if (comm.isRoot() && !o.quiet)
      std::printf("%lld particle migrations between ranks\n", static_cast<long long>(migrated));
    const int code = control.stoppedBySignal() ? 3 : 0;
    if (comm.isRoot())
      writeExitStatus(out_dir, code,
                      code == 3
                          ? "stopped by a signal after the checkpoint " + control.lastCheckpoint()
                          : std::string("done"));
    return code;
  } catch (const OutputError& e) {
    if (comm.isRoot()) writeExitStatus(out_dir, 1, e.what());
    throw;
  }
}

}  // namespace

void checkCommandOptions(const CommandOptions& o) {
  if (!o.end_time.empty()) {
    char* end = nullptr;
    const double t = std::strtod(o.end_time.c_str(), &end);
    if (end == o.end_time.c_str() || *end != '\0' || !std::isfinite(t) || !(t > 0.0))
      throw ConfigError(
          "--end-time", o.end_time,
          "expected a duration > 0 in seconds (a finite number, e.g. --end-time 2.5)");
  }
  if (o.bench_steps < 1)
    throw ConfigError("--steps", std::to_string(o.bench_steps),
                      "expected a number of timed steps >= 1 (e.g. --steps 200)");
}

int commandInfo(const CommandOptions& o, const Communicator& comm) {
  const Config c = loadCase(o);
  const ModelParameters m = deriveModel(c);
  checkInputLimits(c, m);
  // Counted, not built: the lattice's dimensions and a few windows of it.
  const HcpLattice lat(c, m);
  int64_t bonds = 0, boundary = 0;
  lat.countAll(bonds, boundary);
  const double avail = comm.minAll(availableBytesPerRank(comm.localSize()));
  if (!comm.isRoot()) return 0;
  // What the run holds at most (with feed: the fed domain, the gids fed).
  const SheetSize size = sheetSize(c);
  const double mem = bytesPerParticle() * size.peak + 4.0 * size.gids;  // + gid map
  const double per_rank = estimatedBytesPerRank(size.peak, comm.size(), size.gids);
  std::string warn;
  for (const std::string& w : inputWarnings(c, m)) warn += (warn.empty() ? "" : " | ") + w;
  if (avail >= 0.0 && per_rank > avail) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "warning: about %.3g GB per rank on %d ranks, %.3g GB available per rank here: "
                  "a run here is refused",
                  per_rank / 1e9, comm.size(), avail / 1e9);
    warn += (warn.empty() ? "" : " | ") + std::string(buf);
  }
  if (o.json) {
    // A JSON library's output: every string escaped (a case name may hold
    // any character), numbers as numbers.
    nlohmann::ordered_json j;
    j["case"] = c.case_.name;
    j["particles"] = lat.count();
    j["bonds"] = bonds;
    j["boundary_particles"] = boundary;
    j["lattice"] = {lat.nx(), lat.ny(), lat.nz()};
    j["layers"] = lat.nz();
    j["dt"] = m.dt;
    j["dt_eq4"] = m.dt_eq4;
    j["dt_stable"] = m.dt_stable;
    j["steps"] = m.steps;
    j["end_time"] = c.time.end_time;
    j["natural_frequency_hz"] = m.pile_natural_frequency_hz;
    j["pile_fixed"] = m.pile_fixed;
    j["memory_bytes"] = std::round(mem);
    j["memory_bytes_per_rank"] = std::round(per_rank);
    j["memory_available_per_rank"] = std::round(avail);
    j["failure_model"] = modelName(c.bond.model);
    j["warning"] = warn;
    j["dt_critical"] = m.dt_critical;
    j["dt_undamped"] = m.stability.dt_undamped;
    j["dt_gershgorin"] = m.dt_gershgorin;
    j["stability_safety"] = c.time.stability_safety;
    j["omega_max"] = m.stability.omega_max;
    j["zeta_top_mode"] = m.stability.zeta_top;
    j["contact_damping_ratio"] = m.damping_ratio;
    j["bond_damping_ratio"] = m.bond_damping_ratio;
    j["guard_speed_limit"] = m.guard_speed_limit;
    j["guard_speed_floor"] = m.guard_speed_floor;
    j["lattice_thickness"] = m.lattice_thickness;
    j["mass_thickness"] = m.mass_thickness;
    j["stack_thickness"] = m.stack_thickness;
    j["feed"] = c.ice.feed;
    j["domain_length_without_feed"] = domainLengthWithoutFeed(c);
    j["domain_length_with_feed"] = domainLengthWithFeed(c);
    j["sheet_length"] = c.ice.length;
    j["particles_peak"] = std::round(size.peak);
    j["gids_by_end"] = std::round(size.gids);
    // Bytes that are not UTF-8 (a case file may hold any) become U+FFFD, never an exception.
    std::printf("%s\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  } else {
    std::printf("case                 %s\n", c.case_.name.c_str());
    std::printf(
        "particles            %lld (%d x %d x %d lattice: columns x rows x layers, "
        "boundary rows included)\n",
        static_cast<long long>(lat.count()), lat.nx(), lat.ny(), lat.nz());
    std::printf("bonds                %lld\n", static_cast<long long>(bonds));
    std::printf("boundary particles   %lld (%d rows on x-, y-, y+)\n",
                static_cast<long long>(boundary), c.ice.boundary_rows);
    std::printf(
        "time step            %.4g s; largest allowed %.4g s = %g x the damped critical %.4g s "
        "(physics.md 2)\n",
        m.dt, m.dt_stable, c.time.stability_safety, m.dt_critical);
    std::printf(
        "  its parts          top lattice mode %.4g rad/s, damping ratio %.3f: undamped 2/omega "
        "%.4g s, one-mode damped %.4g s, lattice (Bloch) %.4g s; an element on the pile contact "
        "%.4g s, on a boundary spring %.4g s; Gershgorin %.4g s, eq. 4 %.4g s (reference)\n",
        m.stability.omega_max, m.stability.zeta_top, m.stability.dt_undamped,
        m.stability.dt_one_mode, m.stability.dt_critical, m.dt_pile_contact, m.dt_boundary,
        m.dt_gershgorin, m.dt_eq4);
    std::printf(
        "damping              contacts zeta_n %.3f (restitution %g as measured), bonds zeta "
        "%.3f (bond.damping_ratio)\n",
        m.damping_ratio, c.ice.restitution, m.bond_damping_ratio);
    std::printf(
        "speed guard          an element faster than %.4g m/s stops the run: max(%g x ice.speed, "
        "run.max_speed_floor %.4g m/s) (physics.md 2.1)\n",
        m.guard_speed_limit, c.run.max_speed_factor, m.guard_speed_floor);
    std::printf(
        "ice thickness        %g m asked: %d layers, lattice thickness %.4g m (mass-equivalent "
        "%.4g m, stack height %.4g m)\n",
        c.ice.thickness, m.layers, m.lattice_thickness, m.mass_thickness, m.stack_thickness);
    std::printf("steps                %lld to t = %g s\n", static_cast<long long>(m.steps),
                c.time.end_time);
    std::printf(
        "domain length        without feed the sheet must be L >= V t_end + 2 Dp = %.4g m; with "
        "feed (ice.feed) %.4g m of domain (L = %g m of sheet to the clearing line) for any "
        "t_end (physics.md 7, 10); this case: ice.feed = %s\n",
        domainLengthWithoutFeed(c), domainLengthWithFeed(c), c.ice.length,
        c.ice.feed ? "true" : "false");
    if (m.pile_fixed)
      std::printf("pile                 fixed, diameter %g m\n", c.pile.diameter);
    else
      std::printf("pile                 diameter %g m, natural frequency %.4g Hz (%.4g rad/s)\n",
                  c.pile.diameter, m.pile_natural_frequency_hz,
                  2.0 * M_PI * m.pile_natural_frequency_hz);
    std::printf("failure model        %s\n",
                c.bond.model == FailureModel::Hybrid ? "hybrid fracture energy" : "Mohr-Coulomb");
    if (c.ice.feed)
      std::printf(
          "fed domain           at most %.4g elements at once (the domain full of intact ice to "
          "the clearing line), %.4g gids by t_end\n",
          size.peak, size.gids);
    std::printf("memory estimate      %.3g GB in all ranks, %.3g GB per rank on %d rank%s",
                mem / 1e9, per_rank / 1e9, comm.size(), comm.size() == 1 ? "" : "s");
    if (avail >= 0.0) std::printf(" (%.3g GB available per rank here)", avail / 1e9);
    std::printf("\n");
    std::istringstream ws(warn);
    for (std::string line; std::getline(ws, line, '|');) {
      const auto b = line.find_first_not_of(' '), e = line.find_last_not_of(' ');
      if (b != std::string::npos) std::printf("%s\n", line.substr(b, e - b + 1).c_str());
    }
  }
  return 0;
}

int commandRun(const CommandOptions& o, const Communicator& comm) {
  const Config c = loadCase(o);
  if (o.restart.empty()) return runCase(c, o, o.out_dir, nullptr, comm);
  printWarnings(checkCase(c, comm), comm);
  LoadedCheckpoint ck = loadForRestart(o.restart, comm, [](const CheckpointInfo&) {});
  return runCase(c, o, o.out_dir, &ck, comm);
}

int commandRestart(const CommandOptions& o, const Communicator& comm) {
  Config c;
  LoadedCheckpoint ck = loadForRestart(o.restart, comm, [&](const CheckpointInfo& info) {
    c = parseConfig(info.config, optionOverrides(o), info.path + " (stored configuration)");
    printWarnings(checkCase(c, comm), comm);
  });
  std::string out = o.out_dir;
  if (out.empty()) out = runFolderOf(ck.info.path);
  if (out.empty()) out = "out";
  return runCase(c, o, out, &ck, comm);
}

int commandBench(const CommandOptions& o, const Communicator& comm) {
  const Config c = loadCase(o);
  printWarnings(checkCase(c, comm), comm);
  RunOptions ro;
  ro.write_history = false;
  ro.progress = false;
  Simulation sim(c, comm, ro);
  sim.setup();
  // Warm-up, then the timed steps.
  for (int k = 0; k < 10; ++k) sim.step();
  comm.barrier();
  const StepTimers before = sim.timers();
  const double t0 = Communicator::wtime();
  const std::clock_t c0 = std::clock();
  for (long k = 0; k < o.bench_steps; ++k) sim.step();
  // Rank 0's processor time (all its threads): on a shared machine the
  // rate per processor second is less disturbed by the other jobs than the
  // wall rate.
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  comm.barrier();
  const double wall = Communicator::wtime() - t0;
  const StepTimers& after = sim.timers();
  if (comm.isRoot()) {
    const double ps =
        static_cast<double>(sim.lattice().count()) * static_cast<double>(o.bench_steps) / wall;
    std::printf("case %s: %lld particles, %d ranks, %ld steps in %.3f s\n", c.case_.name.c_str(),
                static_cast<long long>(sim.lattice().count()), comm.size(), o.bench_steps, wall);
    std::printf(
        "rank 0 time: compute %.3f s, communication %.3f s, rebuilds %.3f s (%lld), %lld rebuild "
        "checks, %lld bound misses\n",
        after.compute - before.compute, after.comm - before.comm, after.rebuild - before.rebuild,
        static_cast<long long>(after.rebuilds - before.rebuilds),
        static_cast<long long>(after.checks - before.checks),
        static_cast<long long>(after.check_bound_misses - before.check_bound_misses));
    std::printf("load imbalance (busiest rank / mean): %.3f\n", sim.imbalance());
    // Which of the CPU sweep's paths ran (the same bits, not the same speed).
    if (c.run.backend == BackendKind::Cpu)
      std::printf("CPU bonds %d at a time (ICEDEM_CPU_LANES; 4: the AVX2 sweep)\n",
                  sim.particles().bondLanes());
    std::printf("rank 0 processor time %.3f s: %.4g particle-steps per processor second\n", cpu,
                static_cast<double>(sim.lattice().count()) * static_cast<double>(o.bench_steps) /
                    (cpu * comm.size()));
    std::printf("particle-steps/s: %.4g\n", ps);
  }
  return 0;
}

}  // namespace icedem
