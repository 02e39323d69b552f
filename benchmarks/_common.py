"""Helpers shared by the benchmark scripts (run from the repository root)."""

import subprocess


def git_commit():
    """The checked-out commit, for a benchmark's JSON record ('unknown' outside git)."""
    try:
        return subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
