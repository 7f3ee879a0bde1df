# SPDX-License-Identifier: BSD-3-Clause
"""shearjam's analysis library (Debian's python3 with numpy; h5py for runs, matplotlib for
plots). The scripts beside this package (analysis/*.py) are its command lines; a notebook or a
script of your own imports it with analysis/ on the path:

    PYTHONPATH=analysis /usr/bin/python3        (or share/shearjam/analysis when installed)
    >>> from shearjam_analysis import runs, sweeps, phij, statistics, tables
    >>> run = runs.load("runs/quickstart")              # a run directory as numpy arrays
    >>> table = sweeps.read("runs/phi_scan")              # a sweep's points
    >>> phij.fit_groups(table)                            # phi_J per group
    >>> statistics.blocked_error(run.series["eta_r"])     # the error of a correlated mean

Modules: tables (the CSV and JSON files, read one way), statistics (blocked errors), runs (a run
directory), sweeps (a sweep's points), phij (the phi_J fits), plot_style (the plots' shared
conventions; imports matplotlib).
"""
