"""What every case shares: accumulated samples kept as plain JSON for checkpoints."""

from __future__ import annotations

import numpy as np


class CaseState:
    """What a case has accumulated, as plain JSON for checkpoints: the attributes named in ``persistent``."""

    persistent: tuple[str, ...] = ()

    def state_dict(self) -> dict:
        def plain(v):
            if isinstance(v, np.ndarray):
                return {"__array__": v.tolist()}
            if isinstance(v, list):
                return [plain(x) for x in v]
            return v

        return {k: plain(getattr(self, k)) for k in self.persistent}

    def load_state_dict(self, d: dict) -> None:
        def back(v):
            if isinstance(v, dict) and "__array__" in v:
                return np.array(v["__array__"])
            if isinstance(v, list):
                return [back(x) for x in v]
            return v

        for k in self.persistent:
            setattr(self, k, back(d[k]))

