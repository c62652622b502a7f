"""``--device cuda`` on a machine without CUDA: every agents command that takes ``--device`` exits 2 with
``owsc CMD: error: argument --device: ...`` before it builds anything or writes its output folder (before,
Warp's traceback from inside the first simulator). With ``--backend ray`` sweep's and train-many's device is
the workers'; evaluate builds its env here first, so it is checked with Ray too."""

import importlib

import pytest

TINY = "configs/tiny/single_flap.yaml"


@pytest.fixture
def no_cuda():
    """Skips the test where this machine has CUDA (--device cuda is valid there)."""
    from solver.running.warp_log import set_warp_log_level

    import warp as wp

    set_warp_log_level()
    wp.init()
    if wp.is_cuda_available():
        pytest.skip("this machine has CUDA: --device cuda is valid here")

# command, module, argv after the out folder is known, needs torch
COMMANDS = [
    ("evaluate", "agents.evaluate", lambda out: [TINY, "--policy", "constant", "--damping", "0.5", "--out", out], False),
    ("sweep", "agents.sweep", lambda out: ["configs/tiny/grid.yaml", "--out", out], False),
    ("train", "agents.train", lambda out: [TINY, "--agent-config", "configs/agents/tiny.yaml", "--out", out], True),
    ("train-many", "agents.train_many", lambda out: [TINY, "--algo", "ppo", "--agent-config", "configs/agents/tiny.yaml", "--out", out], True),
    ("search", "agents.search", lambda out: [TINY, "--agent-config", "configs/agents/tiny.yaml", "--out", out], False),
    ("compare", "agents.compare", lambda out: [TINY, "--policy", "constant:0.5", "--agent-config",
                                                "configs/agents/tiny.yaml", "--out", out], False),
    # Ray or not, evaluate builds its env here first (its workers then take the same device)
    ("evaluate", "agents.evaluate", lambda out: [TINY, "--policy", "constant", "--damping", "0.5", "--backend", "ray",
                                                 "--out", out], "ray"),
]


@pytest.mark.parametrize("prog, module, argv, needs", COMMANDS, ids=[c[0] + ("-ray" if c[3] == "ray" else "") for c in COMMANDS])
def test_cuda_asked_for_without_cuda_is_named_before_anything_is_written(tmp_path, capsys, no_cuda, prog, module, argv, needs):
    if needs is True:
        pytest.importorskip("torch")
        pytest.importorskip("stable_baselines3")
    elif needs == "ray":
        pytest.importorskip("ray")
    main = importlib.import_module(module).main
    out = tmp_path / "out"
    with pytest.raises(SystemExit) as info:
        main(argv(str(out)) + ["--device", "cuda"])
    err = capsys.readouterr().err
    assert info.value.code == 2, err
    assert f"owsc {prog}: error: argument --device: CUDA was requested but no CUDA device is available" in err, err
    assert "Traceback" not in err and not out.exists()


class _Parser:
    def error(self, message):
        raise AssertionError(message)


def test_sweep_and_train_many_on_ray_leave_the_device_to_their_workers():
    from argparse import Namespace

    from agents.device_arg import check_device

    # no error whatever this machine has: the workers check their own, and no device means the default
    check_device(Namespace(device="cuda", backend="ray"), _Parser(), ray_workers_only=True)
    check_device(Namespace(device=None, backend="local"), _Parser())


def test_a_local_backend_checks_the_device_here(no_cuda):
    from argparse import Namespace

    from agents.device_arg import check_device

    for args, kw in [(Namespace(device="cuda", backend="local"), {"ray_workers_only": True}),
                     (Namespace(device="cuda", backend="ray"), {})]:  # evaluate: its env is built here
        with pytest.raises(AssertionError, match="CUDA was requested"):
            check_device(args, _Parser(), **kw)
