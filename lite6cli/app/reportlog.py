"""`lite6 log`: report frames (docs/PROTOCOL.md §7) as rows of a CSV or JSON-lines file.

Every row carries two timestamps taken when the frame arrived: `t`, monotonic
seconds since the log began (strictly increasing, for plotting and rates), and
`wall`, the wall-clock time (ISO 8601, for matching other logs). Values are in
the units the command line uses (deg unless --radians, mm, mm/s), and the CSV
header names each column's unit: `j1 [deg]`. A row is one write, so a log
stopped by Ctrl-C or SIGTERM ends on a complete row.
"""

from __future__ import annotations

import csv
import io
import json
import math
import time
from collections.abc import Callable, Iterable, Iterator
from datetime import datetime

from ..errors import BadInput
from ..protocol.reports import NORMAL_SIZE, Report, decode_report
from .values import Units, angle_unit

STREAM_ORDER = ("develop", "normal", "rich")  # fastest first: a log takes the fastest that has its fields
Getter = Callable[[Report, Units], list]


class LogField:
    """One choosable field: its columns, their units, the slowest stream that still carries it."""

    __slots__ = ("name", "columns", "units", "stream", "get", "help")

    def __init__(self, name: str, columns: tuple[str, ...], units: Callable[[Units], tuple[str, ...]],
                 stream: str, get: Getter, help: str):
        self.name, self.columns, self.units, self.stream, self.get, self.help = (
            name, columns, units, stream, get, help)


def _angles(u: Units, values) -> list[float]:
    # a report carries fp32: about 7 significant digits, so 1e-4 deg (1e-6 rad) is all there is
    if u.radians:
        return [round(v, 6) + 0.0 for v in values]
    return [round(math.degrees(v), 4) + 0.0 for v in values]  # + 0.0: no -0.0


def _pose(u: Units, p) -> list[float]:
    return [round(v, 3) + 0.0 for v in p[:3]] + _angles(u, p[3:6])


def _same(unit: str, n: int) -> Callable[[Units], tuple[str, ...]]:
    return lambda u: (unit,) * n


def _pose_units(u: Units) -> tuple[str, ...]:
    return ("mm",) * 3 + (angle_unit(u),) * 3


FIELDS: dict[str, LogField] = {f.name: f for f in (
    LogField("state", ("state", "mode"), _same("", 2), "develop",
             lambda r, u: [r.state, r.mode], "state and mode numbers (docs/PROTOCOL.md §8)"),
    LogField("cmdnum", ("cmdnum",), _same("", 1), "develop", lambda r, u: [r.cmdnum], "motion commands queued"),
    LogField("joints", ("j1", "j2", "j3", "j4", "j5", "j6"), lambda u: (angle_unit(u),) * 6, "develop",
             lambda r, u: _angles(u, r.joints[:6]), "joint angles"),
    LogField("pose", ("x", "y", "z", "roll", "pitch", "yaw"), _pose_units, "develop",
             lambda r, u: _pose(u, r.pose), "TCP pose"),
    LogField("torques", tuple(f"t{i}" for i in range(1, 7)), _same("N*m", 6), "develop",
             lambda r, u: [round(v, 4) for v in r.torques[:6]], "joint torques"),
    LogField("errors", ("error_code", "warn_code"), _same("", 2), "normal",
             lambda r, u: [r.error_code, r.warn_code], "error and warning codes"),
    # the enable and brake bits (bit n-1 = joint n) and the report counter: the SDK's
    # mtable/mtbrake and count callbacks fire when these change (docs/COVERAGE.md)
    LogField("motors", ("enabled", "brakes"), _same("bits", 2), "normal",
             lambda r, u: [r.enable_bits, r.brake_bits], "motors enabled and brake bits (bit n-1: joint n)"),
    LogField("tcp_offset", ("tcp_x", "tcp_y", "tcp_z", "tcp_roll", "tcp_pitch", "tcp_yaw"), _pose_units,
             "normal", lambda r, u: _pose(u, r.tcp_offset), "TCP offset"),
    LogField("payload", ("mass", "cx", "cy", "cz"), lambda u: ("kg", "mm", "mm", "mm"), "normal",
             lambda r, u: [round(v, 4) for v in r.tcp_load[:4]], "payload mass and centre of mass"),
    LogField("tcp_speed", ("tcp_speed",), _same("mm/s", 1), "rich",
             lambda r, u: [round(r.tcp_speed, 3)], "TCP speed"),
    LogField("joint_speeds", tuple(f"v{i}" for i in range(1, 7)), lambda u: (angle_unit(u) + "/s",) * 6,
             "rich", lambda r, u: _angles(u, r.joint_speeds[:6]), "joint speeds"),
    LogField("io", ("ci", "co", "ai0", "ai1", "ao0", "ao1"), lambda u: ("bits", "bits") + ("V",) * 4, "rich",
             lambda r, u: [r.di_configurable, r.do_configurable,
                           *(round(v * 10 / 4095, 3) for v in (*r.analog_in[:2], *r.analog_out[:2]))],
             "controller digital inputs/outputs (bit n = CI/CO n) and analog in/out"),
    LogField("counter", ("counter",), _same("", 1), "rich", lambda r, u: [r.counter], "the report counter"),
    LogField("temperatures", tuple(f"temp{i}" for i in range(1, 7)), _same("degC", 6), "rich",
             lambda r, u: list(r.temperatures[:6]), "joint temperatures"),
)}
DEFAULT_FIELDS = ("state", "joints", "pose")
TIME_COLUMNS = (("t", "s"), ("wall", "ISO 8601"))


def parse_fields(text: str | None) -> tuple[str, ...]:
    """`joints,pose,...` -> field names, in the order given; `all` is every field."""
    if not text:
        return DEFAULT_FIELDS
    names = tuple(dict.fromkeys(n.strip() for n in text.split(",") if n.strip()))
    if names == ("all",):
        return tuple(FIELDS)
    unknown = [n for n in names if n not in FIELDS]
    if unknown or not names:
        raise BadInput(f"--fields: unknown field {', '.join(unknown) or '(none)'}",
                       hint=f"choose from {', '.join(FIELDS)} (or all)")
    return names


def stream_for(names: Iterable[str], stream: str | None = None) -> str:
    """The fastest stream carrying every field, or `stream` when it does."""
    need = max(STREAM_ORDER.index(FIELDS[n].stream) for n in names)
    if stream is None:
        return STREAM_ORDER[need]
    if STREAM_ORDER.index(stream) < need:
        slow = [n for n in names if STREAM_ORDER.index(FIELDS[n].stream) > STREAM_ORDER.index(stream)]
        raise BadInput(f"the {stream} report does not carry {', '.join(slow)}",
                       hint=f"use --stream {STREAM_ORDER[need]} (or leave --stream out)")
    return stream


def header(names: Iterable[str], units: Units) -> list[tuple[str, str]]:
    """(column, unit) for every column of a row, the timestamps first."""
    out = list(TIME_COLUMNS)
    for n in names:
        f = FIELDS[n]
        out.extend(zip(f.columns, f.units(units)))
    return out


def column_title(name: str, unit: str) -> str:
    return f"{name} [{unit}]" if unit else name


def split_title(title: str) -> tuple[str, str]:
    """`j1 [deg]` -> ("j1", "deg"); a title without a unit -> (title, "")."""
    title = title.strip()
    if title.endswith("]") and " [" in title:
        name, unit = title[:-1].split(" [", 1)
        return name, unit
    return title, ""


class Row:
    __slots__ = ("t", "wall", "values", "report")

    def __init__(self, t: float, wall: float, values: list, report: Report):
        self.t, self.wall, self.values, self.report = t, wall, values, report


def wall_text(wall: float) -> str:
    return datetime.fromtimestamp(wall).astimezone().isoformat(timespec="microseconds")


class Stamper:
    """Arrival times: monotonic (strictly increasing, even for frames that came in one read)
    and wall clock."""

    def __init__(self) -> None:
        self.start = time.monotonic_ns()
        self.last = -1

    def __call__(self) -> tuple[float, float]:
        ns = time.monotonic_ns() - self.start
        if ns <= self.last:
            ns = self.last + 1000  # frames of one read: a microsecond apart
        self.last = ns
        return ns / 1e9, time.time()


def rows(frames: Iterable[bytes], names: tuple[str, ...], units: Units, rate: float | None = None,
         period: float = 0.01, stamp: Stamper | None = None) -> Iterator[Row]:
    """A row per frame, stamped on arrival; with `rate`, down-sampled to about `rate` rows/s."""
    stamp = stamp or Stamper()
    getters = [FIELDS[n].get for n in names]
    every = 1.0 / rate if rate else 0.0
    due = None
    for frame in frames:
        t, wall = stamp()
        if every:
            # keep the frame nearest each due time: half a stream period's slack either way
            if due is not None and t < due - period / 2:
                continue
            due = t + every if due is None or t - due > every else due + every
        rep = decode_report(frame)
        if rep.size < NORMAL_SIZE and any(FIELDS[n].stream != "develop" for n in names):
            continue  # a short frame from a mixed stream cannot fill the row
        values: list = []
        for get in getters:
            values.extend(get(rep, units))
        yield Row(t, wall, values, rep)


class Writer:
    """CSV (a header of `name [unit]` titles, then a row per report) or JSON lines (a first line
    with the units, then an object per report). Each row is a single write."""

    def __init__(self, out: io.TextIOBase, names: tuple[str, ...], units: Units, fmt: str,
                 stream: str) -> None:
        self.out, self.names, self.fmt = out, names, fmt
        self.rows = 0
        self.not_finite = 0  # rows that held a value no arm has (NaN, an infinity): left empty
        self.columns = header(names, units)
        self.first_t: float | None = None
        self.last_t: float | None = None
        if fmt == "csv":
            self._buf = io.StringIO()
            self._csv = csv.writer(self._buf, lineterminator="\n")
            self._line([column_title(c, u) for c, u in self.columns])
        else:
            units_of = {n: list(FIELDS[n].units(units)) for n in names}
            self._line_text(json.dumps({"lite6_log": 1, "stream": stream, "fields": list(names),
                                        "columns": {c: u for c, u in self.columns}, "units": units_of}))

    def _line(self, cells: list) -> None:
        self._buf.seek(0)
        self._buf.truncate()
        self._csv.writerow(cells)
        self.out.write(self._buf.getvalue())

    def _line_text(self, text: str) -> None:
        self.out.write(text + "\n")

    def write(self, row: Row) -> None:
        if any(type(v) is float and v - v != 0.0 for v in row.values):
            # shown as missing (an empty cell, null), never written as a number (docs/DESIGN.md §3)
            row.values = [None if type(v) is float and v - v != 0.0 else v for v in row.values]
            self.not_finite += 1
        if self.fmt == "csv":
            self._line([f"{row.t:.6f}", wall_text(row.wall), *row.values])
        else:
            doc: dict = {"t": round(row.t, 6), "wall": wall_text(row.wall)}
            i = 0
            for n in self.names:
                k = len(FIELDS[n].columns)
                doc[n] = row.values[i] if k == 1 else row.values[i:i + k]
                i += k
            self._line_text(json.dumps(doc, separators=(",", ":")))
        self.rows += 1
        if self.first_t is None:
            self.first_t = row.t
        self.last_t = row.t

    def summary(self, where: str) -> str:
        span = (self.last_t - self.first_t) if self.rows > 1 else 0.0
        rate = (self.rows - 1) / span if span > 0 else 0.0
        text = f"log: {self.rows} row{'s' if self.rows != 1 else ''} in {span:.2f} s ({rate:.1f} rows/s) to {where}"
        if self.not_finite:
            text += (f"\nlite6: warning: {self.not_finite} row{'s' if self.not_finite != 1 else ''} held values "
                     "that are not finite numbers: left empty (null in JSON lines)")
        return text


def format_of(path: str, fmt: str | None) -> str:
    if fmt:
        return fmt
    return "jsonl" if path.endswith((".jsonl", ".ndjson", ".json")) else "csv"


# -- reading a log back (lite6 plot) ---------------------------------------------------------------
class Log:
    """A log file read back: the columns by name, with their units."""

    def __init__(self, columns: dict[str, list], units: dict[str, str]):
        self.columns, self.units = columns, units

    def has(self, *names: str) -> bool:
        return all(n in self.columns for n in names)

    def __len__(self) -> int:
        return len(self.columns.get("t", ()))


def _number(text: str):
    try:
        return float(text)
    except ValueError:
        return text


def read_log(path: str) -> Log:
    """A CSV or JSON-lines log as `lite6 log` writes it."""
    try:
        with open(path, newline="") as f:
            first = f.readline()
            if first.startswith("{"):
                return _read_jsonl(first, f)
            titles = next(csv.reader([first]))
            pairs = [split_title(t) for t in titles]
            columns: dict[str, list] = {name: [] for name, _ in pairs}
            for cells in csv.reader(f):
                if len(cells) != len(pairs):
                    continue  # not a whole row
                for (name, _), cell in zip(pairs, cells):
                    columns[name].append(_number(cell))
    except OSError as exc:
        raise BadInput(f"cannot read {path}: {exc.strerror or exc}") from None
    if "t" not in columns:
        raise BadInput(f"{path} is not a lite6 log (no `t [s]` column)")
    return Log(columns, dict(pairs))


def _read_jsonl(first: str, rest) -> Log:
    meta = json.loads(first)
    units = dict(meta.get("columns", {}))
    columns: dict[str, list] = {c: [] for c in units}
    names = meta.get("fields", [])
    for line in rest:
        try:
            doc = json.loads(line)
        except ValueError:
            continue
        columns["t"].append(doc["t"])
        columns["wall"].append(doc["wall"])
        for n in names:
            v = doc[n]
            for c, x in zip(FIELDS[n].columns, v if isinstance(v, list) else [v]):
                columns[c].append(x)
    return Log(columns, units)


# -- recording -------------------------------------------------------------------------------------
class Recording:
    """What to log and where: the fields, the stream, the format, the file (`-`: stdout)."""

    def __init__(self, path: str, names: tuple[str, ...], units: Units, fmt: str | None = None,
                 stream: str | None = None, rate: float | None = None):
        self.path, self.names, self.units = path, names, units
        self.fmt = format_of(path, fmt)
        self.stream = stream_for(names, stream)
        self.rate = rate
        self.writer: Writer | None = None

    def open(self, stdout: io.TextIOBase | None = None) -> io.TextIOBase:
        if self.path == "-":
            return stdout
        try:
            # line-buffered: a reader in another terminal (tail -f) sees each row as it is written
            from ..paths import open_private

            return open_private(self.path, "w", buffering=1, newline="")
        except OSError as exc:
            raise BadInput(f"cannot write {self.path}: {exc.strerror or exc}") from None

    def run(self, frames: Iterable[bytes], out: io.TextIOBase, duration: float | None = None,
            until: Callable[[float], bool] | None = None) -> Writer:
        """Rows from `frames` into `out` until `duration` s have passed, `until(t)` is true, the
        frames end or Ctrl-C/SIGTERM (which end the log normally: the last row is whole)."""
        period = 0.01 if self.stream == "develop" else 0.2
        self.writer = writer = Writer(out, self.names, self.units, self.fmt, self.stream)
        stamp = Stamper()
        source = iter(frames)
        try:
            for row in rows(source, self.names, self.units, self.rate, period, stamp):
                writer.write(row)
                if (duration is not None and row.t >= duration) or (until is not None and until(row.t)):
                    break
        except KeyboardInterrupt:
            pass
        finally:
            close = getattr(source, "close", None)
            if close is not None:
                close()  # the stream's socket
            out.flush()
        return writer


class Background:
    """A Recording in a thread beside a command (`lite6 run --log`); stop() waits for a row taken
    after it was called, so the log ends where the command left the arm."""

    def __init__(self, recording: Recording, frames: Iterable[bytes]):
        import threading

        self.recording, self.frames = recording, frames
        self.out = recording.open()
        self._stop_at: float | None = None
        self._origin = 0.0
        self.error: BaseException | None = None
        self.thread = threading.Thread(target=self._run, name="lite6-log", daemon=True)

    def start(self) -> Background:
        self._origin = time.monotonic()
        self.thread.start()
        return self

    def _until(self, t: float) -> bool:
        return self._stop_at is not None and t >= self._stop_at

    def _run(self) -> None:
        try:
            self.recording.run(self.frames, self.out, until=self._until)
        except BaseException as exc:  # reported by stop(), not lost in the thread
            self.error = exc

    def stop(self, timeout: float = 5.0) -> Writer | None:
        # the Stamper starts when the thread's first frame comes: a little after _origin
        self._stop_at = max(0.0, time.monotonic() - self._origin)
        self.thread.join(timeout)
        if self.out is not None and not self.out.closed:
            self.out.close()
        return self.recording.writer
