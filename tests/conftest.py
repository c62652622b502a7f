"""Shared helpers: CPU-sized configs and quiet Warp."""

import warp as wp
import pytest

wp.config.log_level = wp.LOG_WARNING  # no module-load chatter


@pytest.fixture(scope="session")
def device():
    return "cpu"
