"""Analyses of the models: stick-slip periods (and, later, Bendixson, Hopf, limit cycles)."""
