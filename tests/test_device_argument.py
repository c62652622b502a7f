"""``--device cuda`` on a machine without CUDA: every agents command that takes ``--device`` exits 2 with
``owsc CMD: error: argument --device: ...`` before it builds anything or writes its output folder (before,
Warp's traceback from inside the first simulator). With ``--backend ray`` the device is the workers'."""

import importlib

import pytest

TINY = "configs/tiny/single_flap.yaml"


def cuda_available() -> bool:
    import warp as wp

    wp.config.quiet = True
    wp.init()
    return wp.is_cuda_available()


pytestmark = pytest.mark.skipif(cuda_available(), reason="this machine has CUDA: --device cuda is valid here")

# command, module, argv after the out folder is known, needs torch
COMMANDS = [
    ("evaluate", "agents.evaluate", lambda out: [TINY, "--policy", "constant", "--damping", "0.5", "--out", out], False),
    ("sweep", "agents.sweep", lambda out: ["configs/tiny/grid.yaml", "--out", out], False),
    ("train", "agents.train", lambda out: [TINY, "--agent-config", "configs/agents/tiny.yaml", "--out", out], True),
    ("train-many", "agents.train_many", lambda out: [TINY, "--algo", "ppo", "--agent-config", "configs/agents/tiny.yaml", "--out", out], True),
    ("search", "agents.search", lambda out: [TINY, "--agent-config", "configs/agents/tiny.yaml", "--out", out], False),
    ("compare", "agents.compare", lambda out: [TINY, "--policy", "constant:0.5", "--agent-config",
                                                "configs/agents/tiny.yaml", "--out", out], False),
]


@pytest.mark.parametrize("prog, module, argv, needs_torch", COMMANDS, ids=[c[0] for c in COMMANDS])
def test_cuda_asked_for_without_cuda_is_named_before_anything_is_written(tmp_path, capsys, prog, module, argv, needs_torch):
    if needs_torch:
        pytest.importorskip("torch")
        pytest.importorskip("stable_baselines3")
    main = importlib.import_module(module).main
    out = tmp_path / "out"
    with pytest.raises(SystemExit) as info:
        main(argv(str(out)) + ["--device", "cuda"])
    err = capsys.readouterr().err
    assert info.value.code == 2, err
    assert f"owsc {prog}: error: argument --device: CUDA was requested but no CUDA device is available" in err, err
    assert "Traceback" not in err and not out.exists()


def test_ray_backend_leaves_the_device_to_its_workers():
    from argparse import Namespace

    from agents.device_arg import check_device

    class Parser:
        def error(self, message):
            raise AssertionError(message)

    check_device(Namespace(device="cuda", backend="ray"), Parser())  # no error: the workers check their own
    check_device(Namespace(device=None, backend="local"), Parser())
    with pytest.raises(AssertionError, match="CUDA was requested"):
        check_device(Namespace(device="cuda", backend="local"), Parser())
