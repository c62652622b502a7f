"""Shared helpers: CPU-sized configs and quiet Warp."""

import pytest

from solver.running.warp_log import set_warp_log_level

set_warp_log_level()  # no module-load chatter unless $OWSC_WARP_LOG=info


@pytest.fixture(scope="session")
def device():
    return "cpu"
