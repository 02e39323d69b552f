"""Benchmark: our vortex lattice against real AVL (optvl), same designs, same density.

For 8 x 20 and 16 x 60 vortices per semispan this prints, measured in one run:

* the time of one full analysis (every output: forces, Trefftz drag, stability and
  control derivatives) with our solver, and with AVL doing the same work
  (geometry rebuild + AIC factorization + solve + derivatives, ``update_surfaces`` +
  ``execute_run`` on a loaded model), and what ``backend='avl'`` costs a user in
  total (file, library load, run);
* the ratio AVL / ours (the baseline is AVL, measured in the same run);
* the largest deviation from AVL per quantity over the paper's four named designs.

Target: <= 10 ms at 8 x 20 and <= 0.3 s at 16 x 60 on 2 cores, at least 5x
faster than AVL at equal density, within the tolerances of docs/modelling.md section 2.

Run: ``python3 benchmarks/bench_vlm.py [--quick]``
"""

import argparse
import os
import tempfile
import time
import warnings

import numpy as np

from uas_codesign_mdao.aero import NAMED_DESIGNS, DesignOutOfBoundsWarning, analyze_design
from uas_codesign_mdao.aero.avl_backend import avl_input_file, import_optvl, quiet_fortran_output
from uas_codesign_mdao.aero.geometry import PlanformOptions

QUANTITIES = ["CL", "CL_alpha", "CDi", "e", "Cm_alpha", "x_np", "Cn_beta", "Cl_beta",
              "CL_de", "Cm_de", "Cl_da", "Cn_da"]


def timings(fn, repeats):
    out = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t)
    return min(out), float(np.median(out))


def avl_loaded(design, opts):
    """An AVL model of the design, loaded once; returns a callable doing one analysis."""
    OVLSolver = import_optvl()
    tmp = tempfile.mkdtemp()
    path = os.path.join(tmp, "design.avl")
    with open(path, "w") as fh:
        fh.write(avl_input_file(**design, options=opts))
    with quiet_fortran_output():
        solver = OVLSolver(geo_file=path)
        solver.set_variable("alpha", 6.0)
        solver.set_variable("beta", 0.0)

    def run():
        with quiet_fortran_output():
            solver.avl.update_surfaces()  # rebuild the lattice: the AIC is refactorized
            solver.execute_run()
            solver.get_stab_derivs()
            solver.get_control_stab_derivs()

    return run


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats")
    args = parser.parse_args()
    warnings.simplefilter("ignore", DesignOutOfBoundsWarning)
    default = NAMED_DESIGNS["default"]
    print(f"{'lattice':>8} | {'ours best (median)':>20} | {'AVL best (median)':>20} | "
          f"{'ratio best (median)':>20} | {'backend=avl call':>16}")
    rows = []
    for nc, ns, reps in ((8, 20, 41), (16, 60, 9)):
        reps = max(3, reps // 4) if args.quick else reps
        kw = dict(num_chordwise=nc, num_spanwise=ns)
        ours = timings(lambda: analyze_design(**default, **kw), reps)
        avl_run = avl_loaded(default, PlanformOptions(**kw))
        avl = timings(avl_run, reps)
        call = timings(lambda: analyze_design(**default, **kw, backend="avl"), 3)
        print(f"{nc:>3} x {ns:<3}| {ours[0]*1e3:9.2f} ms ({ours[1]*1e3:6.2f}) | "
              f"{avl[0]*1e3:9.2f} ms ({avl[1]*1e3:6.2f}) | "
              f"{avl[0]/ours[0]:9.1f}x ({avl[1]/ours[1]:5.1f}x)   | {call[0]*1e3:10.0f} ms")
        rows.append((nc, ns))

    for nc, ns in rows:
        worst = {q: 0.0 for q in QUANTITIES}
        for design in NAMED_DESIGNS.values():
            ours = analyze_design(**design, num_chordwise=nc, num_spanwise=ns)
            avl = analyze_design(**design, num_chordwise=nc, num_spanwise=ns, backend="avl")
            for q in QUANTITIES:
                if q == "e":
                    err = abs(ours[q] - avl[q])
                elif q == "x_np":
                    err = abs(ours[q] - avl[q]) / avl["mac"]
                else:
                    err = abs(ours[q] / avl[q] - 1)
                worst[q] = max(worst[q], err)
        print(f"\nlargest deviation from AVL over the 4 named designs, {nc} x {ns} "
              "(relative; e absolute; x_np in MAC):")
        print("  " + ", ".join(f"{q} {v:.2e}" for q, v in worst.items()))


if __name__ == "__main__":
    main()
