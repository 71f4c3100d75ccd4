"""Cover campaigns at scale: finish, survive kill -9, speed-up with --jobs 2, same rows on a dask cluster.

Runs ``antpath cover-bench --generate N --seed S --radius-m 0.15,0.3 --order aco,nn2opt`` (N
generated plans x 2 radii x 2 orderings) four ways, each as its own command in its own folder:

1. ``--jobs 1`` (the reference rows);
2. ``--jobs 2`` (the speed-up: campaign seconds of 1 over 2, plan generation apart);
3. ``--jobs 2``, SIGKILLed (the whole process group) once a third of the rows are in, then
   ``--resume``: no key lost or doubled, and the rows equal the reference;
4. ``--scheduler tcp://127.0.0.1:PORT`` against a ``dask scheduler`` and two ``dask worker``
   processes (one thread each) started here, on 127.0.0.1 only: the rows equal the reference.

The machine is shared, so every phase says how busy it was: the CPU the phase's own
processes used, and what the rest of the machine used meanwhile (from /proc/stat), in cores.
Nothing is asserted; the script prints what it measured.

    python benchmarks/cover_bench.py                 # 100 plans (about 10 minutes on 2 quiet cores)
    python benchmarks/cover_bench.py --plans 20      # a quicker look
    python benchmarks/cover_bench.py --plans 20 --phases jobs2 --repeat 4   # the speed-up alone, 4 times
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from antpath.experiments.campaign import read_rows
from antpath.experiments.cover_bench import comparable

RADII, ORDERS = "0.15,0.3", "aco,nn2opt"


def cpu_jiffies() -> tuple[float, float]:
    """(busy, total) CPU seconds of the whole machine since boot, from /proc/stat."""
    fields = [float(v) for v in Path("/proc/stat").read_text().split("\n")[0].split()[1:]]
    tick = os.sysconf("SC_CLK_TCK")
    idle = fields[3] + fields[4]  # idle + iowait
    return (sum(fields) - idle) / tick, sum(fields) / tick


def children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


class Phase:
    """Wall time, this phase's CPU, and the CPU the rest of the machine used meanwhile."""

    def __init__(self, name: str, extra_cpu=lambda: 0.0) -> None:
        self.name, self.extra_cpu = name, extra_cpu

    def __enter__(self):
        self.t0, self.c0, self.e0 = time.monotonic(), children_cpu(), self.extra_cpu()
        self.b0, _ = cpu_jiffies()
        return self

    def __exit__(self, *exc) -> None:
        self.wall = time.monotonic() - self.t0
        busy = cpu_jiffies()[0] - self.b0
        self.own = children_cpu() - self.c0 + self.extra_cpu() - self.e0
        self.others = max(0.0, busy - self.own) / self.wall  # cores the rest of the machine kept busy


def command(out: Path, plans: int, seed: int, *extra: str) -> list[str]:
    return [sys.executable, "-m", "antpath", "cover-bench", "--generate", str(plans), "--seed", str(seed),
            "--radius-m", RADII, "--order", ORDERS, "--out", str(out), "--no-progress", *extra]


def campaign_seconds(stdout: str) -> float:
    found = re.search(r"run now in ([0-9.]+) s", stdout)
    return float(found.group(1)) if found else float("nan")


def run(argv: list[str]) -> str:
    done = subprocess.run(argv, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(argv)} failed ({done.returncode}):\n{done.stderr}")
    return done.stdout


def killed_then_resumed(out: Path, plans: int, seed: int, total: int) -> tuple[int, str]:
    """Start the campaign, SIGKILL its group once a third of the rows are in, resume it; rows before the kill."""
    csv = out / "runs.csv"
    proc = subprocess.Popen(command(out, plans, seed, "--jobs", "2"), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    while proc.poll() is None and not (csv.exists() and csv.read_bytes().count(b"\n") > total // 3):
        time.sleep(0.01)
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    before = len(read_rows(csv)) if csv.exists() else 0
    return before, run(command(out, plans, seed, "--jobs", "2", "--resume"))


class DaskCluster:
    """A ``dask scheduler`` and two one-thread ``dask worker`` processes on 127.0.0.1, ended by PID."""

    def __init__(self, folder: Path) -> None:
        self.file = folder / "scheduler.json"
        bin_dir = Path(sys.executable).parent
        dask = str(bin_dir / "dask") if (bin_dir / "dask").exists() else shutil.which("dask") or "dask"
        self.procs = [subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                        "--scheduler-file", str(self.file)], stdout=subprocess.DEVNULL,
                                       stderr=subprocess.DEVNULL, start_new_session=True)]
        while not self.file.exists():
            time.sleep(0.1)
        for _ in range(2):
            self.procs.append(subprocess.Popen(
                [dask, "worker", "--scheduler-file", str(self.file), "--nthreads", "1", "--nworkers", "1",
                 "--host", "127.0.0.1", "--no-dashboard", "--no-nanny"],
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True))
        from dask.distributed import Client

        with Client(scheduler_file=str(self.file), timeout="30s") as client:
            client.wait_for_workers(2, timeout=60)
            self.address = client.scheduler.address

    def cpu(self) -> float:
        """CPU seconds its processes have used so far (utime + stime from /proc)."""
        total = 0.0
        for p in self.procs:
            try:
                fields = Path(f"/proc/{p.pid}/stat").read_text().rsplit(")", 1)[1].split()
                total += (float(fields[11]) + float(fields[12])) / os.sysconf("SC_CLK_TCK")
            except (OSError, IndexError):
                pass
        return total

    def close(self) -> None:
        for p in reversed(self.procs):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in self.procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()


def same_rows(a: Path, b: Path) -> bool:
    return comparable(read_rows(a / "runs.csv")) == comparable(read_rows(b / "runs.csv"))


def kill_phase(root: Path, plans: int, seed: int, total: int) -> tuple:
    with Phase("kill -9, resume") as pk:
        before, out = killed_then_resumed(root / "killed", plans, seed, total)
    keys = [r["key"] for r in read_rows(root / "killed" / "runs.csv")]
    intact = len(keys) == len(set(keys)) == total
    return (pk, campaign_seconds(out), "equal to jobs 1" if same_rows(root / "jobs1", root / "killed") else "DIFFER",
            f"{before} rows before the kill; after resume {len(keys)} rows, {len(set(keys))} keys: "
            f"{'none lost or doubled' if intact else 'LOST OR DOUBLED'}")


def dask_phase(root: Path, plans: int, seed: int) -> tuple:
    cluster = DaskCluster(root)
    try:
        with Phase("dask: scheduler + 2 workers", extra_cpu=cluster.cpu) as pd:
            sd = campaign_seconds(run(command(root / "dask", plans, seed, "--scheduler", cluster.address)))
    finally:
        cluster.close()
    return pd, sd, "equal to jobs 1" if same_rows(root / "jobs1", root / "dask") else "DIFFER", ""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--plans", type=int, default=100, help="generated plans (default 100)")
    parser.add_argument("--seed", type=int, default=0, help="first plan's seed (default 0)")
    parser.add_argument("--out", help="keep the campaigns here (default: a temporary folder, removed)")
    parser.add_argument("--phases", default="jobs2,kill,dask",
                        help="phases after jobs 1 (the reference), comma-separated (default jobs2,kill,dask)")
    parser.add_argument("--repeat", type=int, default=1,
                        help="run jobs 1 and jobs 2 this many times, alternately (the best of each is the least "
                             "disturbed by other work on the machine)")
    args = parser.parse_args()
    phases = set(args.phases.split(","))
    root = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="cover_bench_"))
    root.mkdir(parents=True, exist_ok=True)
    total = args.plans * 2 * 2
    print(f"{args.plans} generated plans (seeds {args.seed}..{args.seed + args.plans - 1}) x radii {RADII} m x "
          f"orderings {ORDERS} = {total} runs; {os.cpu_count()} cores; load average before: "
          f"{Path('/proc/loadavg').read_text().split()[:3]}")
    lines, ones, twos = [], [], []
    for r in range(args.repeat if "jobs2" in phases else 1):
        # alternated, so a burst of the machine's other work falls on both alike
        tag = "" if r == 0 else f"_{r}"
        with Phase(f"jobs 1{' #' + str(r + 1) if args.repeat > 1 else ''}") as p1:
            ones.append(campaign_seconds(run(command(root / f"jobs1{tag}", args.plans, args.seed, "--jobs", "1"))))
        lines.append((p1, ones[-1], "reference" if r == 0 else
                      ("equal to jobs 1" if same_rows(root / "jobs1", root / f"jobs1{tag}") else "DIFFER"), ""))
        if "jobs2" not in phases:
            break
        with Phase(f"jobs 2{' #' + str(r + 1) if args.repeat > 1 else ''}") as p2:
            twos.append(campaign_seconds(run(command(root / f"jobs2{tag}", args.plans, args.seed, "--jobs", "2"))))
        lines.append((p2, twos[-1], "equal to jobs 1" if same_rows(root / "jobs1", root / f"jobs2{tag}") else "DIFFER",
                      ""))
    if "kill" in phases:
        lines.append(kill_phase(root, args.plans, args.seed, total))
    if "dask" in phases:
        lines.append(dask_phase(root, args.plans, args.seed))
    print("\n| phase | wall s | campaign s | own CPU s | other load (cores) | rows | note |\n|---|---|---|---|---|---|---|")
    for phase, seconds, rows, note in lines:
        print(f"| {phase.name} | {phase.wall:.1f} | {seconds:.1f} | {phase.own:.1f} | {phase.others:.2f} | {rows} "
              f"| {note} |")
    if twos:
        pairs = ", ".join(f"{a / b:.2f}x" for a, b in zip(ones, twos))
        print(f"\nspeed-up, campaign seconds jobs 1 / jobs 2: {pairs}; best of each: {min(ones) / min(twos):.2f}x "
              "(target >= 1.7x)")
    print(f"load average after: {Path('/proc/loadavg').read_text().split()[:3]}")
    if not args.out:
        shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    main()
