#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for the tests of `pillarlab-cli campaign submit`:
# Debian's slurm-wlm and munge, run as root, with every file in a scratch folder.
#
#   tests/slurm/cluster.sh start DIR   munge key, munged, slurm.conf, slurmctld and slurmd; waits
#                                      until sinfo shows the node idle. Clients then need
#                                      SLURM_CONF=DIR/slurm.conf.
#   tests/slurm/cluster.sh stop DIR    stops what start started (by the pids it recorded)
#
# Without root, or without the packages, start says why in one line and exits 77 (CTest: skipped).
set -euo pipefail
cmd=${1:-}
dir=${2:-}
[ -n "$cmd" ] && [ -n "$dir" ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }
mkdir -p "$dir"
dir="$(cd "$dir" && pwd)"

stop() {
  for name in slurmd slurmctld munged; do
    if [ -f "$dir/$name.pid" ]; then
      pid=$(cat "$dir/$name.pid")
      kill "$pid" 2> /dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2> /dev/null || true
      rm -f "$dir/$name.pid"
    fi
  done
}

if [ "$cmd" = stop ]; then
  stop
  exit 0
fi
[ "$cmd" = start ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }

if [ "$(id -u)" -ne 0 ]; then
  echo "slurm tests not run: they start a one-node Slurm cluster, which needs root (this is uid $(id -u))"
  exit 77
fi
for tool in slurmctld slurmd sbatch sinfo munged mungekey; do
  command -v "$tool" > /dev/null || {
    echo "slurm tests not run: $tool is missing (apt-get install slurmctld slurmd slurm-client munge)"
    exit 77
  }
done
# slurmd (22.05) initialises its cgroup plugin even with proctrack/linuxproc and task/none.
if ! grep -qsE ' /sys/fs/cgroup cgroup2? ' /proc/mounts && ! grep -qsE ' /sys/fs/cgroup/[a-z,_]+ cgroup ' /proc/mounts; then
  echo "slurm tests not run: slurmd needs a cgroup filesystem at /sys/fs/cgroup, and none is mounted here (a chroot or a container)"
  exit 77
fi
stop  # a cluster left by an earlier start in this folder

# munge: a key, /run/munge owned by munge, munged run as munge.
mkdir -p /etc/munge /run/munge /var/lib/munge /var/log/munge
[ -s /etc/munge/munge.key ] || mungekey -c -f -k /etc/munge/munge.key
chown munge:munge /etc/munge/munge.key /run/munge /var/lib/munge /var/log/munge
chmod 0400 /etc/munge/munge.key
chmod 0755 /run/munge
rm -f /run/munge/munged.pid
runuser -u munge -- munged --force
for _ in $(seq 50); do [ -s /run/munge/munged.pid ] && break; sleep 0.1; done
cp /run/munge/munged.pid "$dir/munged.pid"

host=$(hostname -s)
cpus=$(nproc)
mkdir -p "$dir/state" "$dir/spool" "$dir/log"
cat > "$dir/slurm.conf" << EOF
ClusterName=pillarlab-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=6917
SlurmdPort=6918
AuthType=auth/munge
# A requeued job may start again cred_expire + 1 s after its requeue (Slurm default 120 s).
AuthInfo=cred_expire=10
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
JobRequeue=1
KillWait=30
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
NodeName=$host NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$dir/slurm.conf"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 150); do
  if sinfo -h -o '%t' 2> /dev/null | grep -qx idle; then
    echo "slurm: one node ($host, $cpus CPUs) idle; SLURM_CONF=$SLURM_CONF"
    exit 0
  fi
  sleep 0.2
done
echo "slurm: the node did not become idle in 30 s; logs in $dir/log" >&2
sinfo >&2 || true
tail -20 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2 || true
stop
exit 1
