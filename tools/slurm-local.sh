#!/usr/bin/env bash
# A real single-node Slurm cluster on this machine, from Debian's packages, for `make test-slurm`.
# Usage: tools/slurm-local.sh start | stop | status | wait [--timeout S] JOBID...
#
#   start   (root) installs what is missing of slurmctld slurmd slurm-client munge (no
#           recommends), makes a munge key if there is none, starts munged, writes a minimal
#           slurm.conf, starts slurmctld and slurmd as root without systemd and waits until the
#           node is idle. Already running: says so, exits 0. Not root and not running: exits 77.
#           Any daemon not up in time: prints the log tails, exits 1.
#   stop    cancels this cluster's jobs, shuts slurmctld and slurmd down (then TERM/KILL by pid
#           file), stops munged if `start` started it. Nothing running: exits 0.
#   status  the daemons, `sinfo` and `squeue`; exits 0 when the node answers, 3 when it does not.
#   wait    polls `squeue` until the jobs have left the queue, then prints each job's (each array
#           task's) final state from `scontrol show job`; exits 0 only if all ended COMPLETED,
#           1 if one did not, 124 on timeout.
#
# Everything lives under $ARMSIM_SLURM_DIR (default /tmp/armsim-slurm): etc/slurm.conf, state/,
# spool/, run/ (pid files), log/ (slurmctld.log, slurmd.log, apt.log). /etc/slurm/slurm.conf
# is made a symlink to that conf when there is none, so plain `sbatch` finds the cluster (`stop`
# removes the link); otherwise export SLURM_CONF=$ARMSIM_SLURM_DIR/etc/slurm.conf.
#
# Environment: ARMSIM_SLURM_DIR; ARMSIM_SLURM_START_TIMEOUT (s, default 60: munged, slurmctld,
# node idle, each); ARMSIM_SLURM_WAIT_TIMEOUT (s, default 900, or wait --timeout);
# ARMSIM_SLURM_APT_TIMEOUT (s, default 600, for apt-get update and install each).
set -uo pipefail

base=${ARMSIM_SLURM_DIR:-/tmp/armsim-slurm}
conf=$base/etc/slurm.conf
start_timeout=${ARMSIM_SLURM_START_TIMEOUT:-60}
wait_timeout=${ARMSIM_SLURM_WAIT_TIMEOUT:-900}
apt_timeout=${ARMSIM_SLURM_APT_TIMEOUT:-600}
packages=(slurmctld slurmd slurm-client munge)
system_conf=/etc/slurm/slurm.conf
munge_socket=/run/munge/munge.socket.2
# the client commands read this; a daemon that does not answer makes them give up after
# MessageTimeout, and `timeout` bounds them anyway
export SLURM_CONF=$conf

say() { echo "slurm-local: $*"; }
warn() { echo "slurm-local: $*" >&2; }
# tails: the last lines of every log under $base/log, for a failure message
tails() {
  local f
  for f in "$base"/log/slurmctld.log "$base"/log/slurmd.log "$base"/log/munged.out /var/log/munge/munged.log; do
    [ -s "$f" ] || continue
    echo "----- tail of $f -----" >&2
    tail -n 25 "$f" >&2
  done
}
die() {  # die MESSAGE: the message, the log tails, stop what was started, exit 1
  warn "$*"
  tails
  warn "stopping what was started; logs stay in $base/log/"
  cmd_stop >/dev/null 2>&1
  exit 1
}
# pid_alive PIDFILE: the process named in PIDFILE runs, and is the daemon the file is named
# after (slurmctld.pid, slurmd.pid, munged.*), not whatever took a stale pid after a reboot
pid_alive() {
  local pid name comm
  [ -r "$1" ] || return 1
  pid=$(tr -dc '0-9' <"$1")
  name=$(basename "$1")
  name=${name%%.*}
  # not kill -0: that fails on root's processes for other users
  [ -n "$pid" ] && comm=$(cat "/proc/$pid/comm" 2>/dev/null) && [ "${comm#"$name"}" != "$comm" ]
}
# node_state: the node's state as sinfo prints it (idle, mix, alloc, down*, …), empty if no answer
node_state() {
  # without a slurmctld, sinfo would spend ~10 s retrying before it gives up
  [ -r "$conf" ] && pid_alive "$base/run/slurmctld.pid" || return 0
  timeout 15 sinfo -h -N -o '%t' 2>/dev/null | head -n 1
}
is_up() {
  case $(node_state) in
    idle* | mix* | alloc* | comp*) return 0 ;;
    *) return 1 ;;
  esac
}
munge_ok() { timeout 10 munge -n -S "$munge_socket" 2>/dev/null | timeout 10 unmunge -S "$munge_socket" >/dev/null 2>&1; }

install_packages() {
  local missing=() pkg st=0 own_policy=
  for pkg in "${packages[@]}"; do
    # grep without -q reads all its input, so pipefail never sees a SIGPIPE'd dpkg-query
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep 'install ok installed' >/dev/null ||
      missing+=("$pkg")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  say "installing ${missing[*]} (apt-get, no recommends)"
  export DEBIAN_FRONTEND=noninteractive
  # The packages' postinst would start munge/slurmctld/slurmd through their init scripts; this
  # script starts them itself, so keep dpkg from starting anything while it installs.
  if [ ! -e /usr/sbin/policy-rc.d ]; then
    printf '#!/bin/sh\n# temporary, from armsim tools/slurm-local.sh\nexit 101\n' >/usr/sbin/policy-rc.d
    chmod 755 /usr/sbin/policy-rc.d
    own_policy=1
  fi
  timeout "$apt_timeout" apt-get -q update </dev/null >"$base/log/apt.log" 2>&1 || st=$?
  if [ "$st" -eq 0 ]; then
    timeout "$apt_timeout" apt-get -q install -y --no-install-recommends \
      -o DPkg::Lock::Timeout=120 "${missing[@]}" </dev/null >>"$base/log/apt.log" 2>&1 || st=$?
  fi
  [ -n "$own_policy" ] && rm -f /usr/sbin/policy-rc.d
  if [ "$st" -ne 0 ]; then
    tail -n 20 "$base/log/apt.log" >&2
    warn "apt-get failed (exit $st) installing ${missing[*]}; full log in $base/log/apt.log"
    exit 1
  fi
}

start_munge() {
  local i
  if [ ! -s /etc/munge/munge.key ]; then
    say "creating /etc/munge/munge.key"
    mkdir -p /etc/munge
    mungekey --create --keyfile=/etc/munge/munge.key || die "mungekey --create failed"
  fi
  # munged insists on these owners and modes
  chown munge:munge /etc/munge /etc/munge/munge.key /var/lib/munge /var/log/munge
  chmod 0700 /etc/munge
  chmod 0400 /etc/munge/munge.key
  munge_ok && return 0
  mkdir -p /run/munge
  chown munge:munge /run/munge
  chmod 0755 /run/munge
  rm -f "$base/run/munged.ours"
  # munged daemonises itself; it runs as the munge user, as the Debian init script has it
  timeout 30 runuser -u munge -- /usr/sbin/munged --socket="$munge_socket" \
    --pid-file=/run/munge/munged.pid >>"$base/log/munged.out" 2>&1 ||
    die "munged failed to start"
  cp /run/munge/munged.pid "$base/run/munged.ours" 2>/dev/null
  for ((i = 0; i < start_timeout * 2; i++)); do
    munge_ok && return 0
    sleep 0.5
  done
  die "munged does not answer on $munge_socket after ${start_timeout}s"
}

write_conf() {
  local host cpus mem
  host=$(hostname -s)
  cpus=$(nproc)
  mem=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 }' /proc/meminfo)
  mkdir -p "$base"/{etc,state,spool/slurmd,run,log}
  # rewritten on every start: the hostname, CPUs and memory are the machine's of the moment
  cat >"$conf.new" <<EOF
# Written by armsim tools/slurm-local.sh for a single-node test cluster; rewritten on each start.
ClusterName=armsim
# "localhost" is replaced by this host's short name for the controller, and clients reach it on
# 127.0.0.1: nothing depends on the container's hostname resolving
SlurmctldHost=localhost
# daemons and state as root (the default, spelt out: the folders below are root's)
SlurmUser=root
StateSaveLocation=$base/state
SlurmdSpoolDir=$base/spool/slurmd
SlurmctldPidFile=$base/run/slurmctld.pid
SlurmdPidFile=$base/run/slurmd.pid
SlurmctldLogFile=$base/log/slurmctld.log
SlurmdLogFile=$base/log/slurmd.log
# no cgroups in a container: track job processes through /proc, no task binding
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
# no slurmdbd, no accounting (both the defaults, spelt out)
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
# no mail from a test cluster (the default, /bin/mail, is not installed)
MailProg=/bin/true
# allocate cores, not whole nodes: array tasks share the node
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
# trust CPUs and RealMemory below rather than draining the node over a topology mismatch
SlurmdParameters=config_overrides
# no slurmdbd, so no sacct: keep finished jobs in slurmctld (scontrol show job) for an hour
MinJobAge=3600
# a job whose afterok dependency can never be met is cancelled instead of pending forever
DependencyParameters=kill_invalid_depend
# a node that registers with a valid configuration goes back into service by itself
ReturnToService=2
# the node is this host (slurmd -N), reached on the loopback
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
  mv "$conf.new" "$conf"
  # plain `sbatch` (the generated submit.sh) reads /etc/slurm/slurm.conf
  mkdir -p /etc/slurm
  if [ -L "$system_conf" ] || [ ! -e "$system_conf" ]; then
    ln -sfn "$conf" "$system_conf"
  elif [ "$(readlink -f "$system_conf")" != "$conf" ]; then
    warn "$system_conf exists and is not ours: clients need SLURM_CONF=$conf"
  fi
}

cmd_start() {
  local i st host f
  if is_up; then
    say "already running (node $(node_state)); conf $conf"
    return 0
  fi
  if [ "$(id -u)" -ne 0 ]; then
    warn "not running, and starting it needs root (apt-get, munged, slurmd as root)"
    exit 77
  fi
  mkdir -p "$base"/{etc,state,spool,run,log}
  # this start's logs only, so that the tails on failure are about it (the last ones are kept)
  for f in "$base"/log/{slurmctld,slurmd,munged}.{log,out}; do
    [ -e "$f" ] && mv -f "$f" "$f.prev"
  done
  install_packages
  start_munge
  write_conf
  host=$(hostname -s)
  if ! pid_alive "$base/run/slurmctld.pid"; then
    # -c: start from a clean state (no jobs from an earlier run); daemonises itself
    timeout 30 slurmctld -c -f "$conf" || die "slurmctld failed to start"
  fi
  if ! pid_alive "$base/run/slurmd.pid"; then
    timeout 30 slurmd -f "$conf" -N "$host" || die "slurmd failed to start"
  fi
  for ((i = 0; i < start_timeout; i++)); do
    is_up && break
    pid_alive "$base/run/slurmctld.pid" || die "slurmctld exited"
    pid_alive "$base/run/slurmd.pid" || die "slurmd exited"
    sleep 1
  done
  st=$(node_state)
  if ! is_up; then
    timeout 15 scontrol show node "$host" >&2 2>/dev/null
    die "node $host not idle after ${start_timeout}s (state: ${st:-no answer from slurmctld})"
  fi
  say "running: node $host $st, partition debug, $(nproc) CPUs; conf $conf, logs $base/log/"
}

# read_pid PIDFILE: the pid in it if that process runs, else nothing
read_pid() { pid_alive "$1" && tr -dc '0-9' <"$1"; }
# any_alive PID...: one of them still runs
any_alive() {
  local pid
  for pid in "$@"; do
    [ -d "/proc/$pid" ] && return 0
  done
  return 1
}
# end_pids NAME GRACE_S PID...: give the processes GRACE_S to exit, then SIGTERM and 15 s, then
# SIGKILL
end_pids() {
  local name=$1 grace=$2 i
  shift 2
  [ $# -gt 0 ] || return 0
  for ((i = 0; i < grace * 2; i++)); do
    any_alive "$@" || return 0
    sleep 0.5
  done
  kill -TERM "$@" 2>/dev/null
  for ((i = 0; i < 30; i++)); do
    any_alive "$@" || return 0
    sleep 0.5
  done
  warn "$name (pid $*) ignored SIGTERM; killing it"
  kill -KILL "$@" 2>/dev/null
}

cmd_stop() {
  local i jobs ctld slurmd munged=
  # the pids now: slurmctld removes its pid file before it has finished exiting
  ctld=$(read_pid "$base/run/slurmctld.pid")
  slurmd=$(read_pid "$base/run/slurmd.pid")
  [ -r "$base/run/munged.ours" ] && munged=$(read_pid "$base/run/munged.ours")
  if [ -n "$ctld" ]; then
    jobs=$(timeout 15 squeue -h -o '%i' 2>/dev/null | tr '\n' ' ')
    if [ -n "${jobs// /}" ]; then
      say "cancelling jobs: $jobs"
      # shellcheck disable=SC2086 # one word per job id
      timeout 15 scancel $jobs 2>/dev/null
      for ((i = 0; i < 20; i++)); do
        [ -z "$(timeout 15 squeue -h -o '%i' 2>/dev/null)" ] && break
        sleep 0.5
      done
    fi
    # shuts down slurmctld and every slurmd it knows (end_pids waits for them)
    timeout 15 scontrol shutdown >/dev/null 2>&1
  fi
  # shellcheck disable=SC2086 # each empty when not running
  {
    end_pids slurmd 15 $slurmd
    end_pids slurmctld 15 $ctld
    end_pids munged 0 $munged
  }
  rm -f "$base/run/slurmctld.pid" "$base/run/slurmd.pid" "$base/run/munged.ours"
  if [ -L "$system_conf" ] && [ "$(readlink "$system_conf")" = "$conf" ]; then
    rm -f "$system_conf"
  fi
  say "stopped"
}

cmd_status() {
  local d
  for d in slurmctld slurmd; do
    if pid_alive "$base/run/$d.pid"; then
      say "$d running (pid $(tr -dc '0-9' <"$base/run/$d.pid"))"
    else
      say "$d not running"
    fi
  done
  if munge_ok; then say "munged answers"; else say "munged does not answer"; fi
  if is_up; then
    timeout 15 sinfo
    timeout 15 squeue
    return 0
  fi
  say "node not up (state: $(node_state))"
  return 3
}

# final states of each job id (array tasks one by one), "ID STATE EXITCODE REASON" per line
job_states() {
  local id line
  for id in "$@"; do
    line=$(timeout 15 scontrol show job -o "$id" 2>/dev/null)
    if [ -z "$line" ]; then
      echo "$id UNKNOWN - not-found"
      continue
    fi
    awk '{
      id = ""; task = ""; state = ""; ec = ""; reason = ""
      for (i = 1; i <= NF; i++) {
        split($i, kv, "=")
        if (kv[1] == "JobId") id = kv[2]
        else if (kv[1] == "ArrayJobId") aid = kv[2]
        else if (kv[1] == "ArrayTaskId") task = kv[2]
        else if (kv[1] == "JobState") state = kv[2]
        else if (kv[1] == "ExitCode") ec = kv[2]
        else if (kv[1] == "Reason") reason = kv[2]
      }
      print (task != "" ? aid "_" task : id), state, ec, reason
    }' <<<"$line"
  done
}

cmd_wait() {
  local ids=() left t0 now bad=0 id state ec reason
  while [ $# -gt 0 ]; do
    case $1 in
      --timeout) wait_timeout=$2; shift 2 ;;
      --timeout=*) wait_timeout=${1#*=}; shift ;;
      *) ids+=("${1%%;*}"); shift ;;  # "JOBID;CLUSTER" from sbatch --parsable
    esac
  done
  [ ${#ids[@]} -gt 0 ] || { warn "wait: no job ids"; exit 2; }
  t0=$(date +%s)
  while :; do
    # jobs still pending, running, completing, …; finished ones are not listed by default
    left=$(timeout 15 squeue -h -o '%i %T %r' -j "$(IFS=,; echo "${ids[*]}")" 2>/dev/null)
    [ -z "$left" ] && break
    # with kill_invalid_depend this is cancelled anyway; do not wait for it regardless
    if grep -q 'DependencyNeverSatisfied' <<<"$left" && ! grep -qv 'DependencyNeverSatisfied' <<<"$left"; then
      warn "only jobs whose dependency can never be met are left:"
      echo "$left" >&2
      break
    fi
    now=$(date +%s)
    if [ $((now - t0)) -ge "$wait_timeout" ]; then
      warn "jobs ${ids[*]} still queued after ${wait_timeout}s:"
      echo "$left" >&2
      exit 124
    fi
    sleep 1
  done
  say "waited $(($(date +%s) - t0))s for ${ids[*]}; final states:"
  while read -r id state ec reason; do
    echo "$id $state exit=$ec${reason:+ reason=$reason}"
    [ "$state" = COMPLETED ] || bad=1
  done < <(job_states "${ids[@]}" | sort -t_ -k1,1n -k2,2n)
  return $bad
}

case ${1:-} in
  start) cmd_start ;;
  stop) cmd_stop ;;
  status) cmd_status ;;
  wait) shift; cmd_wait "$@" ;;
  -h | --help) sed -n '2,/^set -uo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//' ;;
  *)
    warn "usage: $0 start | stop | status | wait [--timeout S] JOBID..."
    exit 2
    ;;
esac
