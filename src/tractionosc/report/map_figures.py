"""The figure of a design map (:func:`tractionosc.sweeps.maps.design_map`): drawn from the map it is handed."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .figures import pyplot, save_figure


def plot_map(ds, path: str | Path) -> Path:
    """Simulated amplitude and linear drive-line damping side by side, each with the contour ζ = 0 and the
    unsafe cells (by the map's metric) marked."""
    plt = pyplot()
    x, y = ds["x"].values, ds["y"].values
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6), sharey=True)
    first = (("damage_per_km", "worst damage per km of reducer and shaft [1/km]", "magma")
             if ds.attrs["metric"] == "damage" and "damage_per_km" in ds else
             ("band_amplitude", "simulated band amplitude [N·m]", "magma"))
    panels = (first,
              ("drive_damping", f"drive-line damping ratio (linear, t = {ds.attrs['at_s']:g} s)", "RdBu"))
    damping = ds["drive_damping"].values
    for ax, (name, title, cmap) in zip(axes, panels):
        z = ds[name].values
        kw = {}
        if name == "drive_damping" and np.isfinite(z).any():
            lim = float(np.nanmax(np.abs(z))) or 1.0
            kw = {"vmin": -lim, "vmax": lim}
        mesh = ax.pcolormesh(x, y, z, shading="nearest", cmap=cmap, **kw)
        fig.colorbar(mesh, ax=ax)
        if len(x) > 1 and len(y) > 1 and np.nanmin(damping) < 0 < np.nanmax(damping):
            ax.contour(x, y, damping, levels=[0.0], colors="k", linewidths=1.5)
        jj, ii = np.nonzero(ds["safe"].values == 0)
        ax.scatter(x[ii], y[jj], marker="x", color="w" if name != "drive_damping" else "k", s=25,
                   label=f"unsafe by {ds.attrs['metric']}")
        ax.set_xlabel(f"{ds.attrs['x_key']} [{ds['x'].attrs.get('units') or '-'}]")
        ax.ticklabel_format(axis="both", style="sci", scilimits=(-3, 4))
        ax.set_title(title, fontsize=9)
        if len(ii):
            ax.legend(fontsize=7, loc="upper right")
    axes[0].set_ylabel(f"{ds.attrs['y_key']} [{ds['y'].attrs.get('units') or '-'}]")
    fig.suptitle(f"{ds.attrs['scenario']}: design map (black line: ζ = 0 of the linearisation)", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)
