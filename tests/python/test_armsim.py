"""Tests of the Python module armsim (python/armsim, docs/python.md), run by CTest python.module.

Environment: PYTHONPATH holds the build's python/ folder, ARMSIM_BIN the armsim binary (the CLI
the module is compared with), ARMSIM_SOURCE the source tree (scenarios/).
"""

import csv
import json
import os
import subprocess
import tempfile
import threading
import unittest
from concurrent.futures import ThreadPoolExecutor

try:
    import numpy as np
except ImportError:
    print("skipped: this python3 has no numpy (Debian: apt-get install python3-numpy)")
    raise SystemExit(77)

import armsim

SOURCE = os.environ["ARMSIM_SOURCE"]
ARMSIM = os.environ["ARMSIM_BIN"]
SQUARE = os.path.join(SOURCE, "scenarios", "paper_square.yaml")
SQUARE_PARTS = os.path.join(SOURCE, "scenarios", "paper_square_parts.yaml")


def cli(*args):
    subprocess.run([ARMSIM, *args], check=True, stdout=subprocess.DEVNULL)


def without_timing(metrics):
    m = dict(metrics)
    m.pop("timing", None)
    return m


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(c) for c in r] for r in rows[1:]])


class Scratch(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="armsim_py_")
        self.tmp = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()


class RunTest(Scratch):
    @classmethod
    def setUpClass(cls):
        cls.square = armsim.run(SQUARE)

    def test_metrics_equal_the_cli(self):
        cli("run", SQUARE, "-o", os.path.join(self.tmp, "cli"))
        with open(os.path.join(self.tmp, "cli", "metrics.json")) as f:
            m = json.load(f)
        py = self.square.metrics
        self.assertEqual(py["position"]["wrist"]["rmse_3d_cm"], m["position"]["wrist"]["rmse_3d_cm"])
        for block in ("position", "orientation", "angles", "imu", "samples"):
            self.assertEqual(py[block], m[block], block)
        self.assertEqual(self.square.name, "paper_square")
        self.assertEqual(self.square.seed, 1)
        self.assertTrue(self.square.passed)

    def test_timeseries_equals_the_run_folders_csv(self):
        out = os.path.join(self.tmp, "run")
        r = armsim.run(SQUARE, out=out)
        header, values = read_csv(os.path.join(out, "timeseries.csv"))
        ts = r.timeseries
        self.assertEqual(list(ts.dtype.names), header)
        self.assertEqual(len(ts), values.shape[0])
        for j, name in enumerate(header):  # shortest round-trip text: exact
            np.testing.assert_array_equal(ts[name], values[:, j], err_msg=name)
        self.assertEqual(r.directory, out)

    def test_imu_tables(self):
        for which in ("upper", "fore"):
            imu = self.square.imu(which)
            self.assertEqual(list(imu.dtype.names)[:4], ["t_s", "gyr_x_radps", "gyr_y_radps", "gyr_z_radps"])
            self.assertEqual(len(imu), self.square.metrics["imu"][which]["samples"])
            self.assertTrue(np.all(np.diff(imu["t_s"]) > 0))
        with self.assertRaises(ValueError):
            self.square.imu("hand")

    def test_seed_and_overrides(self):
        a = armsim.run(SQUARE_PARTS, seed=3)
        b = armsim.run(SQUARE_PARTS, seed=4)
        self.assertEqual(a.seed, 3)
        self.assertNotEqual(a.metrics["position"]["wrist"], b.metrics["position"]["wrist"])
        again = armsim.run(SQUARE_PARTS, seed=3)
        self.assertEqual(without_timing(a.metrics), without_timing(again.metrics))
        d = armsim.run(SQUARE, overrides={"tracker.variant": "paper", "motion.laps": 1})
        s = armsim.run(SQUARE, overrides=["tracker.variant=paper", "motion.laps=1"])
        self.assertEqual(d.metrics["position"], s.metrics["position"])
        self.assertEqual(d.metrics["tracker"]["variant"], "paper")
        self.assertLess(len(d.timeseries), len(self.square.timeseries))
        self.assertFalse(d.passed)  # the paper's tracker misses paper_square's tight bounds
        self.assertTrue(all("max" in f for f in d.failures))

    def test_bad_scenarios_raise_one_line(self):
        with self.assertRaises(armsim.ScenarioError) as e:
            armsim.run(os.path.join(self.tmp, "none.yaml"))
        self.assertIn("none.yaml", str(e.exception))
        with self.assertRaises(ValueError) as e:  # ScenarioError is a ValueError
            armsim.run(SQUARE, overrides={"tracker.varient": "paper"})
        self.assertIn("varient", str(e.exception))
        self.assertNotIn("\n", str(e.exception))
        with self.assertRaises(TypeError):
            armsim.run(SQUARE, overrides="tracker.variant=paper")


class LoadRunTest(Scratch):
    def test_a_run_folder_reads_back_as_the_run(self):
        out = os.path.join(self.tmp, "run")
        r = armsim.run(SQUARE_PARTS, out=out)
        back = armsim.load_run(out)
        self.assertEqual(back.metrics, r.metrics)
        self.assertEqual(back.name, r.name)
        self.assertEqual(back.seed, r.seed)
        self.assertEqual(back.failures, r.failures)
        for a, b in ((r.timeseries, back.timeseries), (r.imu("fore"), back.imu("fore"))):
            self.assertEqual(a.dtype, b.dtype)
            for name in a.dtype.names:
                np.testing.assert_array_equal(a[name], b[name], err_msg=name)

    def test_not_a_run_folder(self):
        with self.assertRaises(armsim.InputError) as e:
            armsim.load_run(self.tmp)
        self.assertIn("metrics.json", str(e.exception))


class TrackTest(Scratch):
    @classmethod
    def setUpClass(cls):
        cls._dir = tempfile.TemporaryDirectory(prefix="armsim_py_track_")
        cls.run_dir = os.path.join(cls._dir.name, "run")
        cls.parts = armsim.run(SQUARE_PARTS, out=cls.run_dir)

    @classmethod
    def tearDownClass(cls):
        cls._dir.cleanup()

    def test_arm_equals_armsim_track(self):
        out = os.path.join(self.tmp, "track")
        cli(
            "track",
            "--upper", os.path.join(self.run_dir, "imu_upper.csv"),
            "--fore", os.path.join(self.run_dir, "imu_fore.csv"),
            "-o", out,
        )
        header, values = read_csv(os.path.join(out, "arm.csv"))
        arm = armsim.track(self.parts.imu("upper"), self.parts.imu("fore"))
        self.assertEqual(list(arm.dtype.names), header)
        self.assertEqual(len(arm), values.shape[0])
        for j, name in enumerate(header):  # arm.csv rounds: 6 decimals (m), 4 (deg), 9 (quat)
            tol = 0.6e-6 if name.endswith("_m") else 0.6e-4 if name.endswith("_deg") else 0.6e-9
            np.testing.assert_allclose(arm[name], values[:, j], rtol=0, atol=tol, err_msg=name)

    def test_dict_of_arrays_and_variants(self):
        def as_dict(imu):
            def cols(sensor, unit):
                return np.column_stack([imu[f"{sensor}_{k}_{unit}"] for k in "xyz"])

            return {"t_s": imu["t_s"], "gyr": cols("gyr", "radps"), "acc": cols("acc", "mps2"),
                    "mag": cols("mag", "uT")}

        up, fo = self.parts.imu("upper"), self.parts.imu("fore")
        a = armsim.track(up, fo, variant="paper")
        b = armsim.track(as_dict(up), as_dict(fo), variant="paper")
        for name in a.dtype.names:
            np.testing.assert_array_equal(a[name], b[name])
        c = armsim.track(up, fo, variant="paper", fore_length_m=0.25)
        self.assertFalse(np.array_equal(a["wrist_x_m"], c["wrist_x_m"]))
        self.assertEqual(set(armsim.ARM_VARIANTS), {"paper", "tilt_compensated", "armsim"})

    def test_bad_arrays_name_what_is_wrong(self):
        up, fo = self.parts.imu("upper"), self.parts.imu("fore")
        with self.assertRaises(armsim.InputError) as e:
            armsim.track(up, fo, variant="kalman")
        self.assertIn("kalman", str(e.exception))
        with self.assertRaises(ValueError) as e:
            armsim.track({"t_s": up["t_s"], "gyr": np.zeros((3, 3)), "acc": np.zeros((3, 3)),
                          "mag": np.zeros((3, 3))}, fo)
        self.assertIn("upper.gyr", str(e.exception))
        back = up.copy()
        back["t_s"][5] = back["t_s"][4]
        with self.assertRaises(ValueError) as e:
            armsim.track(back, fo)
        self.assertIn("upper.t_s[5]", str(e.exception))
        in_g = up.copy()
        for k in "xyz":
            in_g[f"acc_{k}_mps2"] /= 9.80665
        with self.assertRaises(ValueError) as e:  # the CLI's units check
            armsim.track(in_g, fo)
        self.assertTrue(str(e.exception).startswith("upper: "), str(e.exception))
        self.assertIn(" g", str(e.exception))
        no_mag = {k: up[k] for k in up.dtype.names if not k.startswith("mag")}
        with self.assertRaises(armsim.InputError):
            armsim.track(no_mag, fo)

    def test_orientation_equals_armsim_track_imu(self):
        imu_csv = os.path.join(self.run_dir, "imu_upper.csv")
        for frame in ("enu", "ned"):
            for flt in armsim.FILTERS:
                out = os.path.join(self.tmp, f"q_{flt}_{frame}.csv")
                cli("track", "--imu", imu_csv, "--filter", flt, "--frame", frame, "-o", out, "-q")
                header, values = read_csv(out)
                q = armsim.orientation(self.parts.imu("upper"), filter=flt, frame=frame)
                self.assertEqual(list(q.dtype.names), header[:5])
                ok = ~np.isnan(values[:, 1])
                np.testing.assert_array_equal(np.isnan(q["qw"]), ~ok)
                for j, name in enumerate(header[:5]):
                    np.testing.assert_allclose(q[name][ok], values[ok, j], rtol=0, atol=2e-9,
                                               err_msg=f"{flt} {frame} {name}")

    def test_orientation_offline_equals_armsim_track_offline(self):
        imu_csv = os.path.join(self.run_dir, "imu_upper.csv")
        online = armsim.orientation(self.parts.imu("upper"))
        for heading in ("forward", "smoothed"):
            out = os.path.join(self.tmp, f"q_offline_{heading}.csv")
            cli("track", "--imu", imu_csv, "--offline", "--offline-heading", heading, "-o", out,
                "-q")
            header, values = read_csv(out)
            q = armsim.orientation(self.parts.imu("upper"), offline=True, offline_heading=heading)
            for j, name in enumerate(header[:5]):
                np.testing.assert_allclose(q[name], values[:, j], rtol=0, atol=2e-9,
                                           err_msg=f"offline {heading} {name}")
            self.assertFalse(np.array_equal(q["qw"], online["qw"]))
        with self.assertRaises(ValueError) as e:
            armsim.orientation(self.parts.imu("upper"), filter="euler", offline=True)
        self.assertIn("offline", str(e.exception))
        with self.assertRaises(ValueError):
            armsim.orientation(self.parts.imu("upper"), offline=True, offline_heading="up")

    def test_orientation_without_magnetometer(self):
        up = self.parts.imu("upper")
        six = {k: up[k] for k in up.dtype.names if not k.startswith("mag")}
        q = armsim.orientation(six)
        self.assertEqual(len(q), len(up))
        self.assertFalse(np.isnan(q["qw"][-1]))
        with self.assertRaises(ValueError) as e:
            armsim.orientation(six, filter="euler")
        self.assertIn("mag", str(e.exception))
        with self.assertRaises(ValueError):
            armsim.orientation(up, frame="xyz")


class ThreadsTest(unittest.TestCase):
    def test_runs_release_the_gil(self):
        # While a run is in flight on another thread, this thread keeps running Python: with
        # the GIL held for the whole run it would get none (at most a switch or two).
        done = threading.Event()
        worker = threading.Thread(target=lambda: (armsim.run(SQUARE_PARTS), done.set()))
        counted = 0
        worker.start()
        while not done.is_set():
            counted += 1
        worker.join()
        self.assertGreater(counted, 1000, "the main thread ran no Python while the run was in flight")

    def test_a_thread_pool_gives_the_sequential_results(self):
        seeds = [1, 2, 3, 4]
        with ThreadPoolExecutor(max_workers=4) as pool:
            parallel = list(pool.map(lambda s: armsim.run(SQUARE_PARTS, seed=s), seeds))
        for s, p in zip(seeds, parallel):
            alone = armsim.run(SQUARE_PARTS, seed=s)
            self.assertEqual(without_timing(p.metrics), without_timing(alone.metrics))


class SweepResultsTest(Scratch):
    def test_a_sweep_folder(self):
        out = os.path.join(self.tmp, "sweep")
        cli("sweep", os.path.join(SOURCE, "scenarios", "sweeps", "smoke.yaml"), "-o", out, "-j", "2")
        s = armsim.sweep_results(out)
        self.assertEqual(len(s.results), 16)  # 2 × 2 points × 2 repeats × 2 variants
        self.assertEqual(s.results.dtype["seed"], np.dtype("<i8"))
        self.assertEqual(s.results.dtype["variant"].kind, "U")
        self.assertEqual(set(s.results["variant"]), {"tilt_compensated", "armsim"})
        self.assertTrue(np.all(s.results["position.wrist.rmse_3d_cm"] > 0))
        self.assertEqual(len(s.summary), 8)
        self.assertIn("axes", s.plan)
        with self.assertRaises(armsim.InputError):
            armsim.sweep_results(self.tmp)


class PandasTest(unittest.TestCase):
    def test_to_pandas_or_a_clear_import_error(self):
        r = armsim.run(SQUARE, overrides={"motion.laps": 1})
        try:
            import pandas  # noqa: F401
        except ImportError:
            with self.assertRaises(ImportError) as e:
                r.to_pandas()
            self.assertIn("pandas", str(e.exception))
            return
        df = r.to_pandas()
        self.assertEqual(list(df.columns), list(r.timeseries.dtype.names))
        self.assertEqual(len(df), len(r.timeseries))


if __name__ == "__main__":
    unittest.main()
