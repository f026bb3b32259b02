"""Figures of spectra and detected zones."""

from __future__ import annotations

import numpy as np

from .figures import pyplot, save_figure


def plot_psds(curves, path, *, band=None, title="", normalise=False):
    """Overlaid PSDs of ``curves`` (label, PSD), the band shaded; normalised to each peak if asked."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.2))
    for name, p in curves:
        y = p.p / np.max(p.p) if normalise else p.p
        ax.semilogy(p.f, y, label=f"{name} (Δf = {p.df:.3g} Hz, K = {p.averages}, {p.window})")
    if band:
        ax.axvspan(band[0], band[1], color="orange", alpha=0.12, label="band")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("PSD (normalised)" if normalise else "PSD [unit²/Hz]")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    return save_figure(fig, path)


def plot_zones(t, x, zones, path, *, title="", ylabel=""):
    """A time history with its detector zones shaded and their confirmation times dashed."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 3.4))
    ax.plot(t, x, lw=0.6)
    for z in zones:
        ax.axvspan(z.start, z.end, color="red", alpha=0.15)
        ax.axvline(z.confirmed_at, color="red", lw=0.8, ls="--")
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title + f" — {len(zones)} zone(s); dashed: confirmed_at", fontsize=9)
    ax.grid(alpha=0.3)
    return save_figure(fig, path)


def plot_zone_panels(panels, path, *, title=""):
    """One panel per ``(label, t, x, zones, truth)``: the signal, its zones (shaded, dashed where
    confirmed) and the true oscillation interval (a bar under the axis), when there is one."""
    plt = pyplot()
    fig, axes = plt.subplots(len(panels), 1, figsize=(9, 2.1 * len(panels)), squeeze=False)
    for ax, (label, t, x, zones, truth) in zip(axes[:, 0], panels):
        ax.plot(t, x, lw=0.4)
        for z in zones:
            ax.axvspan(z.start, z.end, color="red", alpha=0.15)
            ax.axvline(z.confirmed_at, color="red", lw=0.8, ls="--")
        if truth is not None:
            lo = float(np.min(x))
            ax.plot(truth, [lo, lo], color="green", lw=4, solid_capstyle="butt", label="true oscillation")
            ax.legend(fontsize=6, loc="upper left")
        ax.set_title(f"{label} — {len(zones)} zone(s)", fontsize=8)
        ax.set_ylabel("N·m", fontsize=7)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return save_figure(fig, path)
