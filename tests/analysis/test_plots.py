#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""The pictures say what they show: run.png (plot_run.py), flowcurve.png (plot_flowcurve.py) and
the figures (figures.py), all drawn through plot_style. Each test draws from small synthetic
run, flow-curve or sweep directories and reads back the sidecar (PNG.json) that plot_style.save
writes from the drawn figure: titles carry the parameters, legends the differences between
curves, unsteady points are hollow and jammed ones an 'x', narrow log axes have plain ticks.
Without matplotlib a script prints one line and exits 3."""
import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

ANALYSIS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "analysis")
import figures  # analysis/ on PYTHONPATH (tests/CMakeLists.txt)
from shearjam_analysis import plot_style, sweeps

INPUT = {"system": {"N": 120, "phi": 0.47, "seed": 3},
         "physics": {"mu_s": 1.0, "mu_r": 0.5, "debye_length": 0.02,
                     "repulsion_scaling": "derjaguin"},
         "shear": {"control": "stress", "stress": 7.0}}
FLOW = ["sigma", "eta_r", "eta_r_err", "N1_over_sigma", "N2_over_sigma", "Z",
        "frictional_fraction", "shear_rate", "shear_rate_err", "jammed", "steady",
        "strain_averaged", "wall_seconds"]


def toml(inputs):
    out = []
    for section, values in inputs.items():
        out.append(f"[{section}]")
        out += [f"{k} = {json.dumps(v)}" for k, v in values.items()]
    return "\n".join(out) + "\n"


def run_dir(d, steady, transient=0.2):
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "series.csv"), "w") as f:
        f.write("strain,time,shear_rate,eta_r,Z\n")
        for i in range(1, 41):
            f.write(f"{0.025 * i},{0.1 * i},0.2,{30 + (i % 3)},{3 + 0.1 * (i % 2)}\n")
    summary = {"control": "stress", "jammed": False, "steady": steady,
               "steady_reason": "reason of the verdict", "transient_strain": transient,
               "eta_r": 31.0, "eta_r_err": 0.4, "Z": 3.05, "Z_err": 0.02, "strain": 1.0,
               "strain_averaged": 1.0 - transient, "input": INPUT}
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(summary, f)
    return summary


def flow_dir(d, mu_r, rows):
    """A flow curve's directory: its input and a flowcurve.csv of (sigma, eta_r, steady, jammed)."""
    os.makedirs(d, exist_ok=True)
    inputs = json.loads(json.dumps(INPUT))
    inputs["physics"]["mu_r"] = mu_r
    with open(os.path.join(d, "input.toml"), "w") as f:
        f.write(toml(inputs))
    with open(os.path.join(d, "flowcurve.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, FLOW, restval=0)
        w.writeheader()
        for sigma, eta, steady, jammed in rows:
            w.writerow({"sigma": sigma, "eta_r": eta, "eta_r_err": 0.3, "steady": int(steady),
                        "jammed": int(jammed), "strain_averaged": 0.8})
    return os.path.join(d, "flowcurve.csv")


def sidecar(png):
    with open(png + ".json") as f:
        return json.load(f)


def script(name, *args, python=sys.executable):
    return subprocess.run([python, os.path.join(ANALYSIS, name), *args], capture_output=True,
                          text=True)


def defining(inputs):
    """The title texts of INPUT's defining parameters, as a reader expects to see them."""
    s, p = inputs["system"], inputs["physics"]
    return [f"phi = {s['phi']:g}", f"N = {s['N']}", f"lambda = {p['debye_length']:g} a",
            f"repulsion {p['repulsion_scaling']}"]


class RunPicture(unittest.TestCase):
    def test_title_has_verdict_parameters_and_window(self):
        with tempfile.TemporaryDirectory() as d:
            for steady, verdict in ((True, "steady: "), (False, "NOT STEADY: ")):
                summary = run_dir(d, steady)
                r = script("plot_run.py", d)
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertGreater(os.path.getsize(os.path.join(d, "run.png")), 0)
                eta, z = sidecar(os.path.join(d, "run.png"))["axes"]
                title = eta["title"]
                self.assertTrue(title.startswith(verdict), title)
                for p in defining(INPUT) + ["{mu_s, mu_r} = {1, 0.5}", "sigma/sigma0 = 7",
                                            summary["steady_reason"]]:
                    self.assertIn(p, title)
                self.assertIn(f"window mean {summary['eta_r']:.4g} +- "
                              f"{summary['eta_r_err']:.2g}", eta["legend"])
                self.assertIn("transient (not averaged)", eta["legend"])
                self.assertEqual((eta["ylabel"], z["ylabel"]), ("eta_r", "Z (non-rattlers)"))

    def test_no_transient_no_shading(self):
        with tempfile.TemporaryDirectory() as d:
            run_dir(d, True, transient=0)
            self.assertEqual(script("plot_run.py", d).returncode, 0)
            legend = sidecar(os.path.join(d, "run.png"))["axes"][0]["legend"]
            self.assertNotIn("transient (not averaged)", legend)

    def test_without_matplotlib_one_line_and_status_3(self):
        # Debian's python3 without site packages (-S): a real interpreter without matplotlib.
        with tempfile.TemporaryDirectory() as d:
            run_dir(d, True)
            for name, picture in (("plot_run.py", "run.png"),
                                  ("plot_flowcurve.py", "flowcurve.png")):
                r = subprocess.run(["/usr/bin/python3", "-S", os.path.join(ANALYSIS, name),
                                    os.path.join(d, "flowcurve.csv")],
                                   capture_output=True, text=True)
                self.assertEqual(r.returncode, 3, r.stdout + r.stderr)
                self.assertEqual(len(r.stdout.splitlines()), 1, r.stdout)
                self.assertTrue(r.stdout.startswith(f"no {picture}: "), r.stdout)
                self.assertIn("matplotlib", r.stdout)
                self.assertEqual(r.stderr, "")
                self.assertFalse(os.path.exists(os.path.join(d, picture)))


class FlowCurvePicture(unittest.TestCase):
    def test_one_curve_title_hollow_jammed_plain_ticks(self):
        with tempfile.TemporaryDirectory() as root:
            rows = [(3, 9.4, False, False), (10, 9.8, True, False), (30, 10.2, False, True)]
            path = flow_dir(os.path.join(root, "fc"), 0.5, rows)
            r = script("plot_flowcurve.py", path)
            self.assertEqual(r.returncode, 0, r.stderr)
            drawn = sidecar(os.path.join(root, "fc", "flowcurve.png"))
            for p in defining(INPUT) + ["{mu_s, mu_r} = {1, 0.5}", "strain averaged 0.8",
                                        "1 unsteady: hollow", "1 shear-jammed: x"]:
                self.assertIn(p, drawn["suptitle"])
            eta = drawn["axes"][0]
            self.assertNotIn("fc", eta["legend"])  # no directory name for a single curve
            self.assertIn("eta_r ~ sigma (DST slope)", eta["legend"])
            groups = {(g["marker"], g["filled"]): g["n"] for g in eta["points"]}
            self.assertEqual(groups, {("o", True): 1, ("o", False): 1, ("x", True): 1})
            self.assertGreaterEqual(len(eta["yticklabels"]), 2)
            for t in eta["yticklabels"] + eta["xticklabels"]:
                self.assertNotIn("^", t)  # 9.5, 10, not 10^0 or 9.5x10^0
                float(t.replace("\u2212", "-"))

    def test_overlaid_curves_legend_is_what_differs(self):
        with tempfile.TemporaryDirectory() as root:
            rows = [(1, 5, True, False), (100, 50, True, False)]
            a = flow_dir(os.path.join(root, "a"), 0.5, rows)
            b = flow_dir(os.path.join(root, "b"), 0.0, rows)
            self.assertEqual(script("plot_flowcurve.py", a, b).returncode, 0)
            drawn = sidecar(os.path.join(root, "a", "flowcurve.png"))
            self.assertEqual([x for x in drawn["axes"][0]["legend"] if "DST" not in x],
                             ["mu_r = 0.5", "mu_r = 0"])
            self.assertIn("mu_s = 1", drawn["suptitle"])
            self.assertNotIn("mu_r", drawn["suptitle"])
            for p in defining(INPUT):
                self.assertIn(p, drawn["suptitle"])


class Style(unittest.TestCase):
    def test_differing_and_describe(self):
        one = plot_style.flatten(INPUT)
        other = dict(one, **{"system.seed": "4", "shear.stress": "70"})
        self.assertEqual(plot_style.differing([one, other]), ["system.seed"])
        self.assertEqual(plot_style.legend_label(other, ["system.seed"]), "seed = 4")
        self.assertNotIn("phi", plot_style.describe(one, skip=["system.phi"]))

    def test_narrow_log_axis_plain_ticks(self):
        for lo, hi in ((9.4, 10.2), (3, 40), (0.3, 300)):
            fig, ax = plot_style.plt.subplots()
            ax.plot([lo, hi], [lo, hi])
            ax.set(xscale="log", yscale="log")
            plot_style.finish(ax, legend=False)
            with tempfile.TemporaryDirectory() as d:
                ticks = plot_style.save(fig, os.path.join(d, "t.png"))["axes"][0]["yticklabels"]
            self.assertGreaterEqual(len(ticks), 2, (lo, hi, ticks))
            for t in ticks:
                self.assertTrue(lo * 0.9 <= float(t) <= hi * 1.1, (lo, hi, ticks))


class Figures(unittest.TestCase):
    def test_flow_curve_figure_title_and_legend(self):
        with tempfile.TemporaryDirectory() as d:
            keys = ["physics.mu_r", "shear.stress"]
            with open(os.path.join(d, "sweep.csv"), "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(["point"] + keys + ["status", "steady", "eta_r", "eta_r_err",
                                               "strain_averaged"])
                for mur in ("0", "0.5"):
                    for k, s in enumerate(("1", "10", "100")):
                        point = f"mu_r={mur},stress={s}"
                        jammed = mur == "0" and k == 2  # the largest stress of one pair
                        w.writerow([point, mur, s, "jammed" if jammed else "finished",
                                    int(k != 1 and not jammed), 10 + k, 1, 0.6])
                        os.makedirs(os.path.join(d, point))
                        inputs = json.loads(json.dumps(INPUT))
                        inputs["physics"]["mu_r"] = float(mur)
                        inputs["shear"]["stress"] = float(s)
                        with open(os.path.join(d, point, "summary.json"), "w") as g:
                            json.dump({"input": inputs}, g)
            figures.make("fig2a", [d], d)
            eta = sidecar(os.path.join(d, "fig2a.png"))["axes"][0]
            for p in defining(INPUT) + ["strain averaged 0.6", "2 unsteady: hollow",
                                        "1 shear-jammed: x"]:
                self.assertIn(p, eta["title"])
            self.assertNotIn("mu_r =", eta["title"])  # varied: the legend's
            self.assertEqual([x for x in eta["legend"] if "DST" not in x],
                             ["{1, 0}", "{1, 0.5}"])
            self.assertIn("eta_r ~ sigma (DST slope)", eta["legend"])
            hollow = sum(g["n"] for g in eta["points"] if not g["filled"])
            self.assertEqual(hollow, 2)
            self.assertEqual([(g["label"], g["n"]) for g in eta["points"] if g["marker"] == "x"],
                             [("{1, 0}", 1)])
            sweeps._inputs.clear()


class NetworkScale(unittest.TestCase):
    """plot_network.draw: widths and darkness follow |F|/scale, the network's own largest force
    unless a common scale is given (forces above it are drawn at full width)."""

    def test_widths_follow_the_given_scale(self):
        import numpy as np
        import plot_network
        from shearjam_analysis.plot_style import plt

        class Box:
            box = np.array([10.0, 10.0, 10.0])

        seg = np.zeros((3, 2, 2))
        force = np.array([1.0, 2.0, 4.0])
        for scale, expect in [(None, [0.25, 0.5, 1.0]), (8.0, [0.125, 0.25, 0.5]),
                              (2.0, [0.5, 1.0, 1.0])]:
            fig, ax = plt.subplots()
            used = plot_network.draw(ax, Box(), seg, force, scale)
            self.assertEqual(used, 4.0 if scale is None else scale)
            widths = ax.collections[0].get_linewidths()
            np.testing.assert_allclose(widths, 0.3 + 3.0 * np.array(expect))
            plt.close(fig)


if __name__ == "__main__":
    unittest.main()
