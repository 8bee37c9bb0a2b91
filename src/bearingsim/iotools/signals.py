"""Measured signals of any origin: MATLAB (CWRU or any variable), NPY, WAV and delimited text (CSV, TSV,
semicolon or whitespace, one or more columns, optional header line), with a stated sampling rate where the
file does not carry one. Every reader checks the samples (finite, not constant, long enough) before
anything is computed on them."""

from __future__ import annotations

import re
from dataclasses import replace
from pathlib import Path

import numpy as np

from .._validate import require_positive
from ..errors import DataError
from .cwru import MeasuredSignal, load_mat, read_cwru, speed_note

MIN_SAMPLES = 1000
#: Highest sampling rate accepted [Hz]: above any vibration accelerometer's (a typed extra digit, or kHz for Hz).
MAX_FS = 10e6
TEXT_SUFFIXES = (".csv", ".tsv", ".txt", ".dat", ".asc")


def check_rate(fs, name: str = "fs") -> float:
    """``fs`` [Hz] as a float in (0, MAX_FS], else a DataError naming it."""
    try:
        require_positive(name, fs, "Hz")
    except ValueError as e:
        raise DataError(str(e)) from None
    if float(fs) > MAX_FS:
        raise DataError(f"{name} = {float(fs):g} Hz is above {MAX_FS:g} Hz, faster than any vibration record; "
                        "give the sampling rate in Hz")  # fmt: skip
    return float(fs)


def check_samples(data: np.ndarray, where: str) -> np.ndarray:
    """A 1-D float signal of at least MIN_SAMPLES finite, not all equal samples, else a DataError. One
    channel: a column or row (n × 1, 1 × n) is taken as it is, a table of several channels is refused."""
    try:
        data = np.asarray(data, dtype=float)
    except (TypeError, ValueError):
        raise DataError(f"{where}: {type(data).__name__} is not an array of numbers") from None
    if sum(1 for d in data.shape if d > 1) > 1:
        raise DataError(f"{where}: array of shape {data.shape} holds several channels; give one (a 1-D array), "
                        "e.g. data[:, 0]")  # fmt: skip
    data = data.ravel()
    if data.size < MIN_SAMPLES:
        raise DataError(f"{where}: {data.size} samples is too short for a spectrum (at least {MIN_SAMPLES})")
    bad = ~np.isfinite(data)
    if bad.any():
        raise DataError(f"{where}: {int(bad.sum())} of {data.size} samples are NaN or infinite (first at "
                        f"index {int(np.argmax(bad))}); fill or cut them before analysis")  # fmt: skip
    if np.ptp(data) == 0:
        raise DataError(f"{where}: all {data.size} samples equal {data[0]:g}: no vibration to analyse")
    return data


def _column(a: np.ndarray, channel, where: str, names: list[str] | None = None) -> np.ndarray:
    """Column ``channel`` (0-based index, or a header name) of a 1-D or 2-D array (samples along the longer axis)."""
    if a.ndim == 1:
        a = a[:, None]
    if a.ndim != 2:
        raise DataError(f"{where}: array of shape {a.shape}; expected 1-D or 2-D (samples × channels)")
    if a.shape[0] < a.shape[1]:
        a = a.T
    k = 0 if channel is None else channel
    if names and isinstance(k, str) and k in names:
        k = names.index(k)
    try:
        k = int(k)
    except (TypeError, ValueError):
        valid = f"0…{a.shape[1] - 1}" + (f" or one of {', '.join(names)}" if names else "")
        raise DataError(f"channel = {channel!r} is not a column of {where} ({valid})") from None
    if not 0 <= k < a.shape[1]:
        raise DataError(f"channel = {k} is outside the {a.shape[1]} column(s) of {where} (0…{a.shape[1] - 1})")
    return a[:, k]


def read_text(path: Path, channel=None) -> tuple[np.ndarray, float | None]:
    """Delimited text: the delimiter from the first data line (comma, tab, semicolon, else whitespace), a
    header line of names skipped (and usable as ``channel``), ``#`` comments ignored. A first column that
    rises in equal steps (within 0.1 %) is a time axis [s]: then the default channel is the next column and
    the sampling rate is 1/step [Hz] (returned, else None)."""
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            head = [next(f, "") for _ in range(50)]
    except OSError as e:
        raise DataError(f"{path}: cannot read ({e.strerror})") from None
    layout = _layout(head)
    if layout is None:
        raise DataError(f"{path}: no data lines")
    delim, skip, names, _ = layout
    try:
        a = np.loadtxt(path, delimiter=delim, skiprows=skip, ndmin=2, comments="#")
    except ValueError as e:
        raise DataError(f"{path}: not a table of numbers ({e})") from None
    rate = None
    if a.shape[1] >= 2 and a.shape[0] >= MIN_SAMPLES:
        step = np.diff(a[:, 0])
        if np.all(step > 0) and np.ptp(step) <= 1e-3 * np.median(step):
            rate, channel = 1.0 / float(np.median(step)), 1 if channel is None else channel
    return _column(a, channel, str(path), names), rate


def _layout(head: list[str]) -> tuple[str | None, int, list[str] | None, bool] | None:
    """How :func:`read_text` reads the first lines ``head`` of a text file: (delimiter, header lines to skip,
    the last header line's names, whether a line of numbers follows); None without a data line."""
    lines = [ln for ln in head if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        return None
    delim = next((d for d in (",", "\t", ";") if d in lines[-1]), None)
    split = (lambda s: s.split(delim)) if delim else str.split
    skip, names = 0, None
    for i, ln in enumerate(head):
        if not ln.strip() or ln.lstrip().startswith("#"):
            continue
        try:
            [float(v) for v in split(ln.strip()) if v.strip()]
            return delim, skip, names, True
        except ValueError:
            skip, names = i + 1, [v.strip().strip('"') for v in split(ln.strip())]
    return delim, skip, names, False


def looks_like_record(path: str | Path) -> bool:
    """Whether a file found in a folder is taken as a record: a ``.mat``, ``.npy``, ``.wav`` or ``.nc`` file, or
    a text file (TEXT_SUFFIXES) with a line of numbers among the first 50 lines that :func:`read_text` reads. A
    table of words (the official ``records.csv``, a list of hashes, notes) has none and is not a signal."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix in (".mat", ".npy", ".wav", ".nc"):
        return True
    if suffix not in TEXT_SUFFIXES:
        return False
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            head = [next(f, "") for _ in range(50)]
    except OSError:
        return True  # let the reader say why it cannot be read
    layout = _layout(head)
    return layout is not None and layout[3]


def _read_generic_mat(path: Path, channel) -> np.ndarray:
    mat = load_mat(path)
    vectors = [k for k, v in mat.items()
               if isinstance(v, np.ndarray) and v.dtype.kind in "fiu" and v.size >= MIN_SAMPLES]  # fmt: skip
    if channel is None and len(vectors) == 1:
        channel = vectors[0]
    if channel not in mat:
        raise DataError(f"{path}: give --channel NAME, one of the numeric variables: {', '.join(vectors) or 'none'}")
    return np.asarray(mat[channel], dtype=float)


def _read_wav(path: Path, channel) -> tuple[np.ndarray, float]:
    """WAV: the rate from the file; integer PCM scaled to ±1 full scale (then ``unit_scale``)."""
    from scipy.io import wavfile

    try:
        rate, a = wavfile.read(path)
    except (ValueError, OSError, EOFError) as e:
        raise DataError(f"{path} is not a readable WAV file: {e}") from None
    if a.dtype.kind in "iu":
        info = np.iinfo(a.dtype)
        a = (a.astype(float) - (info.max + 1 if a.dtype.kind == "u" else 0)) / (info.max + 1)
    return _column(np.asarray(a, dtype=float), channel, str(path)), float(rate)


def read_signal(path: str | Path, fs: float | None = None, rpm: float | None = None, channel=None,
                unit_scale: float = 1.0) -> MeasuredSignal:  # fmt: skip
    """Read a vibration signal.

    Parameters
    ----------
    path : str or Path
        ``.mat`` (CWRU: by the official table; else the variable ``channel``), ``.npy``, ``.wav``, delimited
        text (``.csv``, ``.tsv``, ``.txt``, ``.dat``, ``.asc``), or the ``.nc`` of ``bearingsim synth``.
    fs : float, optional
        Sampling rate [Hz]; required unless the file carries it (WAV, an official CWRU record, a text file
        whose first column is a time axis, a record of ``bearingsim synth`` with its metadata).
    rpm : float, optional
        Shaft speed [rev/min]; overrides the file's.
    channel : str or int, optional
        CWRU: DE (default), FE, BA or a variable name; MAT: a variable name; NPY/WAV/text: a 0-based column
        (or a text header's name).
    unit_scale : float
        Factor to m/s² [m/s² per file unit] (9.80665 for a signal in g); CWRU files are converted already.
    """
    path = Path(path)
    if not path.is_file():
        raise DataError(f"{path} does not exist or is not a file")
    require_positive("unit_scale", unit_scale, "m/s² per file unit")
    rate = None if fs is None else check_rate(fs)
    suffix = path.suffix.lower()
    if suffix == ".mat":
        mat_keys = load_mat(path)
        if any(re.fullmatch(r"X\d+_(DE|FE|BA)_time", k) for k in mat_keys):
            meta = _mat_metadata(mat_keys)  # a record of `bearingsim synth` carries its rate
            from_meta = rate is None and "fs_hz" in meta
            if from_meta:
                rate = check_rate(meta["fs_hz"], f"fs_hz of {path.name}'s bearingsim_metadata")
            sig = read_cwru(path, "DE" if channel is None else str(channel), fs=rate, mat=mat_keys)
            if from_meta:
                sig = replace(sig, fs_source="file metadata")
            return _with(sig, rpm, unit_scale)
        data = _read_generic_mat(path, channel)
    elif suffix == ".npy":
        try:
            data = _column(np.load(path, allow_pickle=False), channel, str(path))
        except (ValueError, OSError, EOFError) as e:
            raise DataError(f"{path} is not a readable NPY array: {e}") from None
    elif suffix == ".wav":
        data, file_rate = _read_wav(path, channel)
        rate = rate if rate is not None else file_rate
    elif suffix in TEXT_SUFFIXES or suffix == "":
        data, time_rate = read_text(path, channel)
        rate = rate if rate is not None else (check_rate(time_rate, "the time column's rate") if time_rate else None)
    elif suffix == ".nc":
        data, nc_rate, nc_rpm = _read_synth_netcdf(path)
        rate = rate if rate is not None else nc_rate
        meta_rpm = nc_rpm
    else:
        raise DataError(f"{path}: unknown format {suffix!r}; readable: .mat, .npy, .wav, .nc (bearingsim synth), "
                        f"{', '.join(TEXT_SUFFIXES)}")  # fmt: skip
    fs_source = "given" if fs is not None else "file"
    if suffix != ".nc":
        meta = synth_metadata(path)  # `bearingsim synth` writes its rate and speed beside the samples
        meta_rpm = _constant_rpm(meta)
        if rate is None and "fs_hz" in meta:
            rate, fs_source = check_rate(meta["fs_hz"], f"fs_hz of {path.name}.json"), "file metadata"
    if rate is None:
        raise DataError(f"{path.name}: this {suffix or 'text'} file does not carry its sampling rate; give --fs HZ")
    data = check_samples(np.asarray(data, dtype=float) * unit_scale, str(path))
    sig = MeasuredSignal(data, rate, _rpm(meta_rpm), str(channel if channel is not None else 0), None, None,
                         str(path), "file metadata" if meta_rpm is not None else "", fs_source)  # fmt: skip
    return _with(sig, rpm, 1.0)  # a given speed wins, noted where it contradicts the metadata's


def _synth_meta(text: str) -> dict:
    """The metadata JSON ``text`` of a record written by ``bearingsim synth`` (it has ``bearingsim_version``),
    or {} for anything else."""
    import json

    try:
        meta = json.loads(text)
    except ValueError:
        return {}
    return meta if isinstance(meta, dict) and "bearingsim_version" in meta else {}


def _mat_metadata(mat_keys: dict) -> dict:
    """The ``bearingsim_metadata`` text of a .mat record written by ``bearingsim synth``, read, or {}."""
    raw = mat_keys.get("bearingsim_metadata")
    try:
        return _synth_meta(str(np.asarray(raw).reshape(-1)[0])) if raw is not None else {}
    except IndexError:
        return {}


def _constant_rpm(meta: dict) -> float | None:
    """The shaft speed [rev/min] of a synth record's metadata, or None when its scenario had a speed profile
    (a ramp or a fluctuation: ``rpm`` is then only where it started, and the speed is left to be estimated)."""
    import json

    if meta.get("rpm") is None:
        return None
    try:
        scenario = json.loads(meta["scenario"]) if isinstance(meta.get("scenario"), str) else meta.get("scenario")
    except ValueError:
        scenario = None
    if not isinstance(scenario, dict) or scenario.get("speed_profile") is not None:
        return None
    return float(meta["rpm"])


def synth_metadata(path: Path) -> dict:
    """The metadata ``bearingsim synth`` wrote beside a .npy, .csv or .wav record (``FILE.json``, with
    ``bearingsim_version``, ``fs_hz`` [Hz] and ``rpm`` [rev/min]), or {} where there is none."""
    try:
        return _synth_meta(path.with_name(path.name + ".json").read_text())
    except (OSError, UnicodeDecodeError):
        return {}


def _read_synth_netcdf(path: Path) -> tuple[np.ndarray, float | None, float | None]:
    """A NetCDF record of ``bearingsim synth``: its ``acceleration`` [m/s²], fs [Hz] and shaft speed [rev/min]."""
    import xarray as xr

    try:
        with xr.open_dataset(path) as ds:
            if "acceleration" not in ds:
                raise DataError(f"{path}: a NetCDF file without the variable 'acceleration' of bearingsim synth")
            data = np.asarray(ds["acceleration"].values, dtype=float)
            fs, rpm = ds.attrs.get("fs_hz"), _constant_rpm(dict(ds.attrs))
    except (OSError, ValueError) as e:
        raise DataError(f"{path} is not a readable NetCDF file: {e}") from None
    return data, (None if fs is None else check_rate(float(fs), f"fs_hz of {path.name}")), \
        (None if rpm is None else float(rpm))


def _rpm(rpm) -> float | None:
    if rpm is None:
        return None
    try:
        require_positive("rpm", rpm, "rev/min")
    except ValueError as e:
        raise DataError(str(e)) from None
    return float(rpm)


def _with(sig: MeasuredSignal, rpm, unit_scale: float) -> MeasuredSignal:
    """A CWRU signal with the caller's speed and scale (the file is in g, converted already: scale 1 keeps it)."""
    out = sig
    if rpm is not None:
        note = speed_note(_rpm(rpm), sig)
        out = replace(out, rpm=_rpm(rpm), rpm_source="given", notes=sig.notes + ((note,) if note else ()))
    if unit_scale != 1.0:
        out = replace(out, data=check_samples(out.data * unit_scale, sig.source))
    return out
