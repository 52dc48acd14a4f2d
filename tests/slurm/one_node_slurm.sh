#!/usr/bin/env bash
# A one-node SLURM of the test's own: munged, slurmctld and slurmd started in
# the foreground as background children of this shell (their PIDs known),
# configured under one work folder (keys, sockets, spool, state, logs), on
# ports chosen free on the loopback, and stopped by those PIDs. Sourced by
# tests/slurm/slurm_jobs.sh; also usable by hand:
#   source tests/slurm/one_node_slurm.sh; slurm_start /tmp/s; ...; slurm_stop
# Debian's slurm-wlm 22.05: proctrack/linuxproc and task/none, so no cgroups
# and no systemd are needed; MpiDefault=none as on most sites, so the job
# templates must ask for PMIx themselves (srun --mpi=pmix).

SLURM_PIDS=()

# One free TCP port on 127.0.0.1 (bound and released: a race only with
# another process picking the same port within milliseconds).
_free_port() {
  "${ICEDEM_PYTHON:-python3}" -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

# slurm_start DIR [GPUS]: configure and start; returns 1 with a one-line
# reason in SLURM_START_ERROR when a daemon cannot start. GPUS > 0 declares
# one gpu generic resource (/dev/null as its device), so GPU templates are
# accepted on a machine without one (they are then run with BACKEND=cpu).
slurm_start() {
  local dir=$1 gpus=${2:-0}
  SLURM_START_ERROR=""
  mkdir -p "$dir"/{munge,spool,state,log}
  chmod 700 "$dir/munge"
  local host cpus ctld_port slurmd_port
  host=$(hostname -s)
  cpus=$(getconf _NPROCESSORS_ONLN)  # not nproc: it honours OMP_NUM_THREADS
  ctld_port=$(_free_port)
  slurmd_port=$(_free_port)
  # munge: a fresh key, a private socket.
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge/munge.key"
  local sock="$dir/munge/munge.socket"
  local gres_line=""
  if [ "$gpus" -gt 0 ]; then
    gres_line="Gres=gpu:$gpus"
    # Slurm drops a gpu without a device file (and wants a character device):
    # /dev/null stands in for it.
    printf 'NodeName=%s Name=gpu File=/dev/null\n' "$host" > "$dir/gres.conf"
    gpus=1
  fi
  cat > "$dir/slurm.conf" <<CONF
ClusterName=icedem-ci
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
# cred_expire: a requeued job waits this long before it may start again
# (default 120 s; 10 s keeps the test short).
AuthInfo=socket=$sock,cred_expire=10
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
MinJobAge=600
KillWait=10
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
GresTypes=gpu
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN $gres_line
PartitionName=ci Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
CONF
  export SLURM_CONF="$dir/slurm.conf"
  munged -F -f --socket="$sock" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" \
    --seed-file="$dir/munge/munged.seed" > "$dir/log/munged.out" 2>&1 &
  SLURM_PIDS+=($!)
  local i
  for i in $(seq 50); do [ -S "$sock" ] && break; sleep 0.1; done
  if [ ! -S "$sock" ]; then
    SLURM_START_ERROR="munged did not start: $(tail -n 1 "$dir/log/munged.log" "$dir/log/munged.out" 2>/dev/null | tr '\n' ' ')"
    return 1
  fi
  slurmctld -D -f "$SLURM_CONF" -i > "$dir/log/slurmctld.out" 2>&1 &
  SLURM_PIDS+=($!)
  slurmd -D -f "$SLURM_CONF" > "$dir/log/slurmd.out" 2>&1 &
  SLURM_PIDS+=($!)
  # Up when the node is idle (slurmd registered with slurmctld).
  for i in $(seq 150); do
    [ "$(sinfo -h -n "$host" -o %t 2>/dev/null)" = idle ] && return 0
    local p
    for p in "${SLURM_PIDS[@]}"; do
      if ! kill -0 "$p" 2>/dev/null; then
        SLURM_START_ERROR="a SLURM daemon exited at start: $(tail -n 2 "$dir"/log/*.out "$dir"/log/slurm*.log 2>/dev/null | grep -i -m 1 -E 'error|fatal' || echo "see $dir/log")"
        return 1
      fi
    done
    sleep 0.2
  done
  SLURM_START_ERROR="the node did not become idle within 30 s (sinfo: $(sinfo -h -o '%t %E' 2>&1 | head -n 1))"
  return 1
}

# slurm_stop: TERM to each daemon by PID (slurmd, slurmctld, munged), then KILL
# what is left after 10 s.
slurm_stop() {
  local i p
  for ((i = ${#SLURM_PIDS[@]} - 1; i >= 0; i--)); do
    kill -TERM "${SLURM_PIDS[i]}" 2>/dev/null || true
  done
  for i in $(seq 100); do
    local alive=0
    for p in "${SLURM_PIDS[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive = 0 ] && break
    sleep 0.1
  done
  for p in "${SLURM_PIDS[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  wait "${SLURM_PIDS[@]}" 2>/dev/null || true
  SLURM_PIDS=()
}
