"""A recording against a simulation (SPEC §7): overlaid spectra, peak-frequency difference, similarity.

Each pair (recording channel, simulation variable) is put on its own uniform grid, its Welch PSD
taken with the same Δf, and within the band: the dominant frequency of each (with its uncertainty),
their difference, and a spectral similarity — the correlation coefficient of the two log₁₀ PSDs on
the recording's frequency bins in the band (1: the same shape; it ignores absolute level, which the
band RMS ratio reports).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
import numpy as np

from ..errors import UserInputError
from .spectra import PSD, dominant_frequency, welch


@dataclass(frozen=True)
class Comparison:
    recording_channel: str
    simulation_variable: str
    band: tuple[float, float]
    peak_recording_hz: float
    peak_recording_uncertainty: float
    peak_simulation_hz: float
    peak_simulation_uncertainty: float
    peak_difference_hz: float
    spectral_similarity: float
    band_rms_ratio: float  # simulation / recording

    def to_dict(self) -> dict:
        return asdict(self)


def similarity(a: PSD, b: PSD, band: tuple[float, float]) -> float:
    """Correlation of the two log PSDs on the first one's bins in ``band`` (1: the same shape)."""
    fa, pa = a.band(*band)
    if fa.size < 3:
        raise UserInputError("the band holds fewer than 3 frequency bins", field="--band")
    pb = np.interp(fa, b.f, b.p)
    la, lb = np.log10(np.maximum(pa, 1e-300)), np.log10(np.maximum(pb, 1e-300))
    if np.std(la) == 0 or np.std(lb) == 0:
        return 0.0
    return float(np.corrcoef(la, lb)[0, 1])


def compare_series(rec_name: str, rec_x, rec_fs: float, sim_name: str, sim_x, sim_fs: float,
                   band: tuple[float, float], df: float = 0.25):
    """Peaks, their difference, similarity and band RMS ratio of two series, with their PSDs."""
    a = welch(rec_x, rec_fs, df=df, name=rec_name)
    b = welch(sim_x, sim_fs, df=df, name=sim_name)
    pa = dominant_frequency(rec_x, rec_fs, band, psd=a)
    pb = dominant_frequency(sim_x, sim_fs, band, psd=b)
    fa, va = a.band(*band)
    fb, vb = b.band(*band)
    rms_a = float(np.sqrt(np.trapezoid(va, fa))) if fa.size > 1 else 0.0
    rms_b = float(np.sqrt(np.trapezoid(vb, fb))) if fb.size > 1 else 0.0
    return Comparison(rec_name, sim_name, band, pa.frequency, pa.uncertainty, pb.frequency, pb.uncertainty,
                      pb.frequency - pa.frequency, similarity(a, b, band), rms_b / rms_a if rms_a else float("nan")), (a, b)
