"""Friction and tyre laws of SPEC §2, one module per family, each registered by its family name.

=================  ===========================================  ==========================
family             law                                          module
=================  ===========================================  ==========================
``coulomb``        Coulomb with stiction (exact switch + ε)     :mod:`.coulomb`
``stribeck-poly``  eq. (8) with corrected eq. (9)               :mod:`.stribeck`
``stribeck-exp``   exponential Stribeck curve                   :mod:`.stribeck_exp`
``rational``       eq. (7) corrected, μ(s) F_z                  :mod:`.rational`
``pacejka``        Magic Formula from a ``.tir`` file           :mod:`.pacejka`
``lugre``          LuGre dynamic friction                       :mod:`.lugre`
``brake-poly``     brake torque, eq. (20)                       :mod:`.stribeck`
``expression``     user kinetic curve + static limit            :mod:`.expression_law`
=================  ===========================================  ==========================
"""

from .base import LAWS, Law, make_law, register_law
from .coulomb import Coulomb
from .expression_law import ExpressionLaw
from .lugre import LuGre
from .pacejka import MagicFormulaTire, Pacejka, read_tir
from .rational import RationalAdhesion
from .stribeck import BrakeTorque, StribeckPolynomial
from .stribeck_exp import StribeckExponential


def ensure_registered() -> None:
    """Import every module of this package, so that each law in it is registered: adding a law is adding its
    module (with ``@register_law``), nothing else."""
    import importlib
    import pkgutil

    for info in pkgutil.iter_modules(__path__):
        importlib.import_module(f"{__name__}.{info.name}")


ensure_registered()


__all__ = ["LAWS", "BrakeTorque", "Coulomb", "ExpressionLaw", "Law", "LuGre", "MagicFormulaTire", "Pacejka",
           "RationalAdhesion", "StribeckExponential", "StribeckPolynomial", "make_law", "read_tir",
           "register_law"]
