"""One run: scenario in, trajectory out."""

from __future__ import annotations

import time

from . import guards
from .errors import InputError
from .integrators import get_solver
from .model import Scenario
from .results import Trajectory


def simulate(
    scenario: Scenario | None = None,
    duration: float = 1.0,
    dt: float = 1e-5,
    method="rk4",
    *,
    save_every: int = 1,
    t0: float = 0.0,
    ball_forces: bool = False,
    check_step: bool = True,
    raise_on_failure: bool = True,
    **options,
) -> Trajectory:
    """Integrate eqs. (5)–(6) of ``scenario`` (default: the paper's §6 case) over ``duration``.

    Parameters
    ----------
    scenario : Scenario, optional
    duration : float
        Simulated time [s], > 0. Rounded to a whole number of steps. Numbers only (numpy scalars included);
        a string such as "1 s" is refused (convert with :func:`bearingsim.units.to_si`).
    dt : float
        Time step [s], > 0 (the paper's 1e-5).
    method : str or Solver
        "rk4" (default), "newmark" or "scipy", or a Solver; ``options`` go to its constructor.
    save_every : int
        Keep every n-th step [-].
    t0 : float
        Start time [s] (the ball and defect angles are those at t0).
    ball_forces : bool
        Also return each ball's contact force [N].
    check_step : bool
        Check ω_max·dt against the method's bound before running (raises StepTooLargeError).
    raise_on_failure : bool
        A run that fails numerically raises IntegrationError (default); with False it is returned with its
        ``status`` (a :class:`bearingsim.kernels.Status` other than COMPLETED), ``failure_time`` and the
        samples before the failure.

    Raises
    ------
    InputError
        Bad arguments, a speed or load outside the model's range, fewer than 10 steps per varying-compliance
        period, or a run whose steps or memory exceed the limits of :mod:`bearingsim.guards` (the message
        gives the estimate and what to change, e.g. ``save_every``).
    StepTooLargeError
        dt too large for the contact stiffness.
    IntegrationError
        The run blew up (NaN, runaway, Newton failure); the error names the time and the status.
    """
    scenario = guards.scenario(scenario)
    duration, dt = guards.positive("duration", duration, "s"), guards.positive("dt", dt, "s")
    t0 = guards.nonnegative("t0", t0, "s")
    save_every = guards.integer("save_every", save_every)
    nsteps = _steps(duration, dt, save_every)
    solver = get_solver(method, **options)
    guards.check_run(scenario, duration, dt, nsteps, save_every, solver, check_step)
    solver.prepare()
    start = time.perf_counter()
    raw = solver.integrate(scenario, t0, dt, nsteps, save_every)
    wall = time.perf_counter() - start
    if not raw.status.ok and raise_on_failure:
        raise solver.failure(raw)
    traj = _trajectory(raw, scenario, solver.name, dt, save_every, wall)
    if ball_forces:
        traj = Trajectory(**{**traj.__dict__, "forces": traj.ball_forces()})
    return traj


def _trajectory(raw, scenario: Scenario, method: str, dt: float, save_every: int, wall: float) -> Trajectory:
    """The Trajectory of a solver's RawSolution, with its Status and a message that says how it ended."""
    note = f"{raw.extra.get('events', 0)} defect window events"
    message = note if raw.status.ok else f"{raw.status.message} at t = {raw.fail_time:.6g} s; {note}"
    cols = raw.U[:, :4].T.copy()  # one transposing pass (four strided column copies took 2.5× as long)
    return Trajectory(
        t=raw.t, x=cols[0], y=cols[1], vx=cols[2], vy=cols[3],
        scenario=scenario, method=method, dt=float(dt), save_every=save_every, steps=raw.steps,
        substeps=raw.substeps, nfev=raw.nfev, newton_iterations=raw.newton_iterations, njev=raw.njev,
        status=raw.status, message=message, failure_time=raw.fail_time, wall_s=wall,
        structure=raw.U[:, 4:].copy() if raw.U.shape[1] > 4 else None,
    )  # fmt: skip


def _steps(duration: float, dt: float, save_every: int) -> int:
    """The number of steps of ``dt`` [s] in ``duration`` [s] (both checked by :mod:`bearingsim.guards`)."""
    nsteps = int(round(duration / dt))
    if nsteps < save_every:
        raise InputError(f"duration = {duration:g} s is shorter than dt × save_every = {dt * save_every:g} s")
    return nsteps
