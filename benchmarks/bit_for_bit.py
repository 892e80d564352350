"""Verification: do two revisions of fowtfd give the same results, bit for bit?  One JSON object.

A refactor must not change a number.  Five CLI commands run on each of two trees (``--base REV``,
``--head REV``, default: this checkout's working tree ``fowtfd/``); compared: every HDF5 dataset
(name, dtype, shape, values with NaN equal), the HDF5 attributes (reported, never failing),
every ``codegen/`` file byte for byte, ``paper/summary.md`` line by line ("Total time" masked) and
the JSON outputs key by key (timing keys and paths ignored).  A command runs in a temporary
directory (never this checkout: its ``fowtfd/`` would shadow the tree) as ``python -P -c "from
fowtfd.cli import main; ..."`` with ``PYTHONPATH=<tree>``, a fresh ``FOWTFD_CACHE`` per tree,
``SOURCE_DATE_EPOCH=1700000000`` and no BLAS thread variables (the CLI then pins one thread).
Exit 0 if the data are identical, 1 if not, 2 if a command fails.  ``--json``: on one line.
Run: ``cd /tmp && .../.venv/bin/python .../benchmarks/bit_for_bit.py --base c6cf154 --json``.
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np

REPO = Path(__file__).resolve().parents[1]
COMMANDS = {                                    # name: arguments (stdout to <name>.json)
    "paper": "study paper --out paper --json",
    "codegen": "codegen --wind 16 --out codegen --json",
    "turb_sim": "simulate --turbulence B --turbulence-seed 3 --duration 300 --out turb_sim.h5"
                " --json",
    "sim": "simulate --wind 16 --duration 300 --seed 1 --fault 1:fairlead@250 --out sim.h5 --json",
    "lin": "linearize --wind 16 --out lin.h5 --json"}
H5_FILES = ["paper/results.h5", "sim.h5", "turb_sim.h5", "lin.h5"]
JSON_FILES = [f"{k}.json" for k in COMMANDS] + ["paper/summary.json"]
BLAS_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS",
             "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")
TIMING_KEY = re.compile(r"^(seconds|.*_seconds|realtime_factor|created_utc|fowtfd_version)$")
DOC_ATTRS = ("units", "description")
TOTAL_TIME = re.compile(r"^Total time [0-9.]+ s\.?\s*$")
MAX_LIST = 60                                   # entries of a list in the output, at most
ENTRY = "import sys; from fowtfd.cli import main; sys.exit(main())"


def export_tree(rev, dest: Path) -> Path:
    """Revision ``rev`` (None: the working tree's ``fowtfd/``) in ``dest``; ``dest`` returned."""
    dest.mkdir(parents=True)
    if rev is None:
        shutil.copytree(REPO / "fowtfd", dest / "fowtfd",
                        ignore=shutil.ignore_patterns("__pycache__", "*.so"))
    else:
        archive = subprocess.run(["git", "-C", str(REPO), "archive", rev], check=True,
                                 capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(dest)], input=archive, check=True)
    return dest


def run_tree(label: str, tree: Path, work: Path) -> dict:
    """Run the five commands with ``tree``'s fowtfd in ``work``; return each one's seconds.

    One fresh cache for the five (cold for the study; the later commands reuse it, as a user's
    session does).  Stdout to ``work/<name>.json``, stderr to ``work/logs/<name>.err``."""
    (work / "logs").mkdir(parents=True)
    (work.parent / "cache").mkdir()
    env = {k: v for k, v in os.environ.items() if k not in BLAS_VARS}
    env.update(PYTHONPATH=str(tree), SOURCE_DATE_EPOCH="1700000000", COLUMNS="100",
               FOWTFD_CACHE=str(work.parent / "cache"))
    seconds = {}
    for name, args in COMMANDS.items():
        print(f"[{label} {name}] fowtfd {args}", file=sys.stderr, flush=True)
        t0 = time.perf_counter()
        with open(work / f"{name}.json", "w") as out, open(work / f"logs/{name}.err", "w") as err:
            rc = subprocess.run([sys.executable, "-P", "-c", ENTRY, *args.split()], check=False,
                                cwd=work, env=env, stdout=out, stderr=err).returncode
        seconds[name] = round(time.perf_counter() - t0, 1)
        print(f"[{label} {name}] {seconds[name]} s (exit {rc})", file=sys.stderr, flush=True)
        if rc != 0:
            print((work / f"logs/{name}.err").read_text()[-2000:], file=sys.stderr)
            raise SystemExit(2)
    shutil.rmtree(env["FOWTFD_CACHE"], ignore_errors=True)
    return {**seconds, "total": round(sum(seconds.values()), 1)}


class Normalizer:
    """Each side's directories (``roots``: base's, head's ``{placeholder: dir}``) replaced by
    placeholders in strings, and the key-by-key comparison of JSON values."""

    def __init__(self, roots):
        self.roots = roots

    def text(self, s: str, side: int) -> str:
        """``s`` (of side 0 or 1) with the directories replaced by their placeholders."""
        for placeholder, d in self.roots[side].items():
            s = s.replace(str(d), placeholder)
        return s

    def json_diffs(self, a, b, path="") -> list:
        """Key-by-key differences of two JSON values (timing keys skipped, paths normalized)."""
        if isinstance(a, dict) and isinstance(b, dict):
            out = []
            for k in (k for k in sorted(set(a) | set(b), key=str) if not TIMING_KEY.match(str(k))):
                if k in a and k in b:
                    out += self.json_diffs(a[k], b[k], f"{path}/{k}")
                else:
                    out.append(f"{path}/{k}: {'added' if k not in a else 'removed'}")
            return out
        if isinstance(a, list) and isinstance(b, list):
            out = [] if len(a) == len(b) else [f"{path}: length {len(a)} -> {len(b)}"]
            for i, (x, y) in enumerate(zip(a, b)):
                out += self.json_diffs(x, y, f"{path}[{i}]")
            return out
        if isinstance(a, str) and isinstance(b, str):
            a, b = self.text(a, 0), self.text(b, 1)
            if a == b or (a.startswith("/") and b.startswith("/")
                          and Path(a).name == Path(b).name):        # another absolute dir only
                return []
        nan = isinstance(a, float) and isinstance(b, float) and np.isnan(a) and np.isnan(b)
        if nan or (type(a) is type(b) and a == b):
            return []
        return [f"{path + ': ' if path else ''}{str(a)[:80]} -> {str(b)[:80]}"]


def same_array(a: np.ndarray, b: np.ndarray) -> bool:
    """Same dtype and shape, and equal values (NaN equal to NaN; strings as bytes)."""
    if a.dtype != b.dtype or a.shape != b.shape:
        return False
    if a.dtype.kind in "OSUV":                  # strings (h5py's variable-length: objects)
        return a.tolist() == b.tolist() if a.dtype.kind == "O" else a.tobytes() == b.tobytes()
    return bool(np.array_equal(a, b, equal_nan=a.dtype.kind in "fc"))


def _json(s: str):
    """``s`` parsed as JSON (None if it is not)."""
    try:
        return json.loads(s)
    except ValueError:
        return None


def attr_diff(norm: Normalizer, name: str, a, b) -> list:
    """The differences between two values of attribute ``name`` ([] if none or timing only)."""
    a, b = [v.decode() if isinstance(v, bytes) else v for v in (a, b)]
    if TIMING_KEY.match(name) or (isinstance(a, str) and a == b):
        return []
    if isinstance(a, str) and isinstance(b, str):
        ja, jb = _json(a), _json(b)
        both = isinstance(ja, (dict, list)) and isinstance(jb, (dict, list))
        return norm.json_diffs(ja, jb) if both else norm.json_diffs(a, b)
    return [] if same_array(np.asarray(a), np.asarray(b)) else [f"{str(a)[:80]} -> {str(b)[:80]}"]


def compare_attrs(where: str, oa, ob, norm: Normalizer, rep: dict) -> None:
    """Compare the attributes of two HDF5 objects, adding to the report ``rep``."""
    for k in sorted(set(oa.attrs) | set(ob.attrs)):
        if k not in oa.attrs and k in DOC_ATTRS:
            rep["attributes_added"] += 1
        elif (k not in oa.attrs or k not in ob.attrs) and not TIMING_KEY.match(k):
            rep["attributes_changed"].append(f"{where}@{k}: "
                                             f"{'added' if k in ob.attrs else 'removed'}")
        elif k in oa.attrs and k in ob.attrs:
            rep["attributes_changed"] += [f"{where}@{k}: {d}" for d in
                                          attr_diff(norm, k, oa.attrs[k], ob.attrs[k])]


def compare_h5(rel: str, runs: list, norm: Normalizer, rep: dict) -> None:
    """Compare file ``rel`` of both runs (datasets, attributes), adding to the report ``rep``."""
    with h5py.File(runs[0] / rel, "r") as ha, h5py.File(runs[1] / rel, "r") as hb:
        objs = [{"/": ha}, {"/": hb}]
        ha.visititems(objs[0].__setitem__)
        hb.visititems(objs[1].__setitem__)
        for n in sorted(set(objs[0]) | set(objs[1])):
            if n not in objs[0] or n not in objs[1]:
                state = "removed" if n in objs[0] else "added"
                rep["datasets_differing"].append(f"{rel}:{n} {state}")
                continue
            oa, ob = objs[0][n], objs[1][n]
            if isinstance(oa, h5py.Dataset) or isinstance(ob, h5py.Dataset):
                rep["datasets_compared"] += 1
                if not (isinstance(oa, h5py.Dataset) and isinstance(ob, h5py.Dataset)
                        and same_array(np.asarray(oa[()]), np.asarray(ob[()]))):
                    rep["datasets_differing"].append(f"{rel}:{n}")
            compare_attrs(f"{rel}:{n}", oa, ob, norm, rep)


def compare_runs(runs: list, roots: list) -> dict:
    """Compare the base and head run directories ``runs``; return the report (no verdict)."""
    norm = Normalizer(roots)
    rep = {"datasets_compared": 0, "datasets_differing": [], "codegen_files_compared": 0,
           "codegen_differing": [], "summary_md_identical": None, "summary_md_diff": [],
           "json_differing": [], "attributes_added": 0, "attributes_changed": []}
    for f in H5_FILES:
        compare_h5(f, runs, norm, rep)
    files = [{p.relative_to(r / "codegen").as_posix() for p in (r / "codegen").rglob("*")
              if p.is_file()} for r in runs]
    for f in sorted(files[0] | files[1]):
        rep["codegen_files_compared"] += 1
        if f not in files[0] or f not in files[1] or \
                (runs[0] / "codegen" / f).read_bytes() != (runs[1] / "codegen" / f).read_bytes():
            rep["codegen_differing"].append(f)
    md = [["<total time>" if TOTAL_TIME.match(ln) else norm.text(ln, i)
           for ln in (r / "paper/summary.md").read_text().splitlines()] for i, r in enumerate(runs)]
    rep["summary_md_identical"] = md[0] == md[1]
    rep["summary_md_diff"] = [f"line {i + 1}: {x!r} -> {y!r}" for i, (x, y) in
                              enumerate(zip(md[0], md[1])) if x != y][:20]
    rep["summary_md_diff"] += [f"{len(md[0])} -> {len(md[1])} lines"] * (len(md[0]) != len(md[1]))
    for f in JSON_FILES:
        d = norm.json_diffs(*(json.loads((r / f).read_text()) for r in runs))
        rep["json_differing"] += [f"{f}{x}" for x in d]
    return rep


def main(argv=None) -> int:
    """Parse the options, run both trees, compare, print the JSON object; the exit code."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--base", required=True, help="the reference revision (e.g. c6cf154)")
    ap.add_argument("--head", help="the revision to check (default: the working tree)")
    ap.add_argument("--keep", help="write the trees and outputs here and keep them")
    ap.add_argument("--json", action="store_true", help="the JSON object on one line")
    a, t_start = ap.parse_args(argv), time.perf_counter()
    top = Path(a.keep).resolve() if a.keep else Path(tempfile.mkdtemp(prefix="bit_for_bit_"))
    try:
        runs, roots, seconds = [], [], {}
        for label, rev in (("base", a.base), ("head", a.head)):
            side = top / label
            shutil.rmtree(side, ignore_errors=True)                 # a --keep DIR used before
            tree = export_tree(rev, side / "tree")
            runs.append(side / "run")
            roots.append({"<RUN>": side / "run", "<TREE>": tree, "<SIDE>": side})
            seconds[label] = run_tree(label, tree, side / "run")
        rep = compare_runs(runs, roots)
    finally:
        if not a.keep:
            shutil.rmtree(top, ignore_errors=True)
    identical = not (rep["datasets_differing"] or rep["codegen_differing"]
                     or not rep["summary_md_identical"] or rep["json_differing"])
    seconds["wall"] = round(time.perf_counter() - t_start, 1)
    for k in ("datasets_differing", "json_differing", "attributes_changed"):
        n = len(rep[k]) - MAX_LIST
        rep[k] = rep[k][:MAX_LIST] + [f"... {n} more"] * (n > 0)
    out = {"base": a.base, "head": a.head or "working tree", "identical": identical, **rep,
           "seconds": seconds}
    print(json.dumps(out) if a.json else json.dumps(out, indent=1))
    return 0 if identical else 1


if __name__ == "__main__":
    sys.exit(main())
