"""A one-line progress display of a running study."""

import sys
import time

import numpy as np


class ProgressBar:
    """One-line progress display for the driver's callback (stderr)."""

    def __init__(self, stream=None, width=30):
        self.stream = stream or sys.stderr
        self.width = width
        self.t0 = time.perf_counter()
        self.fresh = 0

    def __call__(self, driver, entry):
        """Redraw the line after one evaluation."""
        evaluations = driver.evaluations
        done = len(evaluations)
        total = max(driver.budget, done)
        if not entry.get("resumed"):
            self.fresh += 1
        elapsed = time.perf_counter() - self.t0
        rate = elapsed / self.fresh if self.fresh else 0.0
        eta = rate * (total - done)
        filled = int(self.width * done / total)
        F = np.array([np.asarray(e["F"], dtype=float) for e in evaluations]).reshape(done, -1)
        feas = np.array([bool(e["success"]) and bool(np.all(np.nan_to_num(
            np.asarray(e["G"], dtype=float), nan=1.0) <= 0.0)) for e in evaluations], bool)
        best = (f"best J_energy {np.nanmin(F[feas, 0]):.1f} N s, J_time "
                f"{np.nanmin(F[feas, 1]):.2f} s" if np.any(feas) else "no feasible design yet")
        hv = f"HV {driver.hv_history[-1]:.4g}  " if driver.hv_history else ""
        failed = sum(not e["success"] for e in evaluations)
        self.stream.write(f"\r[{'#' * filled}{'.' * (self.width - filled)}] {done}/{total} "
                          f"ETA {int(eta // 60)}m{int(eta % 60):02d}s  {hv}{best}"
                          f"  failed {failed}   ")
        self.stream.flush()

    def close(self):
        """End the progress line."""
        self.stream.write("\n")
        self.stream.flush()
