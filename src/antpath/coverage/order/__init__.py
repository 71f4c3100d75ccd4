"""Ordering the cells of a coverage plan: the generalized TSP and its solvers."""
