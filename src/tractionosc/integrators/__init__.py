"""The compiled integration methods: one table of them (:mod:`.methods`), the loop that runs the chosen one with
step-size control, event location and the sampled-data controller's clock (:mod:`.loop`), its helpers
(:mod:`.kernels`), and the text a generated model module compiles against its own functions (:mod:`.assembly`).
:mod:`tractionosc.simulate.solvers` runs them.
"""

from .methods import INDEX, METHODS, Method, method

__all__ = ["INDEX", "METHODS", "Method", "method"]
