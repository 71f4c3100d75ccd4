"""The colony engine: one loop, pluggable rules, presets, and a compiled kernel."""

from .colony import run_colony
from .config import ColonyConfig
from .presets import PRESETS

__all__ = ["ColonyConfig", "PRESETS", "run_colony"]
