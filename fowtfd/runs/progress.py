"""The campaign's progress line on stderr: tasks done, running, failed, lost, rate and ETA.

On a terminal the line is rewritten in place (at most every ``interval`` seconds); otherwise (a
log file, a batch job) a line is printed every ``log_interval`` seconds and at the end.
"""

from __future__ import annotations

import sys
import time

__all__ = ["Progress", "format_duration", "step_logger"]


def format_duration(s: float) -> str:
    if s != s or s == float("inf"):
        return "?"
    s = int(round(s))
    h, rem = divmod(s, 3600)
    m, sec = divmod(rem, 60)
    return f"{h}h{m:02d}m" if h else (f"{m}m{sec:02d}s" if m else f"{sec}s")


class Progress:
    def __init__(self, total: int, skipped: int, *, enabled: bool = True, stream=None,
                 interval: float = 0.5, log_interval: float = 10.0):
        self.total, self.skipped, self.enabled = total, skipped, enabled
        self.stream = stream if stream is not None else sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.interval = interval if self.tty else log_interval
        self.t0 = time.perf_counter()
        self._last = -1e9
        self._width = 0

    def line(self, done: int, running: int, failed: int, lost: int) -> str:
        elapsed = time.perf_counter() - self.t0
        todo = self.total - self.skipped
        rate = done / elapsed if elapsed > 0 else 0.0
        left = todo - done - lost
        eta = left / rate if rate > 0 else float("inf")
        pct = 100.0 * (self.skipped + done) / self.total if self.total else 100.0
        return (f"[campaign] {self.skipped + done}/{self.total} done ({pct:.0f} %"
                + (f", {self.skipped} from before" if self.skipped else "")
                + f"), {running} running, {failed} failed"
                + (f", {lost} lost" if lost else "")
                + f", {rate * 60:.1f} tasks/min, elapsed {format_duration(elapsed)}, "
                f"ETA {format_duration(eta) if left > 0 else '0s'}")

    def update(self, done: int, running: int, failed: int, lost: int,
               final: bool = False) -> None:
        if not self.enabled:
            return
        now = time.perf_counter()
        if not final and now - self._last < self.interval:
            return
        self._last = now
        text = self.line(done, running, failed, lost)
        if self.tty:
            pad = max(self._width - len(text), 0)
            self.stream.write("\r" + text + " " * pad + ("\n" if final else ""))
            self._width = len(text)
        else:
            self.stream.write(text + "\n")
        self.stream.flush()


def step_logger(tag: str):
    """``log(msg, progress)``: the line ``[tag] msg`` on stderr if ``progress`` (a study's steps;
    ``sys.stderr`` looked up at each call, so a redirected stream gets the line)."""
    def log(msg: str, progress: bool) -> None:
        if progress:
            print(f"[{tag}] {msg}", file=sys.stderr, flush=True)
    return log
