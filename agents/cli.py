"""The ``owsc`` command: the solver's commands and those that run policies through the env.

``owsc run | grid | bench | calibrate | config-table`` are the solver's (solver.cli, which knows nothing of the
env); ``owsc evaluate | train | train-many | search | compare | sweep | plot-sweep | conclusions`` are the agents'
(agents.evaluate, .train, .search, .compare, .sweep, .plot_sweep, .conclusions). Only the chosen command's module is imported,
so ``owsc run`` loads no Gymnasium.
"""

from __future__ import annotations

import sys

AGENT_COMMANDS = {"evaluate": "agents.evaluate", "train": "agents.train", "train-many": "agents.train_many",
                  "search": "agents.search",
                  "compare": "agents.compare", "sweep": "agents.sweep", "plot-sweep": "agents.plot_sweep",
                  "conclusions": "agents.conclusions"}


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] in AGENT_COMMANDS:
        import importlib

        command = importlib.import_module(AGENT_COMMANDS[argv[0]])
        return command.main(argv[1:])
    from solver.cli import main as solver_main

    if not argv or argv[0] in ("-h", "--help"):
        print("owsc evaluate CONFIG --policy constant|classical|RUN_DIR ...: a policy through the env (owsc evaluate -h)\n"
              "owsc train CONFIG --algo ppo|sac ...: an SB3 agent on a batch of tanks (owsc train -h)\n"
              "owsc train-many CONFIG --algo ppo|sac --seeds ... [--param K=V1,V2]: several training runs, local or Ray, one table\n"
              "owsc search CONFIG --controller constant|switched ...: the best damping, one batched episode (owsc search -h)\n"
              "owsc compare CONFIG --policy SPEC ...: several policies on identical starts, gains and charts (owsc compare -h)\n"
              "owsc sweep GRID [--only PATTERN ...] ...: a case grid through the env, batched by layout, one table (owsc sweep -h)\n"
              "owsc plot-sweep TABLE [--compare TABLE2] ...: the paper's figures from a sweep table (owsc plot-sweep -h)\n"
              "owsc conclusions TABLE ...: the paper's conclusions tested one by one on a sweep table (owsc conclusions -h)\n")
    return solver_main(argv, other_commands=tuple(AGENT_COMMANDS))  # an unknown command is told all of them


if __name__ == "__main__":
    sys.exit(main())
