"""Drawing only, never planning: figures and animations read results and maps.

- :mod:`.paths`: a map with its path(s), one panel per planner.
- :mod:`.figures`: experiment figures (convergence, pheromone heat maps, paths of a campaign).
- :mod:`.animation`: the colony iteration by iteration as a GIF.
- :mod:`.coverage`: coverage plans (lanes, transits, passes heat map) and their animation.
"""
