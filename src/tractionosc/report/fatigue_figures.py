"""Figures of fatigue counts: the rainflow matrix as a heatmap beside the load duration distribution."""

from __future__ import annotations

import numpy as np

from .figures import pyplot, save_figure


def plot_damage(results, path, *, title=""):
    """One row per (channel, result): the rainflow matrix (range × mean, counts, log colour) and the load
    duration distribution (revolutions per torque bin; seconds where the input has no rotation)."""
    plt = pyplot()
    shown = {}
    for channel, res in results:  # one picture per channel: its counts are the same for every component
        shown.setdefault(channel, res)
    fig, axes = plt.subplots(len(shown), 2, figsize=(10, 3.4 * len(shown)), squeeze=False)
    for (channel, res), (ax_m, ax_l) in zip(shown.items(), axes):
        # log10 of the counts on a linear colour scale, empty cells blank (the interactive report draws the same)
        m = np.where(res.matrix > 0, np.log10(np.where(res.matrix > 0, res.matrix, 1.0)), np.nan)
        mesh = ax_m.pcolormesh(res.mean_edges / 1e3, res.range_edges / 1e3, m, cmap="viridis", shading="flat")
        fig.colorbar(mesh, ax=ax_m, label="log10 cycles (half = 0.5)")
        ax_m.set_xlabel("mean torque [kN·m]")
        ax_m.set_ylabel("torque range [kN·m]")
        ax_m.set_title(f"{channel}: rainflow matrix, {res.cycles_counted:g} cycles", fontsize=9)
        use_revs = res.revolutions > 0
        values = res.ldd if use_revs else res.ldd_time
        # a step curve over the bins (empty bins left out on the log axis)
        x = np.repeat(res.torque_edges / 1e3, 2)[1:-1]
        y = np.repeat(np.where(values > 0, values, np.nan), 2)
        ax_l.plot(x, y, color="tab:orange", lw=1.2)
        ax_l.set_yscale("log" if np.any(values > 0) else "linear")
        ax_l.set_xlabel("torque at the wheel [kN·m]")
        ax_l.set_ylabel("revolutions" if use_revs else "time [s]")
        ax_l.set_title(f"{channel}: load duration distribution", fontsize=9)
        for ax in (ax_m, ax_l):
            ax.grid(alpha=0.3)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)
