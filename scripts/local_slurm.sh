#!/bin/sh
# A real single-node SLURM from Debian's packages (slurmctld, slurmd, slurm-client), for the
# SLURM backend's tests (recipe: ../shared/notes/local-slurm.md). Runs as root, no systemd.
#   scripts/local_slurm.sh start BASE [MAX_ARRAY_SIZE]   writes BASE/slurm.conf, starts, waits idle
#   scripts/local_slurm.sh stop BASE                     stops both daemons by their pid files
# Then point SLURM_CONF at BASE/slurm.conf.
set -eu
cmd=${1:?start or stop}
base=${2:?BASE folder}
case "$cmd" in
start)
  max_array=${3:-10001}
  mkdir -p "$base/state" "$base/spool" "$base/run" "$base/log"
  cpus=$(nproc)
  cat > "$base/slurm.conf" <<CONF
ClusterName=craterlab
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/none
CredType=cred/none
SlurmctldPort=6817
SlurmdPort=6818
StateSaveLocation=$base/state
SlurmdSpoolDir=$base/spool
SlurmctldPidFile=$base/run/slurmctld.pid
SlurmdPidFile=$base/run/slurmd.pid
SlurmctldLogFile=$base/log/slurmctld.log
SlurmdLogFile=$base/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$base/log/jobcomp.txt
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MaxArraySize=$max_array
NodeName=localhost NodeHostname=localhost CPUs=$cpus RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$base/slurm.conf"
  slurmctld -f "$SLURM_CONF"
  slurmd -f "$SLURM_CONF" -N localhost
  i=0
  until [ "$(sinfo -h -n localhost -o %t 2>/dev/null)" = idle ]; do
    i=$((i + 1))
    if [ $i -gt 120 ]; then echo "local SLURM did not come up; see $base/log" >&2; exit 1; fi
    sleep 0.5
  done
  ;;
stop)
  for f in "$base/run/slurmd.pid" "$base/run/slurmctld.pid"; do
    [ -f "$f" ] && kill -TERM "$(cat "$f")" 2>/dev/null || true
  done
  ;;
*) echo "usage: $0 start|stop BASE [MAX_ARRAY_SIZE]" >&2; exit 2 ;;
esac
