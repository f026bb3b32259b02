"""The bus corner's stability map: the drive line's least damping ratio over speed and steady slip, ζ = 0 marked."""

from __future__ import annotations

import numpy as np

from .figures import pyplot, save_figure


def plot_corner_map(maps, path, *, title=""):
    """One panel per map of :func:`tractionosc.analysis.corner.corner_map`: ζ (diverging colours, clipped at ±0.2)
    over slip (log) and speed, the ζ = 0 contour (the Hopf points' locus) and the adhesion peak's slip."""
    plt = pyplot()
    fig, axes = plt.subplots(1, len(maps), figsize=(5.2 * len(maps), 4.2), squeeze=False)
    for m, ax in zip(maps, axes[0]):
        z = np.clip(m["damping"], -0.2, 0.2)
        mesh = ax.pcolormesh(m["slips"], m["speeds"], z, cmap="RdBu", vmin=-0.2, vmax=0.2, shading="nearest")
        if np.nanmin(m["damping"]) < 0 < np.nanmax(m["damping"]):
            ax.contour(m["slips"], m["speeds"], np.nan_to_num(m["damping"], nan=1.0), levels=[0.0], colors="k",
                       linewidths=1.5)
        ax.axvline(m["peak_slip"], color="0.3", ls="--", lw=1)
        ax.set_xscale("log")
        ax.set_xlabel("steady slip κ")
        ax.set_ylabel("vehicle speed [m/s]")
        ax.set_title(f"μ {m['mu']:g}: least damping ratio (black: ζ = 0; dashed: peak)", fontsize=9)
        fig.colorbar(mesh, ax=ax, label="ζ (clipped at ±0.2)")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)
