"""What a run will take before it takes it: work, memory, disk; refused in one line above the limits.

Every command that runs an ensemble or writes a large file asks here first,
before it allocates a track or creates a file, so a mistyped
``--realisations 1000000000`` or ``--dt 1e-12`` is one line, not a
MemoryError (or the kernel's OOM killer) minutes later. The estimates are
deliberately simple upper bounds of the three costs that grow with the input:

* work: realisations x integration steps (warm-up included);
* memory: the interpreter and libraries, the per-realisation statistics, one
  block's spectral track (synthesised whole on its coarse grid), the Welch
  accumulators;
* disk: the run file's planned size against the free space where it goes.

``allow_large`` (``--allow-large``, ``simulation.allow_large``) lifts the
limits; the estimate is still printed by the commands that report it.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from simulator.errors import InputError

#: Realisation-steps above which a run is refused: 2 to 25 hours at the 11-150 M
#: realisation-steps/s the engine measured on two cores (rk4 end to end .. exact engine alone).
WORK_LIMIT_STEPS = 1e12
#: What the interpreter, numpy, scipy, numba and h5py hold before a run allocates anything.
BASE_MEMORY_BYTES = 250e6
#: Bytes per realisation and channel for the statistics kept over the ensemble (mean squares,
#: band integrals, maxima, Welch band integrals, with room for the copies made when merging).
STATISTICS_BYTES = 64
#: Bytes per coarse track sample of one lane: the profile (8) and its complex spectrum (16).
TRACK_SAMPLE_BYTES = 24
#: Used where /proc/meminfo cannot be read.
FALLBACK_MEMORY_BYTES = 4e9


def available_memory_bytes() -> float:
    """MemAvailable of /proc/meminfo (Linux), else the physical memory, else 4 GB."""
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                return float(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return FALLBACK_MEMORY_BYTES


def _gb(x: float) -> str:
    return f"{x / 1e9:.3g} GB"


def check_work(realisations: int, steps: int, *, allow_large: bool = False) -> float:
    """Refuse more than :data:`WORK_LIMIT_STEPS` realisation-steps; returns the count."""
    work = float(realisations) * float(steps)
    if work > WORK_LIMIT_STEPS and not allow_large:
        raise InputError(f"the run is {realisations} realisations x {steps:.4g} steps = {work:.3g} "
                         f"realisation-steps, above the limit {WORK_LIMIT_STEPS:.0e} (hours to a day on two "
                         "cores); reduce --realisations, --duration or raise --dt, or pass "
                         "--allow-large")
    return work


def run_memory_bytes(realisations: int, channels: int, block_lanes: int, track_samples: int,
                     welch_bins: int = 0) -> float:
    """Upper estimate of a run's peak memory in bytes (see the module docstring)."""
    return (BASE_MEMORY_BYTES + float(realisations) * channels * STATISTICS_BYTES
            + float(block_lanes) * track_samples * TRACK_SAMPLE_BYTES
            + 4.0 * channels * welch_bins * 8)


def check_memory(estimate: float, what: str, *, allow_large: bool = False,
                 available: float | None = None) -> None:
    """Refuse an estimate above the memory available now."""
    available = available_memory_bytes() if available is None else available
    if estimate > available and not allow_large:
        raise InputError(f"{what} needs about {_gb(estimate)} of memory, more than the {_gb(available)} "
                         "available; reduce the run or pass --allow-large")


def free_bytes(path) -> float:
    """Free bytes on the filesystem of the file ``path`` (its directory); infinite when it cannot be
    read (the output policy reports a missing directory in its own words)."""
    try:
        return float(shutil.disk_usage(Path(path).parent).free)
    except OSError:
        return float("inf")


def check_disk(size: float, path, what: str = "the run file", *, allow_large: bool = False) -> None:
    """Refuse a file of ``size`` bytes where the filesystem of ``path`` has less free space."""
    parent = Path(path).parent
    free = free_bytes(path)
    if size > free and not allow_large:
        raise InputError(f"{what} {str(path)!r} will be about {_gb(size)}, more than the {_gb(free)} free "
                         f"in {str(parent)!r}; store less (--store statistics, --float32, fewer realisations) "
                         "or pass --allow-large")
