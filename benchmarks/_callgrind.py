"""Instructions per call of one function of a benchmark harness, counted by valgrind's callgrind
(repeatable on a noisy machine), shared by the observer benchmarks."""

import re
import shutil
import subprocess


def instructions_per_call(exe, function: str, calls: int, out_file) -> float | None:
    """Inclusive instructions of ``function`` over ``exe calls``, divided by ``calls``; None when
    valgrind is missing or cannot run the binary (e.g. -march=native instructions: SIGILL)."""
    if not shutil.which("valgrind"):
        return None
    proc = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out_file}",
                           str(exe), str(calls)], capture_output=True)
    if proc.returncode != 0:
        return None
    ann = subprocess.run(["callgrind_annotate", "--inclusive=yes", str(out_file)],
                         capture_output=True, text=True).stdout
    for line in ann.splitlines():
        if function in line:
            return int(re.sub(r"[,\s].*", "", line.strip().replace(",", ""))) / calls
    return None


def self_instructions(out_file, patterns, calls: int) -> float | None:
    """Exclusive instructions of every function whose line in the profile ``out_file`` holds one
    of ``patterns`` (e.g. a symbol prefix or a library's name), per call."""
    ann = subprocess.run(["callgrind_annotate", "--inclusive=no", "--threshold=100",
                          str(out_file)], capture_output=True, text=True)
    if ann.returncode != 0:
        return None
    total = 0
    for line in ann.stdout.splitlines():
        if any(p in line for p in patterns) and re.match(r"\s*[\d,]+ ", line):
            total += int(line.split()[0].replace(",", ""))
    return total / calls


def build_and_measure(work, label: str, flags, sources, function: str, timed_steps: int,
                      count: bool = True, calls: int = 2000) -> tuple[float, float | None]:
    """Compile the harness ``sources`` with ``flags`` into ``work/bench_<label>``: its best of three
    timings (the harness prints ns per step for ``timed_steps``) and, if ``count``, the
    instructions per call of ``function`` (:func:`instructions_per_call`)."""
    exe = work / f"bench_{label}"
    subprocess.run(["gcc", "-std=c99", *flags, "-o", str(exe), *map(str, sources), "-lm"],
                   check=True, cwd=work)
    ns = min(float(subprocess.run([str(exe), str(timed_steps)], capture_output=True, text=True,
                                  check=True).stdout.split()[0]) for _ in range(3))
    instr = (instructions_per_call(exe, function, calls, work / f"cg_{label}.out")
             if count else None)
    return ns, instr
