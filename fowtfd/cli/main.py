"""The top of the ``fowtfd`` command line: the parser, the dispatch table, the JSON contract.

Every command takes ``--json`` and then prints exactly one JSON object on stdout (logs go to
stderr); on any error that object is ``{"error": "...", "error_type": "..."}`` and the exit code
is 2 (argparse's errors included: :class:`~.common.FowtfdParser`).  Ctrl-C ends with exit code 130
(under ``--json`` the object ``{"error": "interrupted", "error_type": "KeyboardInterrupt"}``);
results are written through :func:`fowtfd.io.atomic_path`, so nothing is left half-written.
Every command takes ``--config FILE`` to replace the built-in configuration (the paper's DTU 10MW
on the TripleSpar) by another turbine, platform or mooring, and ``-q``/``-v`` to set the log
level.  See docs/cli.md.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import signal
import sys
import traceback

import numpy  # noqa: F401 - loaded before _one_blas_thread limits its BLAS

from ..version import __version__
from ..errors import FowtfdError
from . import (campaign, codegen, config, detect, embedded, hydro, identify, import_deck,
               isolability, linearize, mooring, operating_point, platform, rotor, simulate, study, sweep,
               tune)
from .common import FowtfdParser, UsageError, log

__all__ = ["COMMANDS", "build_parser", "main", "parse_args", "prepare"]

DESCRIPTION = """\
fowtfd: control-oriented modelling and mooring fault detection of floating offshore wind turbines.

Frame (OpenFAST): x downwind, z up, origin at the still-water level on the platform centre line.
Pose = surge, sway, heave [m], roll, pitch, yaw [rad]. SI units everywhere.
"""

#: command name -> its module (``add_parser(sub)`` registers it, ``run(args) -> dict`` runs it),
#: in the order of the help
COMMANDS = {
    "mooring": mooring, "study": study, "operating-point": operating_point, "rotor": rotor,
    "hydro": hydro, "platform": platform, "identify": identify, "simulate": simulate,
    "linearize": linearize, "sweep": sweep, "codegen": codegen, "config": config,
    "campaign": campaign, "import": import_deck, "isolability": isolability,
    "embedded": embedded, "detect": detect, "tune": tune,
}


def build_parser() -> argparse.ArgumentParser:
    """The whole command line's parser (one sub-parser per command of :data:`COMMANDS`)."""
    parser = FowtfdParser(prog="fowtfd", description=DESCRIPTION,
                          formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"fowtfd {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, module in COMMANDS.items():
        module.add_parser(sub)
    return parser


def _join_negative_values(argv: list[str]) -> list[str]:
    """``--pose -5,0,...`` -> ``--pose=-5,0,...``: argparse would take the value for an option."""
    out, i = [], 0
    while i < len(argv):
        a = argv[i]
        if a == "--pose" and i + 1 < len(argv) and argv[i + 1][:2].lstrip("-")[:1] in "0123456789.":
            out.append(f"{a}={argv[i + 1]}")
            i += 2
        else:
            out.append(a)
            i += 1
    return out


def prepare(argv: list[str]) -> list[str]:
    """The command line as the parser takes it: ``--pose -5,...`` joined, and a study's name
    moved before its options (``fowtfd study --wind 12 paper`` worked when the study was a
    positional argument of one ``study`` parser)."""
    argv = _join_negative_values(list(argv))
    return study.name_first(argv)


def parse_args(argv: list[str], parser: argparse.ArgumentParser | None = None):
    """The namespace of a command line (:func:`prepare`; the options of other studies in a
    study's command line: :func:`.study.split_other_options`); argparse's errors as argparse
    raises them."""
    parser = parser or build_parser()
    argv, others = study.split_other_options(prepare(argv))
    args, extras = parser.parse_known_args(argv)
    extras = study.take_other_options(args, others + extras)
    if extras:
        parser.error(f"unrecognized arguments: {' '.join(extras)}")
    return args


def _one_blas_thread() -> None:
    """One BLAS thread in this process and its children, unless the user set a thread count:
    fowtfd's matrices have at most a few hundred rows, where threads gain nothing, and on a
    loaded machine OpenBLAS's spinning threads cost 5x the CPU (the VolturnUS-S identification:
    235 s CPU with two threads, 42 s with one; dask's workers are single-threaded already)."""
    if any(os.environ.get(k) for k in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS",
                                       "MKL_NUM_THREADS")):
        return
    os.environ["OPENBLAS_NUM_THREADS"] = "1"        # for the processes this one starts
    from threadpoolctl import threadpool_limits     # lazy: start-up time
    threadpool_limits(limits=1, user_api="blas")    # numpy's BLAS, loaded already


class _Stderr(logging.Handler):
    """Log records to the current ``sys.stderr`` (looked up at each record: tests swap it)."""

    def emit(self, record):
        try:
            sys.stderr.write(self.format(record) + "\n")
            sys.stderr.flush()
        except Exception:                             # noqa: BLE001 - logging must not raise
            self.handleError(record)


def _setup_logging(args) -> None:
    for h in [h for h in log.handlers if isinstance(h, _Stderr)]:
        log.removeHandler(h)
    handler = _Stderr()
    handler.setFormatter(logging.Formatter("%(message)s"))
    log.addHandler(handler)
    log.propagate = False
    log.setLevel(logging.WARNING if getattr(args, "quiet", False) else
                 logging.DEBUG if getattr(args, "verbose", False) else logging.INFO)


def _command_of(argv: list[str]) -> str:
    return next((a for a in argv if a in COMMANDS), "")


def _fail(command: str, exc: BaseException, want_json: bool, *, error: str | None = None,
          error_type: str | None = None) -> None:
    msg = str(exc) if error is None else error
    if isinstance(exc, UsageError):                 # as argparse says it
        print(f"{exc.usage}{exc.prog}: error: {exc.message}", file=sys.stderr)
    else:
        print(f"fowtfd{' ' + command if command else ''}: error: {msg}", file=sys.stderr)
    if want_json:
        print(json.dumps({"error": msg, "error_type": error_type or type(exc).__name__}))


def _print(out: dict, want_json: bool) -> None:
    text = out.pop("_text", None)
    if want_json:
        print(json.dumps(out))
    else:
        print(text if text is not None else json.dumps(out, indent=2))


#: set by :func:`_on_sigint` when a Ctrl-C arrives during a command
_SIGINT = {"seen": False}


def _on_sigint(signum, frame):
    """Python's own Ctrl-C (raise ``KeyboardInterrupt``), remembered: a C extension may turn the
    exception into another (below)."""
    _SIGINT["seen"] = True
    raise KeyboardInterrupt


def _interrupted(exc: BaseException) -> bool:
    """Whether ``exc`` stands for a Ctrl-C.

    A SIGINT that lands inside CasADi surfaces as another exception: as a ``SystemError``
    ("returned a result with an exception set") caused by the ``KeyboardInterrupt`` when it
    lands in ``DM.__array__`` (CI of stop 34), as a ``NotImplementedError`` ("Wrong number or
    type of arguments") with no trace of it when it lands in SWIG's overload dispatch of
    ``Function.call`` (CI of this fix's first version): so a Ctrl-C received during the command
    counts too (:func:`_on_sigint`).
    """
    if _SIGINT["seen"]:
        return True
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return False


def main(argv: list[str] | None = None) -> int:
    """Run one command line (``sys.argv[1:]`` by default); the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    want_json = "--json" in argv
    command = _command_of(argv)
    _SIGINT["seen"] = False
    before = signal.getsignal(signal.SIGINT)
    if before is signal.default_int_handler:        # not SIG_IGN (a background process)
        signal.signal(signal.SIGINT, _on_sigint)
    try:
        return _main(argv, want_json, command)
    finally:
        if before is signal.default_int_handler:
            signal.signal(signal.SIGINT, before)


def _main(argv: list[str], want_json: bool, command: str) -> int:
    try:
        try:
            args = parse_args(argv)
        except UsageError as exc:                   # only under --json
            _fail(command, exc, True)
            return 2
        _setup_logging(args)
        _one_blas_thread()
        try:
            out = COMMANDS[args.command].run(args)
        except Exception as exc:                    # noqa: BLE001 - a bug: still one object
            if _interrupted(exc):                   # Ctrl-C inside a C extension's call
                raise KeyboardInterrupt from exc
            if isinstance(exc, (FowtfdError, OSError)):   # bad input; a file not read/written
                _fail(args.command, exc, args.json)
                return 2
            if not args.json:
                raise
            traceback.print_exc(file=sys.stderr)
            _fail(args.command, exc, True)
            return 2
        code = out.pop("_exit", 0)
        _print(out, args.json)
        return code
    except KeyboardInterrupt as exc:
        _fail(command, exc, want_json, error="interrupted", error_type="KeyboardInterrupt")
        return 130
    except BrokenPipeError:                         # stdout closed early (| head): no traceback
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


if __name__ == "__main__":
    sys.exit(main())
