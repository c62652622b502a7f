"""The ``owsc`` command: the solver's commands and those that run policies through the env.

``owsc run | grid | bench | config-table`` are the solver's (solver.cli, which knows nothing of the
env); ``owsc evaluate`` is the agents' (agents.evaluate). Only the chosen command's module is imported,
so ``owsc run`` loads no Gymnasium.
"""

from __future__ import annotations

import sys

AGENT_COMMANDS = {"evaluate": "agents.evaluate"}


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] in AGENT_COMMANDS:
        import importlib

        command = importlib.import_module(AGENT_COMMANDS[argv[0]])
        return command.main(argv[1:])
    from solver.cli import main as solver_main

    if not argv or argv[0] in ("-h", "--help"):
        print("owsc evaluate CONFIG --policy constant --damping NU ...: a policy through the env (owsc evaluate -h)\n")
    return solver_main(argv)


if __name__ == "__main__":
    sys.exit(main())
