"""Signals: recordings from test logs, time bases, spectra, comparison with simulation, onset detection."""

from .readers import read_recording
from .recording import Channel, Recording

__all__ = ["Channel", "Recording", "read_recording"]
