"""One file per integration method: its row of the table (:class:`tractionosc.integrators.methods.Method`) with its
step — a Butcher tableau generated into the loop's text (:mod:`tractionosc.integrators.tableau`), or the step
written in the loop's variables. :data:`tractionosc.integrators.methods.METHODS` lists them."""
