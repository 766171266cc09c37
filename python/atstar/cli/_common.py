"""What every command shares: the parser that answers in one line, the wrapper
that turns errors and Ctrl-C into one line and an exit code, progress bars
with an ETA, argument parsing helpers and the metrics table."""

from __future__ import annotations

import argparse
import math
import re
import sys
import time
from collections.abc import Sequence
from typing import Any, Callable, NoReturn

from .._extras import MissingExtra
from .._paths import writable_dir, writable_file

__all__ = ["EXIT_INTERRUPTED", "EXIT_NO_PATH", "EXIT_USAGE", "MissingExtra", "Parser", "Progress", "metrics_table",
           "run_command", "writable_dir", "writable_file"]

#: Exit codes: no path (atstar plan: the search found none, the picture is still written), bad input
#: (argparse's own code), and interrupted by Ctrl-C (128 + SIGINT).
EXIT_NO_PATH = 1
EXIT_USAGE = 2
EXIT_INTERRUPTED = 130


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr (and exit 2), naming the command."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


Handler = Callable[[argparse.Namespace], int]


def run_command(prog: str, func: Handler, args: argparse.Namespace) -> int:
    """Run one command: its result, or one line on stderr and 2 (bad input) or 130 (Ctrl-C).

    Bad input is what the library raises for it: ``ValueError``, ``TypeError``,
    ``IndexError`` and ``OSError`` (a missing or unwritable file); a missing
    optional dependency is [`MissingExtra`][MissingExtra] (exit 2 too). A command
    that wants to say more on Ctrl-C raises ``KeyboardInterrupt(message)``.
    """
    try:
        return func(args)
    except KeyboardInterrupt as exc:
        detail = f": {exc}" if str(exc) else ""
        print(f"\n{prog}: interrupted{detail}", file=sys.stderr)
        return EXIT_INTERRUPTED
    except (ValueError, TypeError, IndexError, OSError, MissingExtra) as exc:
        print(f"{prog}: error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_USAGE


def _one_line(exc: BaseException) -> str:
    if isinstance(exc, OSError) and exc.strerror and exc.filename:
        return f"{exc.filename}: {exc.strerror}"
    text = str(exc) or type(exc).__name__
    return " ".join(text.split())


_NUMBER = r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?"
_NEGATIVE_LIST = re.compile(rf"^-(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?(,\s*{_NUMBER})+$")


def join_negative_values(argv: Sequence[str]) -> list[str]:
    """``--start -2.5,-1.0`` as ``--start=-2.5,-1.0``.

    argparse takes a value that starts with "-" and is not a plain number for
    an option, so a comma list of numbers that starts with a negative one
    (ROS maps mostly have negative coordinates) is joined to its option here.
    """
    out: list[str] = []
    for token in argv:
        prev = out[-1] if out else ""
        if _NEGATIVE_LIST.match(token) and prev.startswith("--") and "=" not in prev:
            out[-1] = f"{prev}={token}"
        else:
            out.append(token)
    return out


def pair(text: str, name: str, integer: bool) -> tuple[float, float]:
    """``"X,Y"`` as two numbers (``"ROW,COL"`` as two integers with ``integer``)."""
    parts = text.replace(" ", "").split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        a, b = (int(p) if integer else float(p) for p in parts)
    except ValueError:
        kind = "two integers ROW,COL" if integer else "two numbers X,Y (e.g. -2.5,1.0)"
        raise ValueError(f"{name}: expected {kind}, got {text!r}") from None
    if not integer and not all(map(math.isfinite, (a, b))):
        raise ValueError(f"{name}: expected finite numbers, got {text!r}")
    return a, b


def _clock(seconds: float) -> str:
    seconds = max(0, int(round(seconds)))
    if seconds < 60:
        return f"{seconds} s"
    minutes, seconds = divmod(seconds, 60)
    if minutes < 60:
        return f"{minutes} min {seconds:02d} s"
    hours, minutes = divmod(minutes, 60)
    return f"{hours} h {minutes:02d} min"


class Progress:
    """A progress line on stderr with the elapsed time and an ETA.

    On a terminal a bar redrawn in place; otherwise a line per 10 %. Silent
    with ``quiet``. The ETA is the remaining share at the rate so far (shown
    once 2 % or 1 s of the work is behind, so that it means something).
    """

    def __init__(self, total: int, label: str, quiet: bool = False, unit: str = "") -> None:
        self.total, self.label, self.quiet, self.unit = max(total, 1), label, quiet, unit
        self.done = 0
        self.t0 = time.perf_counter()
        self.shown = -1
        self.tty = sys.stderr.isatty()

    def eta(self) -> str:
        elapsed = time.perf_counter() - self.t0
        if self.done >= self.total:
            return "done"
        if self.done == 0 or (self.done / self.total < 0.02 and elapsed < 1.0):
            return "ETA ?"
        return f"ETA {_clock(elapsed * (self.total - self.done) / self.done)}"

    def advance(self, n: int = 1) -> None:
        self.done = min(self.total, self.done + n)
        if self.quiet:
            return
        frac = self.done / self.total
        step = int(100 * frac) if self.tty else int(10 * frac) * 10
        if step == self.shown and self.done < self.total:
            return
        self.shown = step
        elapsed = _clock(time.perf_counter() - self.t0)
        count = f"{self.done}/{self.total}{' ' + self.unit if self.unit else ''}"
        if not self.tty:
            sys.stderr.write(f"{self.label}: {step:3d}%  {count}  {elapsed}  {self.eta()}\n")
        else:
            bar = "#" * int(30 * frac)
            sys.stderr.write(f"\r{self.label} [{bar:<30}] {100 * frac:5.1f}%  {count}  {elapsed}  {self.eta()}   ")
            if self.done >= self.total:
                sys.stderr.write("\n")
        sys.stderr.flush()

    def callback(self) -> Callable[..., None]:
        """A ``progress(...)`` callback that advances by one per call."""
        return lambda *_: self.advance()


#: Columns of the metrics table: (heading, metrics key, format).
TABLE = [
    ("max |Δγ|°", "max_heading_change_deg", "{:.1f}"),
    ("mean°", "mean_heading_change_deg", "{:.2f}"),
    ("p95°", "p95_heading_change_deg", "{:.1f}"),
    (">thr", "heading_changes_over_threshold", "{}"),
    ("coll", "collisions", "{}"),
    ("clear m", "min_clearance_m", "{:.2f}"),
    ("follow m", "mean_follow_distance_m", "{:.2f}"),
    ("reach s", "time_to_reach_s", "{:.1f}"),
    ("plan ms", "planner_ms_mean", "{:.3f}"),
    ("thin", "thinning_replans", "{}"),
]


def text_table(header: Sequence[str], rows: Sequence[Sequence[str]], align: str, gap: int = 2) -> str:
    """An aligned text table: a header line, a rule, a line per row.

    Each column is as wide as its widest cell (header included) and columns
    are ``gap`` spaces apart, so long scene ids and planner names never run
    into their neighbours; ``align`` gives each column "l" (left) or "r"
    (right), e.g. ``"llrr"``.
    """
    if len(align) != len(header) or any(a not in "lr" for a in align):
        raise ValueError(f"align: expected one of 'l' or 'r' per column ({len(header)}), got {align!r}")
    widths = [max([len(str(h))] + [len(str(r[i])) for r in rows]) for i, h in enumerate(header)]

    def line(cells: Sequence[Any]) -> str:
        return (" " * gap).join(f"{str(c):{'<' if a == 'l' else '>'}{w}}" for c, a, w in zip(cells, align, widths))

    head = line(header)
    return "\n".join([head, "-" * len(head), *(line(r) for r in rows)])


def metrics_table(rows: list[tuple[str, str, dict[str, Any]]]) -> str:
    """Rows of (scenario, planner, metrics) as an aligned text table ([`text_table()`][text_table])."""
    cells = [[scen, planner, *("-" if m[k] is None else fmt.format(m[k]) for _, k, fmt in TABLE)]
             for scen, planner, m in rows]
    return text_table(["scenario", "planner", *(h for h, _, _ in TABLE)], cells, "ll" + "r" * len(TABLE))
