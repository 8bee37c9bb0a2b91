"""Trajectory analyses and storage: spectra are amplitude-correct, windows hold whole periods, data round-trip."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bearingsim as bs
from bearingsim.analysis import amplitude_spectrum, peak, stroboscopic
from bearingsim.analysis.spectrum import _periodic_hann, dominant_line


def test_spectrum_is_amplitude_correct_on_and_between_bins():
    fs, n = 1000.0, 1000
    t = np.arange(n) / fs
    sp = amplitude_spectrum(3.0 * np.sin(2 * np.pi * 50 * t) + 0.5, fs)
    assert sp.amplitude_near(50.0)[1] == pytest.approx(3.0, rel=1e-12)  # on a bin, Hann is exact
    assert sp.amplitude[0] == pytest.approx(0.0, abs=1e-12)  # mean removed
    # Between bins, Grandke's Hann interpolation recovers frequency and amplitude (to 1e-3 here: the
    # other half of the spectrum leaks a little into the line at 50 bins).
    sp2 = amplitude_spectrum(2.0 * np.cos(2 * np.pi * 50.37 * t), fs)
    f, a = sp2.peak()
    assert f == pytest.approx(50.37, abs=1e-3)
    assert a == pytest.approx(2.0, rel=1e-3)


def test_peak_rejects_empty_band():
    with pytest.raises(ValueError, match="no spectral bins"):
        peak(np.arange(10.0), np.ones(10), 20, 30)


def test_periodic_hann_is_numpys_bit_for_bit():
    # The mirrored half-window must be np.hanning(n + 1)[:-1] exactly, odd and even n, at sweep lengths too.
    for n in [*range(1, 600), 47040, 48139, 49152, 49999, 50000]:
        w = _periodic_hann(n)
        assert w.view(np.int64).tolist() == np.hanning(n + 1)[:-1].view(np.int64).tolist(), n


@settings(max_examples=300, deadline=None)
@given(n=st.integers(8, 3000), fs=st.sampled_from([1.0, 12000.0, 1e5, 48828.125]), seed=st.integers(0, 2**32 - 1),
       kind=st.sampled_from(["noise", "tone", "ties"]), fmin=st.floats(-10.0, 2e4), width=st.floats(0.0, 5e4),
       window=st.sampled_from(["hann", "rect"]), open_top=st.booleans())  # fmt: skip
def test_dominant_line_equals_the_spectrums_peak(n, fs, seed, kind, fmin, width, window, open_top):
    # The sweep's fast path (no frequency axis, no mask) returns the same two floats as the full spectrum.
    rng = np.random.default_rng(seed)
    t = np.arange(n) / fs
    x = {"noise": lambda: rng.standard_normal(n),
         "tone": lambda: np.sin(2 * np.pi * rng.uniform(0, fs / 2) * t) + 1e-3 * rng.standard_normal(n),
         "ties": lambda: np.round(2 * rng.standard_normal(n))}[kind]()  # fmt: skip
    fmin = fmin * fs / 2e4
    fmax = np.inf if open_top else fmin + width * fs / 5e4
    try:
        expected = amplitude_spectrum(x, fs, window).peak(fmin, fmax)
    except ValueError as e:
        with pytest.raises(ValueError, match="no spectral bins"):
            dominant_line(x, fs, fmin, fmax, window)
        assert "no spectral bins" in str(e)
        return
    got = dominant_line(x, fs, fmin, fmax, window)
    assert np.array(got).view(np.int64).tolist() == np.array(expected).view(np.int64).tolist()


def test_dominant_line_matches_with_numpy_scalars_and_extreme_bands():
    # float32 fs, fmin, fmax (compared in float64, as the frequency axis is), bands at the float limits: the
    # same floats as the full spectrum's peak, and no overflow warning (pytest turns none into errors here).
    import warnings

    x = np.random.default_rng(3).standard_normal(9)
    cases = [(7.3, np.float32(0.0), np.float32(0.8111111)), (np.float32(7.3), 1.0, np.inf),
             (10.0, 0.0, np.finfo(float).max), (10.0, 5e-324, 1e308),
             (np.float16(12.0), np.float32(1.0), np.float64(4.0))]
    for fs, fmin, fmax in cases:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            got = dominant_line(x, fs, fmin, fmax)
        assert got == amplitude_spectrum(x, fs).peak(fmin, fmax), (fs, fmin, fmax)


def test_stroboscopic_hermite_is_fourth_order():
    t = np.linspace(0, 1, 201)
    q, dq = np.sin(7 * t), 7 * np.cos(7 * t)
    ts, v = stroboscopic(t, q, dq, 0.0123)
    assert np.max(np.abs(v - np.sin(7 * ts))) < 1e-7


@pytest.fixture(scope="module")
def normal_run():
    return bs.simulate(bs.Scenario(), 1.0, 1e-5)


def test_steady_state_is_whole_varying_compliance_periods(normal_run):
    ss = normal_run.steady_state(0.2)
    T = normal_run.scenario.vc_period
    span = ss.t.size * ss.dt
    assert span / T == pytest.approx(round(span / T), abs=1e-3 / T * ss.dt + 1e-2)
    assert ss.t[0] >= 0.2 - ss.dt
    with pytest.raises(ValueError, match="shorter than one varying-compliance period"):
        normal_run.steady_state(0.999)


def test_normal_bearing_is_periodic_at_the_varying_compliance(normal_run):
    # At γ = 0 the normal bearing settles on a T-periodic orbit: its Poincaré points collapse to one point.
    sec = normal_run.steady_state(0.5).poincare()
    assert len(sec["t"]) > 40
    assert np.ptp(sec["y"]) < 1e-12 and np.ptp(sec["x"]) < 1e-12


def test_acceleration_from_equations_of_motion_matches_velocity_derivative(normal_run):
    ss = normal_run.steady_state()
    ax, ay = ss.acceleration()
    dvy = np.gradient(ss.vy, ss.t)
    assert np.max(np.abs(dvy - ay)[1:-1]) < 1e-3 * np.max(np.abs(ay))  # central differences: O(dt²)


def test_ball_forces_balance_the_load_on_average(normal_run):
    ss = normal_run.steady_state()
    q = ss.ball_forces()
    th = bs.model.ball_angles(ss.scenario, ss.t)
    fy = (q * np.sin(th)).sum(axis=1)
    assert fy.mean() == pytest.approx(ss.scenario.load_y, rel=1e-3)  # the mean of m ÿ + c ẏ is ≈ 0
    assert q.min() >= 0.0


def test_summary_keys_and_units(normal_run):
    s = normal_run.summary()
    for key in ("dominant_frequency_hz", "peak_to_peak_x_m", "peak_to_peak_y_m", "rms_velocity_y_m_s",
                "amplitude_at_vc_m_s", "steps", "wall_s"):  # fmt: skip
        assert key in s
    assert s["steps"] == 100000
    assert 0 < s["peak_to_peak_y_m"] < 1e-6


def test_save_refuses_a_name_that_is_not_netcdf(tmp_path):
    tr = bs.simulate(bs.Scenario(), 0.01, 1e-5)
    for name in ("run.csv", "run.zarr", "run"):
        with pytest.raises(ValueError, match=r"Trajectory.save writes NetCDF, so the name must end in .nc or .nc4"):
            tr.save(tmp_path / name)
    assert not any(tmp_path.iterdir())
    assert bs.Trajectory.load(tr.save(tmp_path / "run.NC")).y.size == tr.y.size


def test_save_and_load_round_trip(tmp_path):
    s = bs.Scenario(clearance=5e-6, defects=(bs.Defect("inner", position=0.3),), coupling="global")
    tr = bs.simulate(s, 0.05, 1e-5, method="newmark", ball_forces=True)
    path = tr.save(tmp_path / "run.nc")
    back = bs.Trajectory.load(path)
    assert back.scenario == s
    np.testing.assert_array_equal(back.y, tr.y)
    np.testing.assert_array_equal(back.forces, tr.forces)
    assert (back.method, back.steps, back.newton_iterations) == ("newmark", tr.steps, tr.newton_iterations)
    ds = tr.to_xarray()
    assert ds["x"].attrs["units"] == "m" and ds["vy"].attrs["units"] == "m/s" and ds["t"].attrs["units"] == "s"


def test_signal_arguments_are_checked(normal_run):
    with pytest.raises(ValueError, match="component = 'z'"):
        normal_run.signal("z")
    with pytest.raises(ValueError, match="quantity = 'jerk'"):
        normal_run.signal("y", "jerk")
