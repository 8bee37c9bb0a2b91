"""The Case Western Reserve University bearing data (CWRU Bearing Data Center): the official table of all 161
records (condition, fault end, size, outer-race position, load, nominal speed, sampling rate, size, SHA-256)
and a reader for the ``.mat`` files.

The table ships as ``data/cwru_records.csv`` (factual metadata transcribed from the four official index
pages; the same table ships MIT-licensed with the ``bearing-datasets`` package). A file is identified by its
SHA-256 first: an official file is the record its hash says, whatever it is named (a copy of 97.mat named
105.mat is read as record 97, at 48 kHz, and the reader says so). A file whose hash is not official is
identified by its name and its variable prefix, and refused when the two name records of different
sampling rates, unless the rate is given. Cite: CWRU Bearing Data Center; W. A. Smith and R. B. Randall,
MSSP 64–65 (2015) 100–131.
"""

from __future__ import annotations

import csv
import hashlib
import os
import re
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from ..errors import DataError

G = 9.80665  # m/s² per g: the accelerometers record in g
INCH = 25.4e-3  # m
CHANNELS = ("DE", "FE", "BA")
#: The bearing at each accelerometer's end of the CWRU rig (the base accelerometer sits nearer the drive end).
CHANNEL_BEARING = {"DE": "6205", "FE": "6203", "BA": "6205"}


@dataclass(frozen=True)
class RecordInfo:
    """One official CWRU record: ``condition`` (normal, inner, outer, ball), ``fault_end`` ("DE", "FE" or ""
    for a normal record), fault diameter [m] (0 for normal), outer-race ``position`` ("6:00", "3:00",
    "12:00" or ""), motor ``load_hp`` [hp], ``nominal_rpm`` [rev/min], ``sampling_hz`` [Hz], file ``bytes``,
    ``sha256``."""

    number: int
    condition: str
    load_hp: int
    nominal_rpm: float
    sampling_hz: float
    fault_diameter: float = 0.0
    position: str = ""
    fault_end: str = ""
    bytes: int = 0
    sha256: str = ""

    def truth(self, channel: str) -> str:
        """The condition of the bearing at ``channel``'s end: the fault's condition there, else "normal"."""
        if self.condition == "normal":
            return "normal"
        at = "FE" if channel == "FE" else "DE"
        return self.condition if self.fault_end == at else "normal"


def _table() -> dict[int, RecordInfo]:
    text = resources.files(__package__).joinpath("data/cwru_records.csv").read_text()
    t = {}
    for row in csv.DictReader(text.splitlines()):
        n = int(row["record"])
        t[n] = RecordInfo(
            n, row["condition"], int(row["load_hp"]), float(row["rpm_nominal"]), float(row["fs_hz"]),
            0.0 if row["fault_size_in"] == "-" else float(row["fault_size_in"]) * INCH,
            "" if row["or_position"] == "-" else row["or_position"],
            "" if row["fault_end"] == "-" else row["fault_end"],
            int(row["bytes"]), row["sha256"],
        )  # fmt: skip
    return t


RECORDS: dict[int, RecordInfo] = _table()
#: Official SHA-256 of every record, by number; and the record of every official hash.
SHA256 = {n: r.sha256 for n, r in RECORDS.items()}
BY_HASH = {r.sha256: r for r in RECORDS.values()}
DEFAULT_RECORDS = (97, 105, 107, 118, 120, 130, 132)


@dataclass(frozen=True)
class MeasuredSignal:
    """A measured vibration signal: ``data`` [m/s²] sampled at ``fs`` [Hz], shaft speed ``rpm`` [rev/min]
    (None when unknown) and where it came from: ``rpm_source`` ("header", "nominal", "given" or ""),
    ``fs_source`` ("table", "file", "given"), and ``notes`` on anything the reader had to decide."""

    data: np.ndarray
    fs: float
    rpm: float | None
    channel: str = ""
    record: int | None = None
    info: RecordInfo | None = None
    source: str = ""
    rpm_source: str = ""
    fs_source: str = ""
    notes: tuple[str, ...] = field(default=())

    def __post_init__(self):
        # The readers' own checks, so a signal built by hand is as sound as one read from a file.
        from .signals import _rpm, check_rate, check_samples

        object.__setattr__(self, "data", check_samples(self.data, f"data of {self.source}" if self.source else "data"))
        object.__setattr__(self, "fs", check_rate(self.fs))
        object.__setattr__(self, "rpm", _rpm(self.rpm))

    @property
    def duration(self) -> float:
        """Length [s]."""
        return self.data.size / self.fs


def speed_note(rpm: float, signal: MeasuredSignal) -> str | None:
    """A note when a given speed ``rpm`` [rev/min] contradicts ``signal``'s own (its file's header or the
    official table's nominal speed), else None.

    Rule: they contradict when they differ by more than one spectral bin at the shaft rate, 60/T rev/min for
    a record of T seconds (5.9 rev/min for CWRU's 10 s records). Closer speeds cannot be told apart in the
    record itself (the speed estimator's uncertainty floor is that bin, ``analysis/speed.py``); CWRU's header
    speeds lie within 2 rev/min of the table's nominal ones, so a nominal speed typed for a header is no
    contradiction."""
    if signal.rpm is None or signal.rpm_source not in ("header", "nominal", "file metadata"):
        return None
    tolerance = 60.0 / signal.duration
    if abs(float(rpm) - signal.rpm) <= tolerance:
        return None
    own = {"header": "the file's header says", "file metadata": "the file's metadata (bearingsim synth) says",
           "nominal": f"the official table's nominal speed of record {signal.record} is"}[signal.rpm_source]
    return (f"rpm = {float(rpm):g} rev/min given; {own} {signal.rpm:g} rev/min (they differ by more than "
            f"{tolerance:.2g} rev/min, one spectral bin at the shaft rate): check --rpm")  # fmt: skip


def resolve_data_dir(data_dir: str | Path | None = None) -> Path:
    """Where CWRU files are looked for: ``data_dir``, else $BEARINGSIM_DATA, else ~/.cache/bearingsim/cwru."""
    if data_dir:
        return Path(data_dir)
    if os.environ.get("BEARINGSIM_DATA"):
        return Path(os.environ["BEARINGSIM_DATA"])
    return Path.home() / ".cache" / "bearingsim" / "cwru"


def sha256(path: str | Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def load_mat(path: Path) -> dict:
    """The variables of a MATLAB file; a clear DataError for anything unreadable (text, truncated, v7.3)."""
    from scipy.io import loadmat
    from scipy.io.matlab import MatReadError

    try:
        mat = loadmat(path)
    except (MatReadError, ValueError, OSError, TypeError, IndexError, KeyError, EOFError) as e:
        raise DataError(f"{path} is not a readable MATLAB v5 file (truncated, text or v7.3?): {e}") from None
    return {k: v for k, v in mat.items() if not k.startswith("__")}


def pick_variable(mat: dict, channel: str, path: Path, number: int | None = None) -> str:
    """The variable of ``channel``: an exact name, or the suffix DE/FE/BA whatever the prefix (3001.mat holds
    ``X056_DE_time``); with several prefixes, the one equal to the record number."""
    if channel in mat:
        return channel
    if channel not in CHANNELS:
        found = ", ".join(mat) or "nothing"
        raise DataError(f"channel = {channel!r} is neither DE/FE/BA nor a variable of {path} (it holds {found})")
    keys = [k for k in mat if re.fullmatch(rf"X(\d+)_{channel}_time", k)]
    if not keys:
        found = ", ".join(mat) or "nothing"
        raise DataError(f"{path} has no {channel} channel (X###_{channel}_time); it holds {found}")
    if len(keys) > 1 and number is not None:
        keys = [k for k in keys if int(k[1:].split("_")[0]) == number] or keys
    if len(keys) > 1:
        raise DataError(f"{path} holds several {channel} channels ({', '.join(keys)}); give --channel NAME")
    return keys[0]


def identify(path: Path, mat: dict, key: str, fs: float | None) -> tuple[RecordInfo | None, list[str]]:
    """Which official record ``path`` is: by SHA-256, else by file name and variable prefix (see module)."""
    notes = []
    m = re.fullmatch(r"(\d+)\.mat", path.name, re.IGNORECASE)
    named = int(m.group(1)) if m else None
    official = BY_HASH.get(sha256(path))
    if official is not None:
        if named is not None and named != official.number:
            notes.append(f"{path.name} is official record {official.number} by its SHA-256, not record {named}")
        return official, notes
    pm = re.match(r"X(\d+)_", key)
    prefix = int(pm.group(1)) if pm else None
    candidates = {n for n in (named, prefix) if n is not None and n in RECORDS}
    if named is not None and named in RECORDS:
        notes.append(f"{path.name} is not byte-identical to official record {named} (SHA-256 differs)")
    rates = {RECORDS[n].sampling_hz for n in candidates}
    if len(rates) > 1 and fs is None:
        raise DataError(
            f"{path}: its name says record {named} ({RECORDS[named].sampling_hz:g} Hz) but its variable {key} says "
            f"record {prefix} ({RECORDS[prefix].sampling_hz:g} Hz), and its SHA-256 is not official; give --fs"
        )
    if named in RECORDS and prefix is not None and prefix != named and prefix in RECORDS:
        notes.append(f"variable {key} names record {prefix}, the file name record {named}")
    if named in RECORDS:
        return RECORDS[named], notes
    return (RECORDS[prefix] if prefix in RECORDS and fs is None else None), notes


def read_cwru(record: int | str | Path, channel: str = "DE", data_dir: str | Path | None = None,
              fs: float | None = None, mat: dict | None = None) -> MeasuredSignal:  # fmt: skip
    """Read one CWRU ``.mat`` file: an official number (looked up in ``data_dir``) or a path.

    ``channel`` is DE (drive end), FE (fan end), BA (base), in any case, or a variable name; g is converted to
    m/s². The sampling rate comes from the official table (``fs`` [Hz] overrides it and is required for a file
    that is not an identifiable record); the speed from the file's ``X…RPM`` where present, else the table's
    nominal.
    ``mat``: the file's variables, when the caller has read them already.
    """
    from .signals import check_samples

    if isinstance(record, (int, np.integer)) or (isinstance(record, str) and record.isdigit()):
        path = resolve_data_dir(data_dir) / f"{int(record)}.mat"
        if not path.is_file():
            raise FileNotFoundError(
                f"CWRU record {int(record)} not found at {path}; give --data-dir, set BEARINGSIM_DATA, or run "
                f"`bearingsim data fetch cwru {int(record)}`"
            )
    else:
        path = Path(record)
        if not path.is_file():
            raise FileNotFoundError(f"{path} does not exist or is not a file")
    mat = load_mat(path) if mat is None else mat
    if isinstance(channel, str) and channel not in mat and channel.upper() in CHANNELS:
        channel = channel.upper()  # "de" is DE: the channel names are not case-sensitive
    m = re.fullmatch(r"(\d+)\.mat", path.name, re.IGNORECASE)
    key = pick_variable(mat, channel, path, int(m.group(1)) if m else None)
    info, notes = identify(path, mat, key, fs)
    data = check_samples(np.asarray(mat[key], dtype=float).ravel() * G, f"{path} variable {key}")
    rpm_key = key.split("_")[0] + "RPM"
    rpm, rpm_source = None, ""
    if rpm_key in mat and np.size(mat[rpm_key]) and float(np.asarray(mat[rpm_key]).ravel()[0]) > 0:
        rpm, rpm_source = float(np.asarray(mat[rpm_key]).ravel()[0]), "header"
    elif info is not None:
        rpm, rpm_source = info.nominal_rpm, "nominal"
    if fs is not None:
        if info is not None and fs != info.sampling_hz:
            notes.append(f"fs = {fs:g} Hz given; the official table says {info.sampling_hz:g} Hz for record "
                         f"{info.number}")
        rate, fs_source = float(fs), "given"
    elif info is not None:
        rate, fs_source = info.sampling_hz, "table"
    else:
        raise DataError(f"{path}: not an official CWRU record (by name, variables and SHA-256), so its sampling "
                        "rate is unknown; give --fs HZ")  # fmt: skip
    end = key.split("_")[1] if key.count("_") == 2 else channel
    return MeasuredSignal(data, rate, rpm, end, info.number if info else None, info, str(path), rpm_source,
                          fs_source, tuple(notes))  # fmt: skip
