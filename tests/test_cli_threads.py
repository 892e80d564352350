"""The CLI runs numpy's BLAS on one thread unless the user set a thread count
(:func:`fowtfd.cli.main._one_blas_thread`; why: its docstring)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

_PROBE = """
import contextlib, io, json, sys
from fowtfd.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    main(["config", "--json"])
from threadpoolctl import threadpool_info
print(json.dumps([i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]))
"""


def _blas_threads(env_extra: dict) -> list[int]:
    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")}
    env.update(env_extra)
    proc = subprocess.run([sys.executable, "-c", _PROBE], capture_output=True, text=True,
                          env=env, timeout=120)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def test_cli_blas_runs_on_one_thread():
    assert _blas_threads({}) and set(_blas_threads({})) == {1}


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="one CPU: BLAS has one thread anyway")
def test_a_thread_count_the_user_set_is_kept():
    assert set(_blas_threads({"OPENBLAS_NUM_THREADS": "2"})) == {2}
