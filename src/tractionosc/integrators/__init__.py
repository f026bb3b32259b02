"""The compiled integration methods: each its own step (:mod:`.dopri5`, :mod:`.rk4`, :mod:`.ros2`), one table of
them (:mod:`.methods`), and the loop that runs the chosen one with step-size control, event location and the
sampled-data controller's clock as separate parts (:mod:`.loop`, :mod:`.step_control`, :mod:`.event_location`,
:mod:`.clock`). A generated model module compiles them against its own functions (:mod:`.assembly`);
:mod:`tractionosc.simulate.solvers` runs them.
"""

from .methods import INDEX, METHODS, Method, method

__all__ = ["INDEX", "METHODS", "Method", "method"]
