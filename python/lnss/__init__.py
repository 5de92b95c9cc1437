"""lnss — lunar navigation satellite time transfer from Earth-GPS, in Python.

A thin driver over the same C++ pipeline as the ``lnss`` command: every function calls the
pipeline function the matching subcommand calls and returns its record as a dict (the JSON of
that subcommand's summary.json) and its large tables as numpy arrays. Units are SI and in
every name (``range_m``, ``cn0_dbhz``, ``t_s``), as in the C++ API.

    import lnss
    scene = lnss.load_scene("scenes/elfo.toml", duration_days=1)
    obs = lnss.visibility(scene, "ELFO")
    obs.summary["max_ecop_s"], obs.schedule["cn0_dbhz"]
    run = lnss.filter(obs, clock="CSAC", m=5)
    run.summary["rms_bias_us"], run.series["bias_error_m"]

Long calls release the GIL and can be interrupted with Ctrl-C (KeyboardInterrupt within
~50 ms; the abandoned computation finishes in a background thread, see docs/python.md).
Bad input raises lnss.InputError (a ValueError) with file, line, field and expected.
"""

from __future__ import annotations

import atexit as _atexit
import datetime as _datetime
import os as _os
from typing import Iterable, Optional, Sequence, Union

import numpy as _np

from . import _lnss
from ._lnss import (  # noqa: F401  (re-exported)
    CoverageError,
    Epoch,
    Error,
    FilterResult,
    InputError,
    NumericalError,
    Observation,
    ProperTime,
    Scene,
    Trajectory,
    UsageError,
)

__version__: str = _lnss.__version__

__all__ = [
    "__version__", "Epoch", "Scene", "Trajectory", "Observation", "FilterResult", "ProperTime",
    "Error", "InputError", "UsageError", "CoverageError", "NumericalError",
    "load_scene", "states", "propagate", "read_oem", "write_orbits", "visibility", "filter",
    "study", "proper_time", "navigate", "coverage", "render", "SITE_METRICS", "FRAMES", "TIME_SCALES",
]

#: Frame names accepted by states() (pipeline::outputFrameAbout; "ICRF" means ICRF axes about
#: the centre: GCRF about the Earth, MoonInertial about the Moon).
FRAMES = ("ICRF", "GCRF", "MoonInertial", "ITRF", "TEME", "MoonME", "MoonPA", "EarthMoonRotating")
#: Time-scale names accepted wherever a scale is asked for.
TIME_SCALES = ("UTC", "TAI", "TT", "GPST", "TDB")

PathLike = Union[str, "_os.PathLike[str]"]

# Interrupted calls leave their worker thread running; wait for them before the interpreter
# shuts down (their inputs are C++ objects they own).
_atexit.register(_lnss._join_abandoned)


def _now_utc() -> Epoch:
    now = _datetime.datetime.now(_datetime.timezone.utc).replace(microsecond=0)
    return Epoch(now.strftime("%Y-%m-%dT%H:%M:%S"), "UTC")


def load_scene(path: PathLike, *, duration_days: Optional[float] = None, step_s: Optional[float] = None,
               data_dirs: Sequence[PathLike] = ()) -> Scene:
    """Reads, schema-checks and validates a scene file (TOML) and builds its environment.

    Args:
        path: the scene file; relative paths inside it resolve against its folder, then
            ``data_dirs``.
        duration_days: override of the scene's span [days] (the CLI's --duration-days).
        step_s: override of the scene's grid step [s] (the CLI's --step-s).
        data_dirs: extra folders to resolve the scene's relative paths (--data-dir).

    Returns:
        A Scene (immutable; every other call takes it).

    Raises:
        InputError: a bad scene or input file, with ``file``, ``line``, ``field`` and
            ``expected`` (a validation with several problems lists them in ``problems``).
    """
    return _lnss._load_scene(_os.fspath(path), duration_days, step_s, [_os.fspath(d) for d in data_dirs])


def _epochs(scene: Scene, times) -> list:
    if isinstance(times, (Epoch, str)):
        times = [times]
    arr = None
    if isinstance(times, _np.ndarray) and times.dtype.kind in "iuf":
        arr = times.astype(float).ravel()
    elif not isinstance(times, (list, tuple)) or (len(times) and isinstance(times[0], (int, float))):
        arr = _np.asarray(times, dtype=float).ravel()
    if arr is not None:
        start = scene.start
        return [start.add_seconds(float(t)) for t in arr]
    return list(times)


def states(scene: Scene, name: str, times, *, frame: str = "ICRF", center: Optional[str] = None,
           exact: bool = False) -> _np.ndarray:
    """States of a body or satellite at ``times``: an (N, 6) float64 array [m, m, m, m/s, m/s, m/s].

    Args:
        scene: from load_scene.
        name: "Sun", "Moon", "Earth" (any case); a GNSS satellite "G01".."G32" ("E01".."E36"
            with Galileo); or an LNSS satellite of the scene (any case, "LNSS" for the only one).
        times: seconds since ``scene.start`` [s] (numbers or a numpy array), or Epochs, or ISO
            UTC strings.
        frame: one of FRAMES; "ICRF" is ICRF axes about ``center``.
        center: "earth" or "moon"; default: the Moon for an LNSS satellite, else the Earth.
            Earth-centred frames (ITRF, TEME) need the Earth, Moon-centred ones (MoonME,
            MoonPA, EarthMoonRotating) the Moon.
        exact: for an LNSS satellite, integrate to every epoch (pipeline::computeState, what
            ``lnss ephemeris --satellite`` prints; seconds per epoch) instead of interpolating
            its trajectory over the scene's span (what every run uses; CoverageError outside it).

    Bodies come from the scene's ephemeris (pipeline::bodyStateIn), GNSS satellites from the
    scene's constellation (pipeline::computeState), as ``lnss ephemeris`` computes them.
    """
    return _lnss._states(scene, name, _epochs(scene, times), frame, center, exact)


def propagate(scene: Scene, satellite: str = "LNSS", *, step_s: Optional[float] = None) -> Trajectory:
    """Propagates an LNSS satellite over the scene's span (pipeline::propagateOver).

    Args:
        satellite: the LNSS name (any case; "LNSS" for the scene's only one).
        step_s: sampling step [s]; default the scene's [propagation] output_step_s (what
            ``lnss visibility`` and ``lnss orbit`` use).

    Returns:
        A Trajectory (MoonInertial: Moon-centred, ICRF axes) with ``t_s``, ``states`` and
        ``write_oem``.
    """
    return _lnss._propagate(scene, satellite, step_s)


def read_oem(path: PathLike) -> list:
    """Reads a CCSDS OEM (KVN) file: one Trajectory per segment (orbit::readOem). InputError
    with the file and line on any violation."""
    return _lnss._read_oem(_os.fspath(path))


def _write_oem(self: Trajectory, path: PathLike, *, time_system: str = "UTC", object_id: Optional[str] = None) -> None:
    """Writes this trajectory as a CCSDS OEM 2.0 (KVN) file, atomically (orbit::writeOem):
    MOON/ICRF, km and km/s, epochs in ``time_system`` (UTC, TDB, TT, TAI or GPS)."""
    _lnss._write_oem(self, _os.fspath(path), time_system, _now_utc(), object_id)


Trajectory.write_oem = _write_oem


def write_orbits(scene: Scene, path: PathLike, names: Sequence[str] = (), *, step_s: Optional[float] = None,
                 time_system: str = "UTC") -> dict:
    """``lnss orbit``: the scene's LNSS satellites (``names``; default all) propagated over its
    span into one OEM file (pipeline::writeOrbits); returns the JSON summary ``lnss orbit``
    prints."""
    return _lnss._write_orbits(scene, list(names), _os.fspath(path), step_s, time_system, _now_utc())


def visibility(scene: Scene, satellite: str = "LNSS", *, engine: str = "embree", power_offset_db: float = 0.0,
               rows: str = "unblocked") -> Observation:
    """``lnss visibility``: one LNSS orbit's visibility timeline over the scene's span.

    Propagates the orbit, builds the body meshes (once per Scene) and the shared GPS, Moon,
    Sun and attitude tables, and runs pipeline::observe: lines of sight, link budget, tracking
    rule, event-exact access intervals and metrics.

    Args:
        satellite: the LNSS satellite (any case; "LNSS" for the only one).
        engine: line-of-sight engine: "embree" (default), "analytic" or "cgal".
        power_offset_db: added to every GPS transmit power [dB].
        rows: "unblocked" (every unblocked line, as schedule.csv), "trackable" (only those
            the filter can use; smaller) or "none" (no schedule: the metrics, intervals and
            timeline only, as ``lnss visibility --no-schedule``; for fine grids, e.g. a scene
            loaded with ``step_s=1``).

    Returns:
        An Observation: ``summary`` (dict, the JSON of summary.json), ``schedule`` (numpy
        structured array, the columns of schedule.csv), ``intervals``, ``timeline``,
        ``schedule_frame()`` (pandas), ``write(dir)``.
    """
    return _lnss._visibility(scene, satellite, engine, float(power_offset_db), rows)


def _schedule(self: Observation) -> _np.ndarray:
    """The schedule (schedule.csv's rows) as a numpy structured array, one row per grid epoch
    and GNSS satellite whose line is unblocked: t_s [s], epoch (grid index), prn, block,
    system (bytes), visible (bool), cn0_dbhz, range_m, range_rate_mps, off_boresight_deg,
    tx_azimuth_deg, rx_off_boresight_deg, tx_gain_dbi, rx_gain_dbi. Each number is the value
    schedule.csv holds (quantized to its column's resolution)."""
    return self._schedule()


def _intervals(self: Observation) -> _np.ndarray:
    """Access intervals (intervals.csv) as a structured array: prn, block, system,
    start_t_s, stop_t_s, duration_s [s]."""
    return self._intervals()


def _timeline(self: Observation) -> _np.ndarray:
    """Per grid epoch (timeline.csv): t_s [s], visible_count, unblocked_count, empty_cause."""
    return self._timeline()


def _schedule_frame(self: Observation):
    """The schedule as a pandas DataFrame (pandas must be installed): a ``utc`` column as
    schedule.csv writes it, then the columns of ``schedule``; utc, block and system are
    categoricals of text (one string per distinct value, not per row)."""
    import pandas as pd

    s = self.schedule
    df = pd.DataFrame({name: s[name] for name in s.dtype.names})
    for col in ("block", "system"):
        # 8-byte text (S8) read as one integer per row: a fast unique over few distinct values.
        values, codes = _np.unique(s[col].view(_np.uint64), return_inverse=True)
        df[col] = pd.Categorical.from_codes(codes, [v.tobytes().rstrip(b"\0").decode("ascii") for v in values])
    df.insert(0, "utc", pd.Categorical.from_codes(s["epoch"], self.epoch_utc()))
    return df


Observation.schedule = property(_schedule)
Observation.intervals = property(_intervals)
Observation.timeline = property(_timeline)
Observation.schedule_frame = _schedule_frame


def filter(source: Union[Observation, PathLike], clock: str, m: int, *, seed: int = 1, runs: int = 1,
           true_clock: str = "paper", error_model: Optional[str] = None, correlated_handling: str = "consider",
           clock_states: int = 2, step_s: Optional[float] = None, clocks_file: Optional[PathLike] = None,
           duration_s: Optional[float] = None, series_every: int = 1, **measurement) -> FilterResult:
    """``lnss filter``: the timing Kalman filter over a measurement schedule (pipeline::estimate).

    Args:
        source: an Observation (its timeline's plan, pipeline::trackingPlanOf, as a study case
            uses it: lines of sight and Shapiro delays included) or the path of a schedule.csv
            (pipeline::readPlan, exactly as ``lnss filter --schedule``).
        clock: CSAC, MAC, PRS-10, RAFS, DSAC, or a clock of ``clocks_file``.
        m: measurement update every m time updates (T_meas = m T_pred).
        seed, runs: first seed and Monte Carlo runs (run i uses seed + i).
        true_clock: "paper" (constant drift) or "stochastic".
        error_model: paper, gps, ephemeris, relativity-ignored, realistic (default realistic,
            or paper with eph_common=True).
        correlated_handling: "consider" (Schmidt-Kalman) or "white".
        clock_states: 2 (bias, drift) or 3 (+ drift rate).
        step_s: T_pred [s] (default 60).
        duration_s: span [s] of a schedule file (default: summary.json beside it).
        series_every: the time series' step in the summary's note (the series array holds all).
        **measurement: eph_sigma_m, sis_sigma_m, dll_bandwidth_hz, dll_spacing_chips,
            fll_bandwidth_hz, range_rate (bool), eph_common (bool): the CLI's options.

    Returns:
        A FilterResult: ``summary`` (dict, the JSON of ``lnss filter``'s summary.json) and
        ``series`` (structured array of the first run: t_s, bias_error_m, drift_error_mps,
        bias_3sigma_m, drift_3sigma_mps, nees, satellites_used).
    """
    if not isinstance(source, Observation):
        source = _os.fspath(source)
    return _lnss._filter(source, clock, int(m), seed=seed, runs=runs, true_clock=true_clock,
                         error_model=error_model or "", correlated_handling=correlated_handling,
                         clock_states=clock_states, step_s=step_s or 0.0,
                         clocks_file=_os.fspath(clocks_file) if clocks_file else "",
                         duration_s=duration_s or 0.0, series_every=series_every, **measurement)


FilterResult.series = property(lambda self: self._series(),
                               doc="The first run's time series (structured array): t_s, bias_error_m, "
                                   "drift_error_mps, bias_3sigma_m, drift_3sigma_mps, nees, satellites_used.")


def study(scene: Scene, out: Optional[PathLike] = None, *, orbits: Sequence[str] = (), clocks: Sequence[str] = (),
          m: Sequence[int] = (), seeds: int = 1, seed: int = 1, truth: str = "paper", jobs: int = 0,
          error_model: str = "", reconcile: bool = True, navigate: bool = False, plots: bool = False,
          schedules: bool = False, resume: bool = False) -> dict:
    """``lnss study``: every orbit x clock x m x seed of the scene (study::StudyRunner).

    Args:
        out: output folder (results.json, tables.md, cases/, visibility/ ...; plots/ and
            report.html with plots=True). None: a temporary folder, removed afterwards.
        orbits, clocks, m: subsets (default: all orbits, the paper's five clocks, 1 5 30 60).
        seeds, seed, truth, jobs, error_model, reconcile, navigate, schedules, resume: as the
            CLI's options. The renders of ``lnss study`` are not drawn.

    Returns:
        results.json as a dict (cases, aggregates, failures ...).
    """
    return _lnss._study(scene, _os.fspath(out) if out is not None else None, list(orbits), list(clocks), list(m),
                        seeds=seeds, seed=seed, truth=truth, jobs=jobs, error_model=error_model,
                        reconcile=reconcile, navigate=navigate, plots=plots, schedules=schedules, resume=resume)


def proper_time(scene: Scene, satellite: str = "LNSS", *, step_s: Optional[float] = None,
                ltc_l_l: Optional[float] = None) -> ProperTime:
    """``lnss proper-time``: the proper time of an LNSS satellite's clock against TT and LTC
    (pipeline::properTime) on the scene's grid (or ``step_s`` [s]).

    Returns:
        A ProperTime: ``summary`` (dict: ``lnss proper-time``'s summary.json
        ``satellites.<NAME>``), and the series ``t_s``, ``tau_minus_tt_s``,
        ``tau_minus_tt_periodic_s``, ``tau_minus_ltc_s``, ``tau_minus_ltc_periodic_s`` [s]
        (numpy views of the C++ vectors).
    """
    if ltc_l_l is None:
        return _lnss._proper_time(scene, satellite, step_s)
    return _lnss._proper_time(scene, satellite, step_s, ltc_l_l)


def navigate(scene: Scene, satellite: str = "LNSS", *, clock: str = "CSAC", m: int = 1, runs: int = 1, seed: int = 1,
             gravity_degree: int = 8, q_accel_m2ps3: Optional[float] = None, truth: str = "stochastic",
             error_model: str = "gps", settle_s: float = 86400.0) -> dict:
    """``lnss navigate``: orbit determination of an LNSS satellite from Earth-GNSS
    (pipeline::navigate: an EKF of position, velocity and clock on a lower-fidelity force
    model, fed by the signals its visibility timeline tracks).

    Args:
        clock: the true clock and the filter's model (a built-in clock).
        m: update every m-th step; runs, seed: Monte Carlo runs (seeds seed .. seed + runs - 1).
        gravity_degree: the filter's lunar field (degree = order).
        q_accel_m2ps3: the filter's unmodelled-acceleration density [m^2/s^3]; None: measured.
        truth: "stochastic" (default) or "paper" true clock.
        error_model: paper, gps (default), relativity-ignored, realistic.
        settle_s: the convergence left out of the RMS figures [s] (shorter than the span).

    Returns:
        ``lnss navigate``'s summary.json as a dict (rms_position_m, rms_velocity_mps,
        rms_clock_bias_us, mean_nees, runs, lunar_uere_m, ...).
    """
    return _lnss._navigate(scene, satellite, clock, int(m), runs, seed, gravity_degree, q_accel_m2ps3, truth,
                           error_model, float(settle_s))


#: The per-site metric columns of coverage() (and of ``lnss coverage``'s sites.csv), in order.
SITE_METRICS = ("availability_ge1_percent", "availability_ge4_percent", "gdop_mean", "pdop_mean", "pdop_median",
                "pdop_p95", "hdop_mean", "vdop_mean", "tdop_mean", "max_outage_s", "position_error_p95_m")


def coverage(scene: Scene, *, terrain: str = "sphere"):
    """``lnss coverage``: what users on the Moon get from the scene's LNSS satellites
    (pipeline::computeCoverage over the scene's [[users]] and [user_grid], each LNSS
    satellite's UERE from its own timing run as [coverage] says).

    Args:
        terrain: "sphere" (each site on the lunar sphere above its mask) or "dem" (on the
            scene's [shapes] DEM, masked by its horizon; a site outside the DEM's coverage
            raises InputError naming it).

    Returns:
        (summary, sites): ``lnss coverage``'s summary.json as a dict, and a numpy structured
        array with one row per site: ``site`` (the name, ``grid<i>`` for the i-th site if a grid point), ``lat_deg``,
        ``lon_deg`` and the SITE_METRICS columns, unrounded (sites.csv holds them rounded).
    """
    summary, cols = _lnss._coverage(scene, terrain)
    n = len(cols["site"])
    width = max([1] + [len(s) for s in cols["site"]])
    dtype = [("site", f"U{width}"), ("lat_deg", "f8"), ("lon_deg", "f8")] + [(m, "f8") for m in SITE_METRICS]
    out = _np.empty(n, dtype=dtype)
    out["site"] = cols["site"]
    for name, _ in dtype[1:]:
        out[name] = cols[name]
    return summary, out


def render(scene: Scene, utc: str, *, width: int = 1280, height: int = 720, view: str = "snapshot",
           satellite: str = "", samples: int = 4, earth_texture: Optional[str] = None,
           moon_texture: Optional[str] = None) -> _np.ndarray:
    """``lnss render`` as an image: one picture of the scene at ``utc`` (UTC, ISO 8601), drawn
    off-screen (OSMesa) by render::SceneViews, as the CLI draws it.

    Args:
        view: snapshot (default), lnss, orbits, nrho-rotating or gps-shell.
        satellite: the LNSS satellite (default: the first; nrho-rotating: the first NRHO).
        samples: MSAA samples; earth_texture, moon_texture: equirectangular maps or "none"
            (default: Debian's xplanet and openuniverse maps).

    Returns:
        an (height, width, 4) uint8 RGBA array, rows top to bottom (matplotlib's imshow order).
    """
    kw = {}
    if earth_texture is not None:
        kw["earth_texture"] = str(earth_texture)
    if moon_texture is not None:
        kw["moon_texture"] = str(moon_texture)
    return _lnss._render(scene, utc, int(width), int(height), view, satellite, int(samples), **kw)
