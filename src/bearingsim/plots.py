"""Figures (matplotlib, imported lazily; figures are built without pyplot, so no backend is touched).

The panels follow the paper's Figs. 4–7: (a, b) displacements, (c, d) velocities, (h) velocity spectrum,
and Figs. 9, 11, 13, 15: phase trajectories; plus the Poincaré section at the varying-compliance period.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

MICRO = 1e6


def _figure(**kw):
    from matplotlib.figure import Figure

    return Figure(**kw)


def _axes(ax, **fig_kw):
    if ax is not None:
        return ax.figure, ax
    fig = _figure(**fig_kw)
    return fig, fig.add_subplot()


def plot_time_series(traj, component="x", quantity="displacement", ax=None):
    """Displacement [µm] or velocity [mm/s] of one component against time [s]."""
    fig, ax = _axes(ax, figsize=(6, 3))
    sig = traj.signal(component, quantity)
    scale, unit = (MICRO, "µm") if quantity == "displacement" else (1e3, "mm/s")
    ax.plot(traj.t, sig * scale, lw=0.6)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(f"{component} {quantity} [{unit}]")
    return fig


def _marks(traj, fmax):
    f = traj.scenario.frequencies
    marks = {"f_s": f.shaft_hz, "FTF": f.ftf_hz, "BPFO = f_vc": f.bpfo_hz, "BPFI": f.bpfi_hz, "2·BSF": 2 * f.bsf_hz}
    return {k: v for k, v in marks.items() if v < fmax}


def _steady(traj, steady):
    """The steady state to draw: the one the caller computed (with its scenario's transient), else the default."""
    return traj.steady_state() if steady is None else steady


def plot_spectrum(traj, component="y", quantity="velocity", fmax=None, ax=None, harmonics=3, steady=None):
    """Amplitude spectrum of the steady state with the characteristic frequencies and their harmonics marked."""
    fig, ax = _axes(ax, figsize=(6, 3))
    ss = _steady(traj, steady)
    sp = ss.spectrum(component, quantity)
    fmax = fmax or min(sp.frequency[-1], 1000.0)
    sel = sp.frequency <= fmax
    scale, unit = {"displacement": (MICRO, "µm"), "velocity": (MICRO, "µm/s"), "acceleration": (1.0, "m/s²")}[quantity]
    ax.plot(sp.frequency[sel], sp.amplitude[sel] * scale, lw=0.8, color="k")
    colours = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"]
    for (name, f0), col in zip(_marks(traj, fmax).items(), colours):
        for n in range(1, harmonics + 1):
            if n * f0 <= fmax:
                ax.axvline(n * f0, color=col, lw=0.8, ls="--" if n > 1 else "-", alpha=0.6,
                           label=name if n == 1 else None)  # fmt: skip
    fd, _ = sp.peak(fmin=1.0, fmax=fmax)
    ax.set_title(f"{quantity} {component}: largest line {fd:.2f} Hz", fontsize=9)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(f"amplitude [{unit}]")
    ax.legend(fontsize=7, loc="upper right")
    return fig


def plot_phase(traj, component="y", ax=None, steady=None):
    """Phase trajectory (displacement [µm], velocity [mm/s]) of the steady state."""
    fig, ax = _axes(ax, figsize=(4, 4))
    q, v = _steady(traj, steady).phase_trajectory(component)
    ax.plot(q * MICRO, v * 1e3, lw=0.4)
    ax.set_xlabel(f"{component} [µm]")
    ax.set_ylabel(f"d{component}/dt [mm/s]")
    return fig


def plot_poincare(traj, component="y", ax=None, steady=None):
    """Poincaré section at the varying-compliance period (steady state)."""
    fig, ax = _axes(ax, figsize=(4, 4))
    sec = _steady(traj, steady).poincare()
    ax.plot(sec[component] * MICRO, sec["v" + component] * 1e3, ".", ms=3)
    ax.set_xlabel(f"{component} [µm]")
    ax.set_ylabel(f"d{component}/dt [mm/s]")
    ax.set_title(f"Poincaré section, T = 1/f_vc ({len(sec['t'])} points)", fontsize=9)
    return fig


def plot_response(traj, fmax=None, steady=None):
    """The paper's panels for one case: (a–d) time series, (h) velocity spectra, phase trajectories and the
    Poincaré section, on one figure (``steady``: the steady state to draw; default ``traj.steady_state()``)."""
    steady = _steady(traj, steady)
    fig = _figure(figsize=(12, 11), layout="constrained")
    axs = fig.subplots(4, 2)
    labels = iter("abcdefghij")
    for ax, (comp, qty) in zip(axs[:2].ravel(), [("x", "displacement"), ("y", "displacement"),
                                                  ("x", "velocity"), ("y", "velocity")]):  # fmt: skip
        plot_time_series(traj, comp, qty, ax=ax)
        ax.set_title(f"({next(labels)})", loc="left", fontsize=9)
    for ax, comp in zip(axs[2], ("x", "y")):
        plot_spectrum(traj, comp, "velocity", fmax=fmax, ax=ax, steady=steady)
    plot_phase(traj, "x", ax=axs[3, 0], steady=steady)
    plot_phase(traj, "y", ax=axs[3, 1], steady=steady)
    sec = steady.poincare()
    axs[3, 1].plot(sec["y"] * MICRO, sec["vy"] * 1e3, "r.", ms=4, label="Poincaré (T = 1/f_vc)")
    axs[3, 1].legend(fontsize=7)
    s = traj.scenario
    fig.suptitle(f"{s.bearing.name}: {s.case}, {s.rpm:.0f} rev/min, clearance {s.clearance * MICRO:g} µm, "
                 f"{traj.method} dt = {traj.dt:g} s")  # fmt: skip
    return fig


def save_figures(traj, out_dir, fmax=None, steady=None) -> list[Path]:
    """Write response.png, spectrum.png, phase.png and poincare.png into ``out_dir``; return the paths.
    ``steady``: the steady state the summary used (so figures and numbers agree); default ``traj.steady_state()``."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    steady = _steady(traj, steady)
    figures = {
        "response.png": plot_response(traj, fmax=fmax, steady=steady),
        "spectrum.png": plot_spectrum(traj, "y", "velocity", fmax=fmax, steady=steady),
        "phase.png": plot_phase(traj, "y", steady=steady),
        "poincare.png": plot_poincare(traj, "y", steady=steady),
    }
    paths = []
    for name, fig in figures.items():
        if name != "response.png":
            fig.set_layout_engine("constrained")
        fig.savefig(out / name, dpi=110)
        paths.append(out / name)
    return paths


def _characteristic_lines(ax, ds, clearance, rpm, max_harmonic=4):
    from .analysis.resonance import characteristic_speeds
    from .model import Scenario

    base = Scenario.from_json(ds.attrs["scenario"]).replace(clearance=float(clearance))
    for r, k, fn in characteristic_speeds(base, float(rpm.min()), float(rpm.max()), max_harmonic):
        ax.axvline(r, color="0.6", lw=0.7, ls=":")
        ax.annotate(f"{k}f_vc={fn:.0f}Hz", (r, 1.0), xycoords=("data", "axes fraction"), rotation=90, fontsize=6,
                    va="top", ha="right", color="0.4")  # fmt: skip


def _draw_branch(ax, branch, comp, color="k", label=""):
    """A continued branch's peak-to-peak [µm] against speed: stable solid, unstable dashed; returns it."""
    pp = getattr(branch, f"peak_to_peak_{comp}") * MICRO
    ax.plot(branch.rpm, np.where(branch.stable, pp, np.nan), "-", color=color, lw=0.9, label=f"{label}stable periodic")
    ax.plot(branch.rpm, np.where(~branch.stable, pp, np.nan), "--", color=color, lw=0.8,
            label=f"{label}unstable periodic")  # fmt: skip
    return pp


def _case(ds, case):
    """The sweep ``ds`` at one defect ``case`` (all of it without a case axis); a case it has not is refused."""
    if "case" not in ds.dims:
        return ds
    cases = ds["case"].values.tolist()
    if case not in cases:
        from .errors import InputError

        raise InputError(f"case = {case!r} is not in this sweep; its cases: {', '.join(map(str, cases))}")
    return ds.sel(case=case)


def _needs(ds, name: str, what: str) -> None:
    """Refuse a figure of a store that lacks the variable ``name`` (a store of an older version)."""
    if name not in ds:
        from .errors import InputError

        raise InputError(f"this sweep store has no {name!r} (written by an older version): {what} cannot be drawn; "
                         "rerun the sweep into a new store for it")  # fmt: skip


def plot_sweep_response(ds, case="normal", branches=None):
    """Peak-to-peak displacement [µm] against shaft speed [rev/min], one row per clearance, horizontal and
    vertical side by side (the paper's Figs. 8, 10, 12, 14), with the characteristic speeds k·f_vc = f_n and,
    when ``branches`` {clearance [m]: Branch} are given, the continued periodic orbits (stable solid,
    unstable dashed)."""
    sub = _case(ds, case)
    clearances = sub["clearance"].values if "clearance" in sub.dims else [None]
    fig = _figure(figsize=(10, 2.8 * len(clearances)), layout="constrained")
    axs = np.atleast_2d(fig.subplots(len(clearances), 2, squeeze=False))
    rpm = sub["rpm"].values
    for row, g in zip(axs, clearances):
        cur = sub.sel(clearance=g) if g is not None else sub
        for ax, comp, label in zip(row, ("x", "y"), ("horizontal", "vertical")):
            pp = cur[f"peak_to_peak_{comp}"]
            pp = pp.squeeze(drop=True)
            ax.plot(rpm, pp.values * MICRO, ".", ms=2.5, color="tab:blue", label="time integration")
            b = (branches or {}).get(float(g)) if g is not None else None
            if b is not None:
                _draw_branch(ax, b, comp)
            if comp == "x" and (b is not None or g == clearances[0]):
                ax.legend(fontsize=6, loc="upper right")
            title = f"{case}: {label}" + (f", γ = {g * MICRO:g} µm" if g is not None else "")
            ax.set_title(title, fontsize=9)
            ax.set_xlabel("shaft speed [rev/min]")
            ax.set_ylabel(f"peak-to-peak {comp} [µm]")
            if g is not None:
                _characteristic_lines(ax, ds, g, rpm)
    return fig


def plot_bifurcation(ds, case="normal", component="y"):
    """Poincaré samples (every varying-compliance period) of the displacement [µm] against speed."""
    sub = _case(ds, case)
    clearances = sub["clearance"].values if "clearance" in sub.dims else [None]
    fig = _figure(figsize=(8, 2.8 * len(clearances)), layout="constrained")
    axs = np.atleast_1d(fig.subplots(len(clearances), 1, squeeze=False)[:, 0])
    rpm = sub["rpm"].values
    for ax, g in zip(axs, clearances):
        cur = sub.sel(clearance=g) if g is not None else sub
        pts = cur[f"poincare_{component}"].squeeze(drop=True).values  # (rpm, section)
        rr = np.broadcast_to(rpm[:, None], pts.shape)
        ax.plot(rr.ravel(), pts.ravel() * MICRO, ",", color="k", alpha=0.6)
        ax.set_title(f"{case}: bifurcation diagram" + (f", γ = {g * MICRO:g} µm" if g is not None else ""), fontsize=9)
        ax.set_xlabel("shaft speed [rev/min]")
        ax.set_ylabel(f"{component} at t = kT [µm]")
        if g is not None:
            _characteristic_lines(ax, ds, g, rpm)
    return fig


def plot_validation(rc, fmax=500.0):
    """One record against the model (the paper's Figs. 4–7 e–h): (e) measured signal, (f) denoised, (g) the
    measured spectrum (denoised; envelope for a fault), (h) the model's vertical velocity spectrum."""
    fig = _figure(figsize=(12, 7), layout="constrained")
    axs = fig.subplots(2, 2)
    n = int(min(rc.raw.size, 0.25 * rc.signal_fs))
    t = np.arange(n) / rc.signal_fs
    axs[0, 0].plot(t, rc.raw[:n], lw=0.5)
    axs[0, 0].set_title(f"(e) record {rc.record} ({rc.condition}, {rc.rpm:.0f} rev/min), drive end", fontsize=9)
    axs[0, 1].plot(t, rc.denoised[:n], lw=0.5, color="tab:green")
    axs[0, 1].set_title("(f) wavelet-denoised (sym8, universal soft threshold)", fontsize=9)
    for ax in axs[0]:
        ax.set_xlabel("time [s]")
        ax.set_ylabel("acceleration [m/s²]")
    meas = rc.envelope if rc.envelope is not None else rc.spectrum
    sel = meas.frequency <= fmax
    axs[1, 0].plot(meas.frequency[sel], meas.amplitude[sel], lw=0.7, color="k")
    axs[1, 0].set_title(f"(g) measured: {rc.measured_method}; line {rc.measured.found_hz:.2f} Hz", fontsize=9)
    axs[1, 0].set_ylabel("amplitude [m/s²]")
    sp = rc.trajectory.spectrum("y", "velocity")
    sel = sp.frequency <= fmax
    axs[1, 1].plot(sp.frequency[sel], sp.amplitude[sel] * MICRO, lw=0.7, color="k")
    axs[1, 1].set_title(f"(h) model: vertical velocity; line {rc.simulated.found_hz:.2f} Hz", fontsize=9)
    axs[1, 1].set_ylabel("amplitude [µm/s]")
    for ax in axs[1]:
        ax.axvline(rc.theory_hz, color="tab:red", lw=0.8, ls="--", label=f"theory {rc.theory_hz:.2f} Hz")
        ax.set_xlabel("frequency [Hz]")
        ax.legend(fontsize=7)
    return fig


def plot_motion_map(ds, case="normal"):
    """Motion type over (speed, clearance) for one case: periodic (with its period), quasi-periodic, chaotic."""
    from matplotlib.colors import BoundaryNorm, ListedColormap

    from .stability.classify import MOTION_NAMES

    _needs(ds, "motion_type", "the motion map")
    sub = _case(ds, case)
    codes = sub["motion_type"].squeeze(drop=True)
    if "clearance" not in codes.dims:
        codes = codes.expand_dims("clearance")
    codes = codes.transpose("clearance", "rpm").values
    rpm = sub["rpm"].values
    gam = np.atleast_1d(sub["clearance"].values) * MICRO if "clearance" in sub.dims else np.array([0.0])
    fig = _figure(figsize=(10, 1.0 + 0.6 * len(gam)), layout="constrained")
    ax = fig.add_subplot()
    colours = ["0.8", "tab:blue", "tab:green", "tab:red", "0.5"]
    cmap = ListedColormap(colours)
    norm = BoundaryNorm([-1.5, 0.5, 1.5, 2.5, 3.5, 4.5], cmap.N)
    ax.pcolormesh(rpm, np.arange(len(gam)), np.where(codes < -1, -1, codes), cmap=cmap, norm=norm, shading="nearest")
    ax.set_yticks(np.arange(len(gam)), [f"{g:g} µm" for g in gam])
    ax.set_xlabel("shaft speed [rev/min]")
    ax.set_ylabel("clearance")
    ax.set_title(f"{case}: motion type (Poincaré section, 0–1 test)", fontsize=9)
    from matplotlib.patches import Patch

    ax.legend(handles=[Patch(color=c, label=MOTION_NAMES[k]) for k, c in zip((-1, 1, 2, 3, 4), colours)],
              fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))  # fmt: skip
    return fig


def plot_branch(branch, ds=None, case=None, extra=()):
    """A continued branch (stable solid, unstable dashed) of peak-to-peak displacement against speed, with the
    bifurcations marked, over the sweep's peak-to-peak curve when a sweep dataset is given; ``extra`` branches
    (period-doubled ones) are drawn in colour."""
    fig = _figure(figsize=(10, 4), layout="constrained")
    axs = fig.subplots(1, 2)
    s = branch.scenario
    for ax, comp in zip(axs, ("x", "y")):
        if ds is not None:
            sub = ds.sel(case=case or s.case) if "case" in ds.dims else ds
            if "clearance" in sub.dims:
                sub = sub.sel(clearance=s.clearance, method="nearest")
            ax.plot(sub["rpm"].values, sub[f"peak_to_peak_{comp}"].squeeze(drop=True).values * MICRO, ".",
                    color="0.6", ms=3, label="sweep (time integration)")  # fmt: skip
        pp = _draw_branch(ax, branch, comp)
        for c, col in zip(extra, ("tab:orange", "tab:green", "tab:purple", "tab:brown")):
            _draw_branch(ax, c, comp, col, f"period-{c.period_multiple} ")
        for b in branch.bifurcations:
            i = int(np.argmin(np.abs(branch.rpm - b["rpm"])))
            marker = {"fold": "o", "period doubling": "s", "Neimark–Sacker": "^"}[b["type"]]
            ax.plot(b["rpm"], pp[i], marker, color="tab:red", ms=5, mfc="none")
        ax.set_xlabel("shaft speed [rev/min]")
        ax.set_ylabel(f"peak-to-peak {comp} [µm]")
        ax.set_title(f"{s.case}, γ = {s.clearance * MICRO:g} µm: continuation (o fold, □ period doubling, △ NS)",
                     fontsize=8)  # fmt: skip
    axs[0].legend(fontsize=7)
    return fig


def plot_phase_grid(trajectories, title=""):
    """Phase trajectories (x–ẋ and y–ẏ) of several steady states, one row each: the paper's Figs. 9, 11,
    13, 15. ``trajectories`` is a list of (label, Trajectory)."""
    fig = _figure(figsize=(8, 2.3 * len(trajectories)), layout="constrained")
    axs = np.atleast_2d(fig.subplots(len(trajectories), 2, squeeze=False))
    for row, (label, tr) in zip(axs, trajectories):
        for ax, comp, k in zip(row, ("x", "y"), (1, 2)):
            q, v = tr.phase_trajectory(comp)
            ax.plot(q * MICRO, v * 1e3, lw=0.3)
            ax.set_title(f"({label}{k}) {tr.scenario.rpm:.0f} rev/min, γ = {tr.scenario.clearance * MICRO:g} µm",
                         fontsize=8)  # fmt: skip
            ax.set_xlabel(f"{comp} [µm]", fontsize=8)
            ax.set_ylabel(f"d{comp}/dt [mm/s]", fontsize=8)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig
