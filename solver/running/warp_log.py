"""How much Warp logs: its warnings only (no line a kernel module load), unless $OWSC_WARP_LOG asks for more.

``OWSC_WARP_LOG=info`` logs each module load with its time and whether it was compiled or taken from Warp's
kernel cache (benchmarks/gpu_sweep_pieces.sh sums those lines), and Warp's start-up banner; unset, empty or
``warning``: warnings only. Every command and script sets Warp's log through ``set_warp_log_level``.
"""

from __future__ import annotations

import functools
import os
import sys

WARP_LOG_ENV = "OWSC_WARP_LOG"
LEVELS = ("", "warning", "info")  # the values WARP_LOG_ENV may take


def set_warp_log_level() -> None:
    """Warp's log at warnings only, or at info where $OWSC_WARP_LOG is ``info`` (any case); another value is
    named once on stderr and taken as ``warning``."""
    import warp as wp

    value = os.environ.get(WARP_LOG_ENV, "").strip().lower()
    if value not in LEVELS:
        _warn_once(f"warning: {WARP_LOG_ENV}={value!r} is neither 'info' nor 'warning': Warp logs warnings only")
    wp.config.log_level = wp.LOG_INFO if value == "info" else wp.LOG_WARNING


@functools.cache
def _warn_once(message: str) -> None:  # a command may set Warp's log more than once
    print(message, file=sys.stderr)
