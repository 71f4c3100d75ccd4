"""Cleaning coverage: clean every reachable floor cell, room by room, dock to dock.

A pipeline of stages after Fields2Cover, each a module whose result is a plain value the
next reads: configuration space -> rooms -> cells (boustrophedon) -> lanes -> order (a
generalized TSP solved by an ant colony, nearest neighbour + 2-opt, or a yardstick) ->
transits -> path; the metrics sit apart from the stages so one evaluator scores every
method. See docs/coverage.md.
"""

from .planner import cover
from .result import CoverResult, Segment
from .space import configuration_space, load_keepout
from .validate import validate_cover_path

__all__ = ["CoverResult", "Segment", "configuration_space", "cover", "load_keepout", "validate_cover_path"]
