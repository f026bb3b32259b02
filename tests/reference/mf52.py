"""Independent scalar reference of the PAC2002 / MF 5.2 steady-state equations, for tests only.

Written straight from Pacejka, *Tire and Vehicle Dynamics* 2nd ed. (2006), eqs. (4.E1)-(4.E67), with
its own minimal file parser and plain ``math``; it shares no code with ``tractionosc.laws.pacejka``.
"""

from __future__ import annotations

import math
import re

_LINE = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*=\s*([-+0-9.eEdD]+)")


def read_numbers(path) -> dict[str, float]:
    out: dict[str, float] = {}
    for line in open(path, encoding="utf-8", errors="replace"):
        m = _LINE.match(line.split("$")[0])
        if m:
            out[m.group(1).upper()] = float(m.group(2).replace("D", "E").replace("d", "e"))
    return out


class RefTire:
    def __init__(self, path, mu_road=None):
        p = read_numbers(path)
        self.p = p
        g = lambda k, d=0.0: p.get(k, d)  # noqa: E731
        self.g = g
        self.lmux = g("LMUX", 1.0)
        self.lmuy = g("LMUY", 1.0)
        if mu_road is not None:
            self.lmux = mu_road / abs(g("PDX1"))
            self.lmuy = mu_road / abs(g("PDY1"))

    def _sgn(self, x):
        return (x > 0) - (x < 0)

    def fx0(self, kappa, fz, gamma=0.0):
        g = self.g
        fz0 = g("FNOMIN") * g("LFZO", 1.0)
        dfz = (fz - fz0) / fz0
        gx = gamma * g("LGAX", 1.0)
        shx = (g("PHX1") + g("PHX2") * dfz) * g("LHX", 1.0)
        k = kappa + shx
        cx = g("PCX1") * g("LCX", 1.0)
        mux = (g("PDX1") + g("PDX2") * dfz) * (1 - g("PDX3") * gx * gx) * self.lmux
        dx = mux * fz
        ex = (g("PEX1") + g("PEX2") * dfz + g("PEX3") * dfz * dfz) * (1 - g("PEX4") * self._sgn(k)) * g("LEX", 1.0)
        ex = min(ex, 1.0)
        kxk = fz * (g("PKX1") + g("PKX2") * dfz) * math.exp(g("PKX3") * dfz) * g("LKX", 1.0)
        bx = kxk / (cx * dx)
        svx = fz * (g("PVX1") + g("PVX2") * dfz) * g("LVX", 1.0) * self.lmux
        return dx * math.sin(cx * math.atan(bx * k - ex * (bx * k - math.atan(bx * k)))) + svx

    def fy0(self, alpha, fz, gamma=0.0):
        g = self.g
        fz0 = g("FNOMIN") * g("LFZO", 1.0)
        dfz = (fz - fz0) / fz0
        gy = gamma * g("LGAY", 1.0)
        shy = (g("PHY1") + g("PHY2") * dfz) * g("LHY", 1.0) + g("PHY3") * gy
        a = alpha + shy
        cy = g("PCY1") * g("LCY", 1.0)
        muy = (g("PDY1") + g("PDY2") * dfz) * (1 - g("PDY3") * gy * gy) * self.lmuy
        dy = muy * fz
        ey = (g("PEY1") + g("PEY2") * dfz) * (1 - (g("PEY3") + g("PEY4") * gy) * self._sgn(a)) * g("LEY", 1.0)
        ey = min(ey, 1.0)
        kya = (g("PKY1") * g("FNOMIN") * math.sin(2 * math.atan(fz / (g("PKY2") * g("FNOMIN") * g("LFZO", 1.0))))
               * (1 - g("PKY3") * abs(gy)) * g("LFZO", 1.0) * g("LKY", 1.0))
        by = kya / (cy * dy)
        svy = fz * ((g("PVY1") + g("PVY2") * dfz) * g("LVY", 1.0) + (g("PVY3") + g("PVY4") * dfz) * gy) * self.lmuy
        return dy * math.sin(cy * math.atan(by * a - ey * (by * a - math.atan(by * a)))) + svy, muy

    def forces(self, kappa, alpha, fz, gamma=0.0, combined=True):
        fx0 = self.fx0(kappa, fz, gamma)
        fy0, muy = self.fy0(alpha, fz, gamma)
        if not combined:
            return fx0, fy0
        g = self.g
        fz0 = g("FNOMIN") * g("LFZO", 1.0)
        dfz = (fz - fz0) / fz0
        # Fx weighting (4.E50-4.E57)
        bxa = g("RBX1") * math.cos(math.atan(g("RBX2") * kappa)) * g("LXAL", 1.0)
        cxa = g("RCX1", 1.0)
        exa = min(g("REX1") + g("REX2") * dfz, 1.0)
        shxa = g("RHX1")
        a_s = alpha + shxa
        gxa = (math.cos(cxa * math.atan(bxa * a_s - exa * (bxa * a_s - math.atan(bxa * a_s))))
               / math.cos(cxa * math.atan(bxa * shxa - exa * (bxa * shxa - math.atan(bxa * shxa)))))
        # Fy weighting (4.E58-4.E67)
        gy = gamma * g("LGAY", 1.0)
        byk = g("RBY1") * math.cos(math.atan(g("RBY2") * (alpha - g("RBY3")))) * g("LYKA", 1.0)
        cyk = g("RCY1", 1.0)
        eyk = min(g("REY1") + g("REY2") * dfz, 1.0)
        shyk = g("RHY1") + g("RHY2") * dfz
        k_s = kappa + shyk
        gyk = (math.cos(cyk * math.atan(byk * k_s - eyk * (byk * k_s - math.atan(byk * k_s))))
               / math.cos(cyk * math.atan(byk * shyk - eyk * (byk * shyk - math.atan(byk * shyk)))))
        dvyk = muy * fz * (g("RVY1") + g("RVY2") * dfz + g("RVY3") * gy) * math.cos(math.atan(g("RVY4") * alpha))
        svyk = dvyk * math.sin(g("RVY5") * math.atan(g("RVY6") * kappa)) * g("LVYKA", 1.0)
        return gxa * fx0, gyk * fy0 + svyk
