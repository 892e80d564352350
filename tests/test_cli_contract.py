"""The command line's contract.

1. Every command and option of the CLI before ``fowtfd/cli/`` (``tests/data/cli_inventory.json``,
   written by ``tests/data/make_cli_inventory.py`` from commit c6cf154's parser) is still
   accepted, each of its command lines parses to the same values, and ends in the same library
   call with the same arguments (the library replaced by recorders: nothing is computed), but
   for the explicit list :data:`EXPECTED_DIFFERENCES` (one spelling per concept: issue 29).
   A study is called with its settings object now; the calls are compared as the settings the
   study resolves (:func:`cli_contract_support.settings_form`).
2. Under ``--json`` every error is one JSON object on stdout with exit code 2, argparse's too;
   inputs and the output path are checked before any work; Ctrl-C ends with 130.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import cli_contract_support as ccs
from fowtfd.cli import build_parser, main
from fowtfd.cli.main import parse_args, prepare
from fowtfd.cli.study import STUDIES
from fowtfd.cli.study.options import other_options

INVENTORY = json.loads((Path(__file__).parent / "data" / "cli_inventory.json").read_text())
CASES = INVENTORY["cases"]
#: study -> {destination of before: destination now}
RENAMED = {"turbulence": {"winds_turb": "winds", "calibration_runs_turb": "calibration_runs",
                          "wind": "winds"},
           "turbulence-baseline": {"wind": "winds"}, "isolation": {"wind": "winds"}}

#: The command lines of before that do something else now, on purpose (issue 29: one spelling
#: per concept, docs/cli.md "What changed"); every other command line must parse and call as
#: before.  argv -> ({destination: its new parsed value}, {setting: its new plain value}).
EXPECTED_DIFFERENCES = {
    # --wind is every study's wind: turbulence's (--turbulence-winds is its alias), ignored
    # before; the 4 healthy hours (--hours) are now spread over one wind: 11 runs, not 3
    ("study", "turbulence", "--wind", "12"): ({"winds": [12.0]}, {"winds": {"tuple": [12.0]},
                                                                  "healthy_runs": 11}),
    # --wind of turbulence-baseline and isolation (--winds their alias), ignored before
    ("study", "turbulence-baseline", "--wind", "12"): ({"winds": [12.0]},
                                                       {"winds": {"tuple": [12.0]}}),
    ("study", "isolation", "--wind", "12"): ({"winds": [12.0]}, {"winds": {"tuple": [12.0]}}),
    # --calibration-runs is every study's calibration run count: turbulence's
    # (--turbulence-calibration-runs its alias); parsed before, but not used
    ("study", "turbulence", "--calibration-runs", "3"): ({}, {"calibration_runs": 3}),
    # --far: the turbulence study's setting of its paper detector (TurbulenceSettings.far) had no
    # option; the --far of the one parser of before was parsed but not used
    ("study", "turbulence", "--far", "0.05"): ({}, {"far": 0.05}),
}


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    """An empty working directory with the input files a case names; ``main`` builds its parser
    once (60 ms a time, and hundreds of command lines)."""
    monkeypatch.chdir(tmp_path)
    ccs.make_files(tmp_path)
    parser = build_parser()
    monkeypatch.setattr(sys.modules["fowtfd.cli.main"], "build_parser", lambda: parser)
    return tmp_path


def _parser_of(parser, words):
    for w in words:
        sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        parser = sub.choices[w]
    return parser


def _old_namespace(case) -> dict:
    head = case.get("head")
    return {**(CASES[head]["namespace"] if head is not None else {}), **case["namespace"]}


def _sorted(calls: list) -> list:
    return sorted(calls, key=lambda c: json.dumps(c, sort_keys=True))


def _settings(got: dict) -> dict:
    """The settings fields of the first (study) call recorded."""
    return next(iter(ccs.settings_form(got["calls"][0])["settings"].values()))


def _run(argv) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = main(list(argv))
        except SystemExit as exc:
            rc = exc.code
    return rc, out.getvalue(), err.getvalue()


def _one_error(argv, error_type=None) -> dict:
    rc, out, err = _run(argv)
    assert rc == 2, (rc, out, err)
    assert len(out.strip().splitlines()) == 1, out
    js = json.loads(out)
    assert set(js) == {"error", "error_type"}
    if error_type:
        assert js["error_type"] == error_type, js
    return js


# ----------------------------------------------------------------------------- 1. before = now
def test_every_command_and_option_of_before_is_accepted():
    parser = build_parser()
    missing = []
    for entry in INVENTORY["commands"]:
        words = entry["command"]
        if words == ["study"]:                  # the study's own options, or another study's
            targets = [(_parser_of(parser, [*words, name]),
                        other_options(name, STUDIES[name].flags))
                       for name in entry["options"][0]["choices"]]
        else:
            targets = [(_parser_of(parser, words), None)]
        for p, other in targets:
            for opt in entry["options"]:
                for s in opt["strings"]:
                    if not (s in p._option_string_actions
                            or other is not None and s in other._option_string_actions):
                        missing.append(f"{p.prog} {s}")
    assert not missing


@pytest.mark.parametrize("command", sorted({" ".join(c["command"]) for c in CASES}))
def test_every_command_line_of_before_parses_to_the_same_values(command, workdir):
    parser, cwd, wrong = build_parser(), str(workdir), []
    for case in (c for c in CASES if " ".join(c["command"]) == command):
        ns = vars(parse_args(ccs.expand(case["argv"]), parser))
        new = {k: ccs.plain(v, cwd) for k, v in ns.items() if k != "func"}
        old = _old_namespace(case)
        if case["command"] == ["study"]:            # one parser per study: compare what was given
            dest = case["option"]
            if dest is None:
                continue
            name = RENAMED.get(new["name"], {}).get(dest, dest)
            got = new.get(f"ignored_{dest}", new.get(name, "<absent>"))   # hidden, or its own
            changed = EXPECTED_DIFFERENCES.get(tuple(case["argv"]), ({}, {}))[0]
            if name in changed:                     # on purpose: the new value, and a change
                if got != changed[name] or got == old[dest]:
                    wrong.append((case["argv"], dest, changed[name], got))
            elif got != old[dest]:
                wrong.append((case["argv"], dest, old[dest], got))
            continue
        for k, v in old.items():
            if new.get(k, "<absent>") != v:
                wrong.append((case["argv"], k, v, new.get(k, "<absent>")))
    assert not wrong


@pytest.mark.parametrize("command", sorted({" ".join(c["command"]) for c in CASES}))
def test_every_command_line_of_before_makes_the_same_library_call(command, workdir):
    wrong = []
    for case in (c for c in CASES if " ".join(c["command"]) == command):
        got = ccs.record(main, ccs.expand(case["argv"]) + ["--json"], str(workdir))
        got["calls"] = [ccs.settings_form(c) for c in got["calls"]]
        expected = [ccs.settings_form(c) for c in case["calls"]]
        changed = EXPECTED_DIFFERENCES.get(tuple(case["argv"]), ({}, {}))[1]
        if changed:                                 # on purpose: the old call with the change
            (call,) = expected
            settings = next(iter(call["settings"].values()))
            assert any(settings[k] != v for k, v in changed.items()), case["argv"]
            settings.update(changed)
        if _sorted(got["calls"]) != _sorted(expected):      # simulate: the wind field first
            wrong.append((case["argv"], expected, got["calls"]))
        elif not (got["outcome"] == case["outcome"] or case["outcome"].startswith("exception")
                  and got["outcome"] == "exit 2"):   # an unexpected exception is JSON now
            wrong.append((case["argv"], case["outcome"], got["outcome"]))
    assert not wrong


# ----------------------------------------------------------------------------- 2. the contract
@pytest.mark.parametrize("argv", [
    ["simulate", "--duration", "abc", "--json"],                    # a bad type
    ["frobnicate", "--json"],                                       # an unknown command
    ["mooring", "--pose", "1,2,3", "--json"],                       # a bad --pose
    ["codegen", "--json"],                                          # a missing required option
    ["mooring", "--bogus", "--json"],                               # an unknown option
    ["study", "nosuchstudy", "--json"],                             # an unknown study
    ["sweep", "--wind", "4:x", "--json"],                           # a bad list
    ["hydro", "--json"],                                            # a missing subcommand
])
def test_argparse_errors_are_one_json_object(argv):
    js = _one_error(argv, "UsageError")
    assert js["error"]


def test_without_json_argparse_errors_stay_argparse(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["mooring", "--pose", "1,2,3"])
    assert exc.value.code == 2 and "six comma-separated" in capsys.readouterr().err


@pytest.mark.parametrize("command", [
    ["simulate", "--duration", "10"], ["study", "paper"], ["study", "turbulence"],
    ["study", "isolation"], ["study", "mooring"], ["linearize"], ["sweep"], ["codegen"],
    ["isolability"], ["identify"], ["hydro", "convergence"], ["rotor", "tables"],
])
def test_an_unwritable_out_is_an_error_before_any_work(command, tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    out = str(blocker / "sub" / "x.h5")              # a directory inside a file: never writable
    rc, stdout, err = _run([*command, "--out", out, "--json"])
    js = json.loads(stdout)
    assert rc == 2 and js["error_type"] == "InputError" and "--out" in js["error"], js
    assert len(err.strip().splitlines()) == 1, err          # the error alone: no work began
    assert not list(tmp_path.glob("**/*.h5"))


@pytest.mark.parametrize("extra, what", [
    (["--duration", "0.05"], "duration"), (["--hs", "40"], "hs"), (["--wind", "30"], "wind"),
    (["--fault", "9:fairlead@10"], "fault line"), (["--fault", "1:fairlead@2000"], "fault time"),
    (["--fault", "1:nowhere"], "--fault"), (["--wind-file", "missing.bts"], "TurbSim file"),
    (["--turbulence", "X"], "--turbulence"), (["--ti", "3"], "--ti"),
    (["--tp", "0.5"], "tp"), (["--gamma", "9"], "gamma"),
])
def test_simulate_checks_its_command_line_before_building_the_plant(extra, what, workdir):
    rc, out, err = _run(["simulate", *extra, "--json"])
    js = json.loads(out)
    assert rc == 2 and js["error_type"] == "InputError" and what in js["error"], js
    assert "building the compiled plant" not in err
    assert not (workdir / "sim.h5").exists()


@pytest.mark.parametrize("command", [["simulate"], ["study", "paper"]])
@pytest.mark.parametrize("extra, what", [
    (["--segments", "1"], "moordyn segments = 1"), (["--moordyn-dt", "0.5"], "dt_internal"),
    (["--grounded", "-5"], "grounded_m"),   # --anchor-fault: argparse's choices
])
def test_moordyn_options_are_checked_before_any_work(command, extra, what, workdir):
    # the library's own checks (fowtfd.models.mooring.moordyn.check_moordyn), same messages,
    # made before the plant is built (or a study's run begins): no plant nor study log line
    js = _one_error([*command, "--mooring", "moordyn", *extra, "--json"], "FowtfdError")
    assert what in js["error"], js
    rc, out, err = _run([*command, "--mooring", "moordyn", *extra, "--json"])
    assert "building the compiled plant" not in err and "[study paper]" not in err, err
    assert len(err.strip().splitlines()) <= 1, err          # at most the error itself
    assert not (workdir / "sim.h5").exists() and not (workdir / "results").exists()


def test_atomic_path_names_a_directory_it_cannot_create(tmp_path):
    from fowtfd.errors import InputError
    from fowtfd.io import atomic_path
    (tmp_path / "f").write_text("")
    with pytest.raises(InputError, match="output file") as exc:
        with atomic_path(tmp_path / "f" / "d" / "x.h5"):
            pass
    assert exc.value.__suppress_context__          # one error, not a chain


def test_each_study_shows_its_own_options():
    def options(name):
        return _parser_of(build_parser(), ["study", name]).format_help()
    turb = options("turbulence")
    assert "--segments" not in turb and "--theta" not in turb and "--quick" not in turb
    assert "--class" in turb and "--turbulence-winds" in turb and "--hours" in turb
    paper = options("paper")
    assert "--segments" in paper and "--theta" in paper and "--hours" not in paper
    iso = options("isolation")
    assert "--quick" in iso and "--winds" in iso and "(3)" in iso and "--theta" not in iso


def test_an_option_of_another_study_is_accepted_and_named(workdir, capsys):
    got = ccs.record(main, ["study", "turbulence", "--segments", "40", "--winds", "12",
                            "--json"], str(workdir))
    assert got["outcome"] == "stop"
    winds = _settings(got)["winds"]                 # a tuple now (the settings object's)
    assert winds == {"tuple": [12.0, 16.0, 20.0, 24.0]}                     # as before


def test_quiet_sets_the_log_level_and_the_librarys_progress(workdir, capsys):
    got = ccs.record(main, ["study", "isolation", "-q", "--json"], str(workdir))
    assert _settings(got)["progress"] is False
    rc, out, err = _run(["operating-point", "--wind", "12", "-q", "--json"])
    assert rc == 0 and json.loads(out)["wind_speed_m_s"] == 12.0 and err == ""
    assert build_parser().parse_args(["config", "-v"]).verbose


def test_study_paper_prints_the_detection_table_without_json(workdir, monkeypatch):
    import fowtfd.studies.paper as paper
    case = {"case": 1, "line": 1, "fault": "fairlead", "theta_m": None,
            "detection_time_s": 1500.6, "paper_detection_time_s": 1500.5}
    summary = {"wind_speed_m_s": 16.0, "seed": 1, "threshold": 3.2, "method": "chebyshev",
               "far": 0.01, "load_cases": [case], "healthy": {"false_alarms": 0},
               "c_observer": None, "seconds": 1.0, "files": ["results/paper/summary.md"]}
    monkeypatch.setattr(paper, "run_paper_study", lambda *a, **k: dict(summary))
    rc, out, _ = _run(["study", "paper"])
    assert rc == 0 and len(out.splitlines()) < 10 and "1500.6" in out and "{" not in out
    rc, out, _ = _run(["study", "paper", "--json"])
    assert rc == 0 and json.loads(out)["threshold"] == 3.2


def test_options_before_the_study_name(workdir):
    a = parse_args(["study", "--wind", "12", "--no-c-check", "paper"])
    assert a.name == "paper" and a.wind == 12.0 and a.no_c_check
    assert prepare(["study", "--out", "paper", "mooring"])[:2] == ["study", "mooring"]


@pytest.mark.parametrize("argv", [["mooring", "--json", "--pose=5,0,0,0,0.02,0"],
                                  ["operating-point", "--wind", "4:25:7", "--json"],
                                  ["config", "--json"]])
def test_cheap_commands_end_to_end(argv):
    rc, out, err = _run(argv)
    assert rc == 0 and len(out.strip().splitlines()) == 1
    assert isinstance(json.loads(out), dict)


def test_ctrl_c_ends_with_130_and_one_json_object(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).parents[1]))
    out = tmp_path / "s.h5"
    # 20000 s: some 30 s of work once the plant is ready (2 s from the cache)
    p = subprocess.Popen([sys.executable, "-m", "fowtfd.cli", "simulate", "--duration", "20000",
                          "--out", str(out), "--no-plot", "--json"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env=env, cwd=tmp_path,
                         # a user's terminal delivers Ctrl-C; a test started in the background
                         # inherits SIGINT ignored, and Python then installs no handler at all
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    t0 = time.perf_counter()
    seen = ""
    while "running 20000 s" not in seen and time.perf_counter() - t0 < 120:
        seen += p.stderr.readline()
        assert p.poll() is None, seen
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=60)
    assert p.returncode == 130, stderr[-2000:]
    assert json.loads(stdout) == {"error": "interrupted", "error_type": "KeyboardInterrupt"}
    assert "Traceback" not in seen + stderr
    assert not list(tmp_path.iterdir())              # nothing half-written


def test_ctrl_c_inside_a_c_extension_still_ends_with_130(monkeypatch, capsys):
    """A SIGINT landing in CasADi's DM.__array__ reaches Python as a SystemError caused by the
    KeyboardInterrupt (CI, stop 34); it is still an interruption, not a bug report."""
    import importlib
    cli_main = importlib.import_module("fowtfd.cli.main")

    def run(args):
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as exc:
            raise SystemError("<function DM.__array__> returned a result with an exception set") \
                from exc
    monkeypatch.setattr(cli_main.COMMANDS["config"], "run", run)
    assert main(["config", "--json"]) == 130
    out, err = capsys.readouterr()
    assert json.loads(out) == {"error": "interrupted", "error_type": "KeyboardInterrupt"}
    assert "Traceback" not in err

    def swallowed(args):          # SWIG's overload dispatch: the interrupt replaced, no cause
        try:
            cli_main._on_sigint(signal.SIGINT, None)
        except KeyboardInterrupt:
            pass
        raise NotImplementedError("Wrong number or type of arguments for function 'Function_call'")
    monkeypatch.setattr(cli_main.COMMANDS["config"], "run", swallowed)
    assert main(["config", "--json"]) == 130
    out, err = capsys.readouterr()
    assert json.loads(out) == {"error": "interrupted", "error_type": "KeyboardInterrupt"}

    def a_bug(args):              # the same error without a Ctrl-C is a bug: exit 2
        raise NotImplementedError("Wrong number or type of arguments")
    monkeypatch.setattr(cli_main.COMMANDS["config"], "run", a_bug)
    assert main(["config", "--json"]) == 2
    assert json.loads(capsys.readouterr()[0])["error_type"] == "NotImplementedError"
