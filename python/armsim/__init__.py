"""armsim from Python: run scenarios, read run and sweep folders, track arrays.

The same library as the ``armsim`` command, in-process:

- ``run(scenario, seed=None, overrides=None, out=None)`` runs a scenario file and returns a
  :class:`Result` (``metrics`` as a dict, ``timeseries`` and ``imu("upper")`` as numpy structured
  arrays whose fields are the run folder's CSV columns);
- ``load_run(dir)`` reads a run folder (``armsim run -o DIR``) into the same :class:`Result`;
- ``track(upper, fore, ...)`` runs the arm tracker on two IMUs' arrays, ``orientation(...)`` one
  IMU's attitude filter, neither touching a file;
- ``sweep_results(dir)`` reads a sweep's results.csv, summary.csv and sweep.json;
- ``to_pandas(table)`` turns any of these tables into a pandas DataFrame (pandas optional).

Units are the CSVs': seconds, rad/s, m/s², µT, metres, degrees (docs/metrics.md). The world frame
of the arm is NED with the shoulder at the origin (docs/frames.md).

``run``, ``track`` and ``orientation`` release the GIL while they work, so a thread pool runs
seeds in parallel. ``metrics`` needs only the standard library; the tables need numpy, imported
when a table is first asked for.

Bad input raises :class:`InputError` (a ``ValueError``; a scenario's :class:`ScenarioError` is
one) with the CLI's one-line message naming the file, line and key; a failed write raises
``OSError``.
"""

import csv
import json
import math
import os

from . import _armsim

__all__ = [
    "InputError",
    "Result",
    "ScenarioError",
    "SweepResults",
    "load_run",
    "orientation",
    "run",
    "sweep_results",
    "to_pandas",
    "track",
]

__version__ = _armsim.__version__
InputError = _armsim.InputError
ScenarioError = _armsim.ScenarioError

#: the arm tracker variants ``track`` knows (a scenario's ``tracker.variant``)
ARM_VARIANTS = tuple(_armsim.arm_variants())
#: the single-IMU filters ``orientation`` knows (``armsim track --imu --filter``)
FILTERS = ("quat", "euler", "euler_paper")

_IMU_COLUMNS = tuple(_armsim.imu_columns())


def _numpy():
    try:
        import numpy
    except ImportError:
        raise ImportError(
            "armsim: tables are numpy arrays and this Python has no numpy "
            "(Debian: apt-get install python3-numpy); metrics work without it"
        ) from None
    return numpy


def _table(t):
    """A C++ table ({"columns", "rows", "data"}) as a writable numpy structured array."""
    np = _numpy()
    dtype = np.dtype([(c, "<f8") for c in t["columns"]])
    return np.frombuffer(t["data"], dtype=dtype, count=t["rows"]).copy()


def _read_numeric_csv(path):
    """A CSV whose columns are all numbers (imu_*.csv, timeseries.csv) as a structured array."""
    np = _numpy()
    with open(path, newline="") as f:
        header = f.readline().rstrip("\r\n").split(",")
        dtype = np.dtype([(c, "<f8") for c in header])
        values = np.loadtxt(f, delimiter=",", dtype=np.float64, ndmin=2)
    if values.size == 0:
        return np.zeros(0, dtype=dtype)
    if values.shape[1] != len(header):
        raise InputError(
            f"{path}: rows have {values.shape[1]} fields, the header {len(header)}"
        )
    return np.ascontiguousarray(values).view(dtype).reshape(-1)


def _yaml_value(v):
    """An override's value as the YAML text --set takes."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if v is None:
        return "null"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return v
    if isinstance(v, (list, tuple, dict)):
        return json.dumps(v)  # JSON is YAML flow syntax
    raise TypeError(f"override value {v!r}: give a str, number, bool, list or dict")


def _overrides(overrides):
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return [f"{k}={_yaml_value(v)}" for k, v in overrides.items()]
    if isinstance(overrides, str):
        raise TypeError('overrides: a dict {"key": value} or a list of "key=value" strings')
    return [str(o) for o in overrides]


class Result:
    """One scenario run: what :func:`run` returns and :func:`load_run` reads back.

    Attributes:
        name: the scenario's name.
        seed: the seed it ran with.
        metrics: metrics.json as a dict (docs/metrics.md), e.g.
            ``metrics["position"]["wrist"]["rmse_3d_cm"]``.
        failures: the missed ``expect:`` bounds, one line each (empty: all met).
        warnings: what the run noticed that may spoil it (a saturated part), one line each.
        directory: the run folder (``out=`` or :func:`load_run`), else None.
    """

    def __init__(self, name, seed, metrics, failures, warnings, tables, directory=None):
        self.name = name
        self.seed = seed
        self.metrics = metrics
        self.failures = list(failures)
        self.warnings = list(warnings)
        self.directory = directory
        self._tables = tables  # name -> array, or a callable that makes it

    @property
    def passed(self):
        """True when every ``expect:`` bound was met."""
        return not self.failures

    def _get(self, name):
        t = self._tables[name]
        if callable(t):
            t = self._tables[name] = t()
        return t

    @property
    def timeseries(self):
        """timeseries.csv as a numpy structured array: truth, estimate, errors, joint angles."""
        return self._get("timeseries")

    def imu(self, which):
        """The measured samples of the ``"upper"`` or ``"fore"`` IMU (imu_*.csv's columns)."""
        if which not in ("upper", "fore"):
            raise ValueError(f'imu({which!r}): "upper" or "fore"')
        return self._get(which)

    def to_pandas(self, table="timeseries"):
        """``table`` ("timeseries", "upper" or "fore") as a pandas DataFrame."""
        return to_pandas(self.timeseries if table == "timeseries" else self.imu(table))

    def __repr__(self):
        wrist = self.metrics.get("position", {}).get("wrist", {}).get("rmse_3d_cm")
        tail = f", wrist {wrist:.3f} cm RMSE" if isinstance(wrist, (int, float)) else ""
        state = "passed" if self.passed else f"{len(self.failures)} expectation(s) missed"
        return f"<armsim.Result {self.name} seed {self.seed}: {state}{tail}>"


def run(scenario, seed=None, overrides=None, out=None):
    """Runs a scenario file, as ``armsim run`` does, and returns its :class:`Result`.

    Args:
        scenario: path of the scenario YAML (docs/scenarios.md).
        seed: replaces the scenario's ``seed`` (an int ≥ 0).
        overrides: ``--set`` overrides, as a dict ``{"tracker.variant": "paper"}`` (values
            turned into YAML) or a list of ``"key=value"`` strings.
        out: a folder to write the run folder into as well (metrics.json, the CSVs), as
            ``armsim run -o``; None writes nothing.

    A run that misses its ``expect:`` bounds still returns: see ``Result.failures``.
    """
    r = _armsim.run(
        os.fspath(scenario),
        seed,
        _overrides(overrides),
        None if out is None else os.fspath(out),
    )
    tables = {
        "timeseries": lambda t=r["timeseries"]: _table(t),
        "upper": lambda t=r["upper"]: _table(t),
        "fore": lambda t=r["fore"]: _table(t),
    }
    return Result(
        r["name"],
        r["seed"],
        json.loads(r["metrics_json"]),
        r["failures"],
        r["warnings"],
        tables,
        None if out is None else os.fspath(out),
    )


def load_run(directory):
    """Reads a run folder (``armsim run -o DIR``, or ``run(..., out=DIR)``) as a :class:`Result`.

    The CSVs are read when first asked for. Raises :class:`InputError` when the folder holds no
    metrics.json (not a run folder, or a run that did not finish).
    """
    directory = os.fspath(directory)
    path = os.path.join(directory, "metrics.json")
    try:
        with open(path) as f:
            metrics = json.load(f)
    except FileNotFoundError:
        raise InputError(f"{path}: not found (not a run folder, or the run did not finish)") from None
    except json.JSONDecodeError as e:
        raise InputError(f"{path}:{e.lineno}: not JSON: {e.msg}") from None
    expect = metrics.get("expect", {})

    def reader(name):
        return lambda: _read_numeric_csv(os.path.join(directory, name))

    tables = {
        "timeseries": reader("timeseries.csv"),
        "upper": reader("imu_upper.csv"),
        "fore": reader("imu_fore.csv"),
    }
    return Result(
        metrics.get("scenario", os.path.basename(directory.rstrip("/"))),
        metrics.get("seed"),
        metrics,
        expect.get("failures", []),
        metrics.get("warnings", []),
        tables,
        directory,
    )


def _imu_arrays(imu, name, need_mag):
    """(t, gyr, acc, mag) of one IMU given as a table with imu_*.csv's columns (structured array,
    DataFrame, dict) or as a dict {"t_s", "gyr", "acc", "mag"} of N and N×3 arrays."""
    np = _numpy()

    def field(key):
        try:
            return np.asarray(imu[key], dtype=np.float64)
        except (KeyError, ValueError, IndexError):
            return None

    def has(key):
        names = getattr(getattr(imu, "dtype", None), "names", None)
        if names is not None:
            return key in names
        try:
            return key in imu
        except TypeError:
            return False

    if has("gyr"):  # the dict of N×3 arrays
        t = field("t_s") if has("t_s") else field("t")
        arrays = [field(k) if has(k) else None for k in ("gyr", "acc", "mag")]
    else:
        missing = [c for c in _IMU_COLUMNS if not has(c) and (need_mag or "mag" not in c)]
        if missing:
            raise InputError(
                f"{name}: no column {missing[0]} (give imu_*.csv's columns, or a dict with "
                '"t_s", "gyr", "acc", "mag")'
            )
        t = field("t_s")
        arrays = [
            np.column_stack([field(c) for c in _IMU_COLUMNS[1 + 3 * k : 4 + 3 * k]])
            if all(has(c) for c in _IMU_COLUMNS[1 + 3 * k : 4 + 3 * k])
            else None
            for k in range(3)
        ]
    if t is None:
        raise InputError(f'{name}: no times (give "t_s")')
    gyr, acc, mag = arrays
    for what, a in (("gyr", gyr), ("acc", acc)):
        if a is None:
            raise InputError(f"{name}: no {what}")
    if need_mag and mag is None:
        raise InputError(f"{name}: no mag (the arm tracker needs the magnetometer)")
    return t, gyr, acc, mag


def track(upper, fore, variant="armsim", upper_length_m=0.30, fore_length_m=0.30,
          gyro_samples="interval_mean"):
    """Runs the arm tracker on two IMUs' samples, as ``armsim track --upper --fore`` does.

    Args:
        upper, fore: each IMU's samples, in the sensor frame: a table with imu_*.csv's columns
            (``Result.imu("upper")``, a DataFrame, a dict of columns) or a dict with ``"t_s"``
            (N), ``"gyr"`` (N×3, rad/s), ``"acc"`` (N×3, m/s²) and ``"mag"`` (N×3, µT).
        variant: the tracker (``ARM_VARIANTS``; a scenario's ``tracker.variant``).
        upper_length_m, fore_length_m: shoulder→elbow and elbow→wrist, metres.
        gyro_samples: what a gyro sample is, for the quat filter of the ``armsim`` variant:
            ``"interval_mean"`` (a real part's output, ``armsim track``'s default) or
            ``"instantaneous"`` (the harness's own simulated signals, as a scenario runs them).

    Returns a structured array with arm.csv's columns (docs/track.md) at full precision: elbow
    and wrist positions (NED, m, from the shoulder), elbow angles (deg), segment orientations
    (segment → NED, w ≥ 0).
    """
    u = _imu_arrays(upper, "upper", need_mag=True)
    f = _imu_arrays(fore, "fore", need_mag=True)
    return _table(
        _armsim.track_arm(*u, *f, variant, upper_length_m, fore_length_m, gyro_samples)
    )


def orientation(
    imu, filter="quat", frame="enu", gyro_samples="interval_mean", offline=False,
    offline_heading="forward",
):
    """One IMU's attitude filter over its samples, as ``armsim track --imu`` does.

    Args:
        imu: the samples, as for :func:`track`; without magnetometer columns (or ``"mag"``) the
            ``quat`` filter runs 6-D (heading from the gyro alone).
        filter: ``"quat"`` (the QuatFilter), ``"euler"`` or ``"euler_paper"`` (``FILTERS``).
        frame: ``"enu"`` or ``"ned"``, the world frame of the output.
        gyro_samples: for ``quat``, as for :func:`track`.
        offline: for ``quat``, smooth the whole recording (``armsim track --offline``): every
            estimate uses the later samples too.
        offline_heading: with ``offline``, ``"forward"`` (the smoothed inclination, the forward
            pass's heading) or ``"smoothed"`` (the heading smoothed too), as ``--offline-heading``.

    Returns a structured array ``t_s, qw, qx, qy, qz``: sensor → world, w ≥ 0, NaN before the
    filter has initialised.
    """
    if frame not in ("enu", "ned"):
        raise ValueError(f'frame {frame!r}: "enu" or "ned"')
    t, gyr, acc, mag = _imu_arrays(imu, "imu", need_mag=False)
    return _table(
        _armsim.filter(
            t, gyr, acc, mag, filter, frame == "enu", gyro_samples, offline, offline_heading
        )
    )


def _read_mixed_csv(path):
    """A CSV with text and number columns as a structured array: a column of integers is int64
    (uint64 past its range), of numbers float64 (empty cells NaN), anything else str."""
    np = _numpy()
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise InputError(f"{path}: empty (no header)")
    header, body = rows[0], rows[1:]
    for i, r in enumerate(body):
        if len(r) != len(header):
            raise InputError(f"{path}:{i + 2}: {len(r)} fields, the header has {len(header)}")
    columns, fields = [], []
    for j, name in enumerate(header):
        cells = [r[j] for r in body]
        col = None
        try:
            ints = [int(c) for c in cells]
            kind = "<i8" if all(-(2**63) <= v < 2**63 for v in ints) else "<u8"
            col = np.array(ints, dtype=kind)
        except ValueError:
            try:
                col = np.array([float(c) if c != "" else math.nan for c in cells], dtype="<f8")
            except ValueError:
                col = np.array(cells, dtype=str)
        columns.append(col)
        fields.append((name, col.dtype))
    out = np.zeros(len(body), dtype=np.dtype(fields))
    for (name, _), col in zip(fields, columns):
        out[name] = col
    return out


class SweepResults:
    """A sweep's output folder (docs/sweeps.md).

    Attributes:
        plan: sweep.json as a dict (axes, runs, fingerprint).
        results: results.csv, one row per run and variant (structured array).
        summary: summary.csv, one row per grid point and variant: mean, std, median, p95.
        directory: the folder.
    """

    def __init__(self, directory, plan, results, summary):
        self.directory = directory
        self.plan = plan
        self.results = results
        self.summary = summary

    def to_pandas(self, table="results"):
        """``"results"`` or ``"summary"`` as a pandas DataFrame."""
        return to_pandas(self.results if table == "results" else self.summary)

    def __repr__(self):
        return f"<armsim.SweepResults {self.directory}: {len(self.results)} result rows>"


def sweep_results(directory):
    """Reads a sweep's folder (``armsim sweep -o DIR``): results.csv, summary.csv, sweep.json.

    Raises :class:`InputError` when results.csv is missing (a sweep that has not finished any
    run writes none; ``armsim sweep --resume`` completes it).
    """
    directory = os.fspath(directory)
    paths = {n: os.path.join(directory, n) for n in ("sweep.json", "results.csv", "summary.csv")}
    for n in ("results.csv", "sweep.json"):
        if not os.path.exists(paths[n]):
            raise InputError(f"{paths[n]}: not found (not a sweep folder, or no run finished)")
    with open(paths["sweep.json"]) as f:
        plan = json.load(f)
    results = _read_mixed_csv(paths["results.csv"])
    summary = _read_mixed_csv(paths["summary.csv"]) if os.path.exists(paths["summary.csv"]) else None
    return SweepResults(directory, plan, results, summary)


def to_pandas(table):
    """A structured array (any table above) as a pandas DataFrame; needs pandas."""
    try:
        import pandas
    except ImportError:
        raise ImportError(
            "armsim.to_pandas needs pandas (Debian: apt-get install python3-pandas); "
            "the tables themselves are numpy structured arrays"
        ) from None
    return pandas.DataFrame.from_records(table)
