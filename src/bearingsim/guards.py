"""Checks made before any long computation: argument types, the model's speed range, the time resolution of
the step, and the work (steps) and memory a command will take. Each refuses with the numbers.

The limits are module constants; the work and memory ones can be raised for one process with the environment
variables ``BEARINGSIM_MAX_STEPS`` (steps of one uninterruptible computation), ``BEARINGSIM_MAX_SWEEP_STEPS``
(a whole sweep, which is resumable) and ``BEARINGSIM_MAX_MEMORY_FRACTION`` (of the available memory).
"""

from __future__ import annotations

import math
import numbers
import os

from .errors import InputError

#: Fewest steps per varying-compliance period 1/f_vc (the forcing's fundamental) [-]; below it the forcing
#: and its first harmonics are sampled too coarsely for the spectra and Poincaré sections to mean anything.
MIN_STEPS_PER_PERIOD = 10
#: Highest speed factor n·d_m [rev/min · mm]: about 3e6 is the limit of rolling bearings even with jet
#: lubrication; beyond it the model (no centrifugal ball force, no gyroscopic moment) has no meaning.
MAX_SPEED_FACTOR = 4e6
#: Nominal compiled RK4 rate [steps/s] on one core, used to turn step counts into a time estimate.
NOMINAL_RATE = 2e6
#: Nominal rate of scipy's adaptive solvers [steps/s] (DOP853 at rtol 1e-10: 12 right-hand sides a step, called
#: from Python).
SCIPY_RATE = 2e3
#: Cost of one step of the variational (tangent) equations in plain steps [-].
VARIATIONAL_COST = 5.0
#: Bytes held per saved sample of a single run: the solver's output, the Trajectory's copies, the spectra
#: (measured: 170 B from the peak memory of `simulate --no-plots` at 2 s and 12 s).
BYTES_PER_SAMPLE = 200
#: The same with the figures of ``bearingsim simulate`` drawn (measured: 655 B).
BYTES_PER_SAMPLE_WITH_FIGURES = 700


def _env(name: str, default: float) -> float:
    try:
        return float(os.environ.get(name, default))
    except ValueError:
        return default


def max_steps() -> float:
    """Steps one uninterruptible computation (a run, a shooting, a Lyapunov spectrum) may take."""
    return _env("BEARINGSIM_MAX_STEPS", 1e9)


def max_sweep_steps() -> float:
    """Steps a whole sweep may take (it streams and resumes, so it may be long)."""
    return _env("BEARINGSIM_MAX_SWEEP_STEPS", 1e11)


def available_memory() -> float:
    """Available physical memory [bytes] (8 GB where the system does not say)."""
    try:
        return float(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return 8e9


def short(value, limit: int = 80) -> str:
    """``repr(value)`` cut to ``limit`` characters, with the length of a long sequence said."""
    text = repr(value)
    if len(text) <= limit:
        return text
    size = f" ({len(value)} entries)" if hasattr(value, "__len__") else ""
    return text[: limit - 5] + " …" + text[-3:] + size


# --- argument types --------------------------------------------------------------------------------------
def number(name: str, value, unit: str = "") -> float:
    """``value`` as a float: Python and numpy numbers are; strings, booleans and anything else are refused.

    The API takes SI numbers; a string with a unit is refused with the conversion to use (units belong at the
    edges: the CLI and scenario files).
    """
    u = f" {unit}" if unit else ""
    if isinstance(value, str):
        raise InputError(f"{name} = {short(value)} is a string; the API takes a number in {unit or 'SI units'} "
                         f"(convert with bearingsim.units.to_si({value!r}, ...))")  # fmt: skip
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputError(f"{name} = {short(value)} must be a number{u}")
    out = float(value)
    if not math.isfinite(out):
        raise InputError(f"{name} = {out!r}{u} must be a finite number")
    return out


def positive(name: str, value, unit: str = "") -> float:
    out = number(name, value, unit)
    if not out > 0:
        raise InputError(f"{name} = {out!r}{' ' + unit if unit else ''} must be a finite number > 0")
    return out


def nonnegative(name: str, value, unit: str = "") -> float:
    out = number(name, value, unit)
    if out < 0:
        raise InputError(f"{name} = {out!r}{' ' + unit if unit else ''} must be a finite number ≥ 0")
    return out


def integer(name: str, value, minimum: int = 1) -> int:
    """An int (numpy integers included, booleans and floats refused) ≥ ``minimum``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InputError(f"{name} = {short(value)} must be an integer ≥ {minimum}")
    if value < minimum:
        raise InputError(f"{name} = {value} must be an integer ≥ {minimum}")
    return int(value)


def scenario(value):
    """The Scenario itself, or a clear error for anything else (a bearing name, a dict, …)."""
    from .model import Scenario

    if value is None:
        return Scenario()
    if not isinstance(value, Scenario):
        raise InputError(f"scenario = {short(value)} must be a bearingsim.Scenario "
                         f"(e.g. Scenario(bearing='6205')), not a {type(value).__name__}")  # fmt: skip
    return value


# --- physics and resolution ------------------------------------------------------------------------------
def at_rpm(s, rpm: float):
    """``s`` at the shaft speed ``rpm`` [rev/min]."""
    return s.replace(rpm=rpm)


def check_speed(s) -> None:
    """Refuse speeds beyond any rolling bearing's (speed factor n·d_m above :data:`MAX_SPEED_FACTOR`)."""
    factor = s.rpm * s.bearing.pitch_diameter * 1e3
    if factor > MAX_SPEED_FACTOR:
        limit = MAX_SPEED_FACTOR / (s.bearing.pitch_diameter * 1e3)
        raise InputError(
            f"speed {s.rpm:g} rev/min is outside the model's range: the speed factor n·d_m = {factor:.3g} "
            f"rev/min·mm exceeds {MAX_SPEED_FACTOR:.0e} (no rolling bearing runs faster; the model has no "
            f"centrifugal ball force); for this bearing use ≤ {limit:.4g} rev/min"
        )


def check_load(s) -> None:
    """Refuse loads that would compress the contacts past the runaway limit even shared by all balls: the
    static compression is at least (F/(K·Z))^(2/3) (eq. (1)), F the load plus the unbalance."""
    from .kernels import DEFAULT_OPTIONS

    limit = DEFAULT_OPTIONS.max_displacement
    force = math.hypot(s.load_x, s.load_y) + s.unbalance
    compression = (force / (s.contact_stiffness * s.bearing.n_balls)) ** (2 / 3)
    if compression > limit:
        raise InputError(
            f"load ({s.load_x:g}, {s.load_y:g}) N with unbalance {s.unbalance:g} N is outside the model's range: "
            f"even shared by all {s.bearing.n_balls} balls it compresses the contacts by {compression:.3g} m, past "
            f"the {limit:g} m limit of the elastic contact model"
        )


def check_model_range(s) -> None:
    """The speed and the load within the model's range (:func:`check_speed`, :func:`check_load`)."""
    check_speed(s)
    check_load(s)


def check_resolution(s, dt: float, flag: str = "dt") -> None:
    """Refuse a step that samples the varying-compliance period 1/f_vc with fewer than
    :data:`MIN_STEPS_PER_PERIOD` steps."""
    per_period = s.vc_period / dt
    if per_period < MIN_STEPS_PER_PERIOD:
        raise InputError(
            f"{flag} = {dt:g} s gives {per_period:.3g} steps per varying-compliance period ({s.vc_period:.3g} s "
            f"at {s.rpm:g} rev/min); at least {MIN_STEPS_PER_PERIOD} are needed: use {flag} ≤ "
            f"{s.vc_period / MIN_STEPS_PER_PERIOD:.3g} s or a lower speed"
        )


def passage_steps(s, dt: float) -> float:
    """Steps per fastest defect passage (inf without defects) [-]."""
    w = s.windows()
    if w.count == 0:
        return math.inf
    import numpy as np

    return float(np.min(2 * w.half_width / np.abs(w.rate))) / dt


def warn_passage(s, dt: float) -> None:
    """Warn when a step is longer than the fastest defect passage: the window is still integrated exactly (the
    step is split at its edges), but the ringing it excites is resolved only as well as dt allows."""
    n = passage_steps(s, dt)
    if n < 1:
        import warnings

        warnings.warn(f"dt = {dt:g} s is longer than the defect passage ({n * dt * 1e6:.3g} µs at {s.rpm:g} "
                      "rev/min): its ringing is poorly resolved; consider a smaller dt", stacklevel=3)  # fmt: skip


def check_step(s, dt: float, method: str, flag: str = "dt") -> None:
    """Speed range, resolution and the method's stability bound (ω_max·dt), all before any step is taken."""
    from .integrators import get_solver

    check_speed(s)
    get_solver(method).check_step(s, dt)
    check_resolution(s, dt, flag)


# --- work and memory -------------------------------------------------------------------------------------
def _duration_text(seconds: float) -> str:
    for unit, size in (("days", 86400), ("h", 3600), ("min", 60)):
        if seconds >= size:
            return f"{seconds / size:.3g} {unit}"
    return f"{seconds:.3g} s"


def check_work(steps: float, what: str, hint: str, limit: float | None = None, rate: float = NOMINAL_RATE) -> None:
    """Refuse a computation of more than ``limit`` steps at the nominal rate (default :func:`max_steps`; steps
    of a slower method, at ``rate`` [steps/s], count for more), saying how long it would take and what to
    change (``hint``)."""
    limit = max_steps() if limit is None else limit
    if steps / rate > limit / NOMINAL_RATE:
        env = "BEARINGSIM_MAX_SWEEP_STEPS" if limit == max_sweep_steps() else "BEARINGSIM_MAX_STEPS"
        raise InputError(
            f"{what} would take {steps:.3g} steps (about {_duration_text(steps / rate)} at {rate:.0e} steps/s), "
            f"more than the limit of {limit:.3g} steps at {NOMINAL_RATE:.0e} steps/s "
            f"({_duration_text(limit / NOMINAL_RATE)}): {hint} (or set {env})"
        )


def check_memory(nbytes: float, what: str, hint: str) -> None:
    """Refuse to allocate more than a fraction (default a half) of the available memory."""
    avail = available_memory()
    fraction = _env("BEARINGSIM_MAX_MEMORY_FRACTION", 0.5)
    if nbytes > fraction * avail:
        raise InputError(
            f"{what} needs about {nbytes / 1e9:.3g} GB of memory, more than {fraction:.0%} of the "
            f"{avail / 1e9:.3g} GB available: {hint}"
        )


def check_run(s, duration: float, dt: float, nsteps: int, save_every: int, solver, check_step: bool) -> None:
    """Everything :func:`bearingsim.simulate` checks before a run: speed, resolution, the method's step bound,
    steps and memory, and an initial displacement inside the runaway limit."""
    check_model_range(s)
    limit = solver.max_displacement
    for name, value in zip(("x", "y"), s.initial_state[:2]):
        if not abs(value) < limit:
            raise InputError(f"initial_state {name} = {value:g} m is not inside the runaway limit ±{limit:g} m "
                             f"(|x|, |y|): the run would stop at its first step; start near the bearing's centre "
                             f"(the default is (1e-6, 1e-6, 0, 0))")  # fmt: skip
    if check_step:
        solver.check_step(s, dt)
        check_resolution(s, dt)
        warn_passage(s, dt)
    if getattr(solver, "explicit_adaptive", False):
        # An explicit adaptive method needs at least ω_max·t/3.3 steps (its stability bound): a stiff case
        # (tiny mass, huge stiffness) would otherwise run for hours.
        from .model import max_angular_frequency

        steps = max_angular_frequency(s) * duration / 3.3
        check_work(steps, f"simulating {duration:g} s with {solver.name} ({solver.solver}, stiff: ω_max = "
                   f"{max_angular_frequency(s):.3g} rad/s)", "use rk4 or newmark, or a shorter duration",
                   rate=SCIPY_RATE)  # fmt: skip
    check_work(nsteps, f"simulating {duration:g} s with {solver.name}", "shorten the duration")
    check_samples(duration, dt, save_every)


def check_samples(duration: float, dt: float, save_every: int, per_sample: float = BYTES_PER_SAMPLE) -> None:
    """Refuse a run whose saved samples (``per_sample`` bytes each) would not fit in memory; the message gives
    the ``save_every`` that fits."""
    n_out = int(round(duration / dt)) // save_every + 1
    fits = math.ceil(n_out * per_sample / (0.25 * available_memory())) * save_every
    check_memory(n_out * per_sample, f"keeping {n_out:.3g} samples ({duration:g} s every {dt * save_every:g} s)",
                 f"keep every n-th step (save_every, --save-every ≥ {fits}) or simulate a shorter duration")  # fmt: skip


# --- the stability analyses ------------------------------------------------------------------------------
def check_lyapunov(s, duration, transient, dt, interval) -> tuple[float, float, float, float]:
    """Validated (duration, transient, dt, interval) [s] of :func:`~bearingsim.stability.lyapunov_spectrum`,
    with the speed, the step (RK4 bound, steps per period) and the work checked."""
    s = scenario(s)
    duration, transient = positive("duration", duration, "s"), nonnegative("transient", transient, "s")
    dt = positive("dt", dt, "s")
    interval = s.vc_period if interval is None else positive("interval", interval, "s")
    if interval > duration:
        raise InputError(f"interval = {interval:g} s is longer than duration = {duration:g} s: the exponents are "
                         f"averaged over whole intervals between re-orthonormalisations; give interval ≤ duration "
                         f"(default: one varying-compliance period, {s.vc_period:.3g} s)")  # fmt: skip
    check_model_range(s)
    h = interval / max(1, math.ceil(interval / dt))
    check_resolution(s, h)
    check_step(s, h, "rk4")
    steps = (duration + transient) / h * VARIATIONAL_COST
    check_work(steps, f"a Lyapunov spectrum over {duration:g} s after {transient:g} s", "shorten the duration "
               "and the transient")  # fmt: skip
    return duration, transient, dt, interval


def check_shooting(s, n, rational, dt, transient, max_iter) -> None:
    """Refuse a shooting whose period needs more steps than :func:`max_steps` allows (``n``·T/dt per Newton
    iteration), or whose arguments are not valid."""
    from .stability.periodic import forcing_period

    s = scenario(s)
    n = integer("period multiple n (--period-multiple)", n)
    if rational is not None:
        integer("rational (--rational)", rational)
    dt, transient = positive("dt", dt, "s"), nonnegative("transient", transient, "s")
    integer("max_iter", max_iter)
    check_model_range(s)
    period = forcing_period(s, rational).period * n
    steps = max(64, math.ceil(period / dt))
    check_step(s, period / steps, "rk4")
    work = (max(transient, period) / (period / steps) + steps * 2 * (max_iter + 1)) * VARIATIONAL_COST
    check_work(work, f"shooting over a period of {period:.4g} s ({steps:.3g} steps, n = {n}"
               + (f", rational = {rational}" if rational else "") + f", up to {max_iter} Newton iterations)",
               "choose a smaller period multiple n (--period-multiple) or rational (--rational)")  # fmt: skip


def check_continuation(s, rpm_start, rpm_end, steps_per_period, n) -> None:
    """Speeds finite, positive and distinct, within the model's range; at least :data:`MIN_STEPS_PER_PERIOD`
    steps per period."""
    s = scenario(s)
    a = positive("rpm_start (--rpm-start)", rpm_start, "rev/min")
    b = positive("rpm_end (--rpm-end)", rpm_end, "rev/min")
    if a == b:
        raise InputError(f"rpm_start = rpm_end = {a:g} rev/min: give two different speeds")
    integer("n", n)
    spp = integer("steps_per_period (--steps-per-period)", steps_per_period, MIN_STEPS_PER_PERIOD)
    for rpm in (a, b):
        fast = at_rpm(s, rpm)
        check_model_range(fast)
        check_step(fast, fast.vc_period / spp, "rk4", "the step (vc period / steps_per_period)")


# --- sweeps ----------------------------------------------------------------------------------------------
#: Most values one sweep axis may hold (a range is counted before it is made) [-].
MAX_AXIS_VALUES = 1_000_000


def check_axis_length(flag: str, text: str, n: int) -> None:
    if n > MAX_AXIS_VALUES:
        raise InputError(f"{flag} = {text!r} has {n:.3g} values, more than {MAX_AXIS_VALUES:.0e}: use a larger step")


def check_sweep_spec(spec, path=None) -> None:
    """Before a sweep creates its store: the work of one run and of the whole sweep, the store's size
    against the free disk, and the speed, resolution and step bound of its extreme runs."""
    import itertools

    from .integrators import get_solver
    factor = 2 if spec.lyapunov else 1
    rpms = spec.axes.get("rpm", (spec.base.rpm,))
    fastest = at_rpm(spec.base, max(rpms))
    check_speed(fastest)
    slow_plan, fast_plan = spec.plan(at_rpm(spec.base, min(rpms))), spec.plan(fastest)
    check_resolution(fastest, fast_plan["dt"], "--dt")
    per_run = max(p["n_transient"] + p["n_record"] for p in (slow_plan, fast_plan)) * factor
    hint = "shorten --transient and --record"
    check_work(per_run, "one run of the sweep", hint)
    check_work(per_run * spec.n_runs, f"the sweep ({spec.n_runs:.4g} runs)", "fewer runs or " + hint,
               max_sweep_steps())  # fmt: skip
    if path is not None:
        _check_disk(spec, path)
    dt = max(slow_plan["dt"], fast_plan["dt"])
    solver = get_solver(spec.method)
    others = [(k, v) for k, v in spec.axes.items() if k != "rpm"]
    for values in itertools.product(*(v for _, v in others)):
        run = spec.base if not others else _sweep_point(spec, dict(zip((k for k, _ in others), values)))
        check_load(run)
        solver.check_step(run, dt)


def _sweep_point(spec, point: dict):
    """The scenario of a sweep point given without its speed (the step bound does not depend on it)."""
    import numpy as np

    index = tuple(0 if name == "rpm" else list(values).index(point[name]) for name, values in spec.axes.items())
    return spec.scenario(int(np.ravel_multi_index(index, spec.shape)))


def _check_disk(spec, path) -> None:
    import shutil
    from pathlib import Path

    from .sweep.runner import memory_estimate

    store = memory_estimate(spec)["store"]
    folder = Path(path).absolute()
    while not folder.exists():
        folder = folder.parent
    free = shutil.disk_usage(folder).free
    if store > 0.9 * free:
        raise InputError(f"the sweep's store needs about {store / 1e9:.3g} GB (uncompressed), more than the "
                         f"{free / 1e9:.3g} GB free on {str(folder)!r}: fewer runs, or no --keep-tail")  # fmt: skip
