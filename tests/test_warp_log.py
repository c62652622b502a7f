"""solver/running/warp_log.py: $OWSC_WARP_LOG sets how much Warp logs, and a value it does not know is named."""

import pytest


@pytest.mark.parametrize("value, level, warned", [("", "LOG_WARNING", False), ("warning", "LOG_WARNING", False),
                                                  ("info", "LOG_INFO", False), (" INFO ", "LOG_INFO", False),
                                                  ("loud", "LOG_WARNING", True)])
def test_warp_logs_module_loads_only_when_asked(monkeypatch, capsys, value, level, warned):
    import warp as wp

    from solver.running import warp_log

    monkeypatch.setattr(wp.config, "log_level", wp.LOG_DEBUG)  # set by the call below whatever it was; restored after
    monkeypatch.setenv(warp_log.WARP_LOG_ENV, value)
    warp_log._warn_once.cache_clear()
    warp_log.set_warp_log_level()
    assert wp.config.log_level == getattr(wp, level)
    warp_log.set_warp_log_level()  # a second call (resolve_device after a command's own) warns no more
    assert capsys.readouterr().err.count(f"{warp_log.WARP_LOG_ENV}='loud'") == (1 if warned else 0)
