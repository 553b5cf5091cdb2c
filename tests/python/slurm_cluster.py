"""A throw-away one-node Slurm cluster on this machine (munged, slurmctld, slurmd from Debian),
with its own key, sockets, spool folders and ports, for testing the Slurm backend for real."""

import os
import shutil
import socket
import subprocess
import time
from pathlib import Path


def available():
    return os.geteuid() == 0 and all(shutil.which(b) for b in
                                     ("munged", "mungekey", "slurmctld", "slurmd", "sbatch"))


class SlurmCluster:
    def __init__(self, folder):
        self.dir = Path(folder)
        self.env = {}

    def __enter__(self):
        d = self.dir
        for sub in ("state", "spool"):
            (d / sub).mkdir(parents=True, exist_ok=True)
        host = socket.gethostname()
        cpus = os.cpu_count() or 1
        (d / "slurm.conf").write_text(f"""ClusterName=marltest
SlurmctldHost={host}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={d}/munge.sock
StateSaveLocation={d}/state
SlurmdSpoolDir={d}/spool
SlurmctldPidFile={d}/slurmctld.pid
SlurmdPidFile={d}/slurmd.pid
SlurmctldLogFile={d}/slurmctld.log
SlurmdLogFile={d}/slurmd.log
SlurmctldPort=16917
SlurmdPort=16918
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
NodeName={host} CPUs={cpus} State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
""")
        self.env = {"SLURM_CONF": str(d / "slurm.conf")}
        env = dict(os.environ, **self.env)
        subprocess.run(["mungekey", "--create", "--keyfile", str(d / "munge.key"), "--force"],
                       check=True, capture_output=True)
        os.chmod(d / "munge.key", 0o600)
        subprocess.run(["munged", "--force", f"--socket={d}/munge.sock",
                        f"--key-file={d}/munge.key", f"--pid-file={d}/munged.pid",
                        f"--log-file={d}/munged.log", f"--seed-file={d}/munged.seed"],
                       check=True, capture_output=True)
        subprocess.run(["slurmctld"], check=True, env=env, capture_output=True)
        subprocess.run(["slurmd"], check=True, env=env, capture_output=True)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            out = subprocess.run(["sinfo", "-h", "-o", "%t"], env=env, capture_output=True,
                                 text=True).stdout.split()
            if out and out[0] in ("idle", "mix", "alloc"):
                return self
            time.sleep(1)
        self.__exit__(None, None, None)
        raise RuntimeError("the test Slurm cluster did not come up; see " + str(d))

    def __exit__(self, *exc):
        for name in ("slurmd", "slurmctld", "munged"):
            pid_file = self.dir / f"{name}.pid"
            try:
                pid = int(pid_file.read_text().strip())
                os.kill(pid, 15)
            except (OSError, ValueError):
                pass
        time.sleep(1)
        return False
