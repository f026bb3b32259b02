"""ISO 8608 road generator: the PSD of a generated track equals the class value (SPEC §6)."""

import numpy as np
import pytest
from scipy.signal import welch

from tractionosc.bus.road import CLASS_GD_N0, N0, generate, hermite, iso8608_psd
from tractionosc.errors import UserInputError


def test_class_values_follow_the_standard():
    # ISO 8608:2016 Table 1 geometric means: A 16e-6 m³, each class four times the one before
    assert CLASS_GD_N0["A"] == pytest.approx(16e-6)
    assert CLASS_GD_N0["C"] == pytest.approx(256e-6)
    assert CLASS_GD_N0["H"] == pytest.approx(16e-6 * 4**7)
    assert iso8608_psd(N0, "B") == pytest.approx(64e-6)
    assert iso8608_psd(2 * N0, "B") == pytest.approx(16e-6)  # waviness 2


@pytest.mark.parametrize("road_class", ["B", "C", "E"])
def test_generated_psd_matches_the_class(road_class):
    road = generate(road_class, 8000.0, seed=7, dx=0.05)
    for track in (0, 1):
        f, psd = welch(road.z[track], fs=1 / road.dx, nperseg=16384)
        band = (f > 0.03) & (f < 3.0)
        ratio = psd[band] / iso8608_psd(f[band], road_class)
        # the geometric mean over two decades of Welch estimates is within a few percent of 1
        assert np.exp(np.mean(np.log(ratio))) == pytest.approx(1.0, abs=0.1)
        # and at n0 itself (average of the bins within ±20 %)
        near = (f > 0.8 * N0) & (f < 1.2 * N0)
        assert np.mean(psd[near] / iso8608_psd(f[near], road_class)) == pytest.approx(1.0, abs=0.3)


def test_tracks_are_independent_and_seeded():
    a = generate("C", 2000.0, seed=1)
    b = generate("C", 2000.0, seed=1)
    c = generate("C", 2000.0, seed=2)
    np.testing.assert_array_equal(a.z, b.z)
    assert not np.allclose(a.z, c.z)
    assert abs(np.corrcoef(a.z[0], a.z[1])[0, 1]) < 0.3


def test_hermite_reproduces_nodes_and_slopes_and_is_c1():
    road = generate("D", 200.0, seed=3, dx=0.05)
    z, dz = road.z[0], road.dz[0]
    for i in (100, 1000, 2500):
        s = road.s0 + i * road.dx
        value, slope = hermite(z, dz, road.s0, road.dx, s)
        assert value == pytest.approx(z[i])
        assert slope == pytest.approx(dz[i])
        left = hermite(z, dz, road.s0, road.dx, s - 1e-9)[1]
        right = hermite(z, dz, road.s0, road.dx, s + 1e-9)[1]
        assert left == pytest.approx(right, rel=1e-5, abs=1e-9)
    # the stored slope is the derivative of the stored heights (waves long against dx: finite differences are exact enough)
    smooth = generate("D", 200.0, seed=3, dx=0.05, n_max=0.5)
    fd = np.gradient(smooth.z[0], smooth.dx)[10:-10]
    np.testing.assert_allclose(fd, smooth.dz[0][10:-10], atol=0.01 * np.abs(smooth.dz[0]).max())


def test_fade_in_and_flat_road():
    road = generate("C", 300.0, seed=1, fade_in=(7.0, 10.0))
    s = road.s0 + road.dx * np.arange(road.z.shape[1])
    assert np.all(road.z[:, s <= 7.0] == 0.0)
    assert np.std(road.z[0, s > 20.0]) > 1e-3
    flat = generate(None, 100.0, seed=1)
    assert not flat.z.any() and flat.road_class == "flat"


def test_bad_class_is_a_clear_error():
    with pytest.raises(UserInputError, match="road.iso8608_class"):
        generate("Z", 100.0, seed=1)


# ---- left and right tracks: coherence models (issue 24) -------------------------------------------
def test_isotropic_coherence_is_the_bessel_closed_form():
    """ρ(n) = κB K₁(κB) (Dodds & Robson 1973) against the cross-spectral integral of the 2-D spectrum ∝ |k|⁻³:
    ∫ cos(k₂B)(κ² + k₂²)^{-3/2} dk₂ / ∫ (κ² + k₂²)^{-3/2} dk₂, computed by quadrature."""
    from scipy.integrate import quad

    from tractionosc.bus.road import track_coherence

    b = 2.0
    for n in (0.02, 0.1, 0.3):
        kappa = 2 * np.pi * n
        num = 2 * quad(lambda k2: (kappa**2 + k2**2) ** -1.5, 0, np.inf, weight="cos", wvar=b)[0]
        den = 2.0 / kappa**2
        assert track_coherence("isotropic", n, b) == pytest.approx(num / den, rel=1e-6)
    assert track_coherence("isotropic", 1e-9, b) == pytest.approx(1.0, abs=1e-6)
    assert track_coherence("exponential", 0.5, b, decay=2.0) == pytest.approx(np.exp(-2.0))
    assert track_coherence("independent", 0.5, b) == 0.0


@pytest.mark.parametrize("model,decay", [("isotropic", 0.0), ("exponential", 3.0)])
def test_generated_tracks_have_the_model_cross_spectrum(model, decay):
    """Welch cross-spectrum of the two generated tracks over their auto-spectra: the model's ρ(n), and each
    track keeps the class PSD."""
    from scipy.signal import csd

    from tractionosc.bus.road import track_coherence

    road = generate("C", 20000.0, seed=11, dx=0.05, coherence=model, separation=2.0, decay=decay)
    fs = 1 / road.dx
    f, gll = welch(road.z[0], fs=fs, nperseg=8192)
    _, grr = welch(road.z[1], fs=fs, nperseg=8192)
    _, glr = csd(road.z[0], road.z[1], fs=fs, nperseg=8192)
    band = (f > 0.02) & (f < 0.6)
    rho = glr.real[band] / np.sqrt(gll[band] * grr[band])
    want = track_coherence(model, f[band], 2.0, decay)
    # per bin the estimate scatters by ~(1 − ρ²)/√averages ≈ 0.07; averaged over 12 bands of bins, by < 0.02
    for got, expected in zip(np.array_split(rho, 12), np.array_split(want, 12)):
        assert got.mean() == pytest.approx(expected.mean(), abs=0.04)
    assert abs(np.mean(glr.imag[band] / np.sqrt(gll[band] * grr[band]))) < 0.03  # no phase between the tracks
    ratio = grr[band] / iso8608_psd(f[band], "C")
    assert np.exp(np.mean(np.log(ratio))) == pytest.approx(1.0, abs=0.1)


def test_independent_tracks_are_the_tracks_of_before():
    """The default model draws the phases as the generator always did: every run is unchanged."""
    a = generate("C", 500.0, seed=4)
    b = generate("C", 500.0, seed=4, coherence="independent", separation=1.9, decay=5.0)
    np.testing.assert_array_equal(a.z, b.z)
    np.testing.assert_array_equal(a.dz, b.dz)


def test_bad_coherence_settings_are_one_clear_error():
    from tractionosc.bus.road import track_coherence

    for call in (lambda: track_coherence("gaussian", 0.1, 2.0), lambda: track_coherence("isotropic", 0.1, 0.0),
                 lambda: track_coherence("exponential", 0.1, 2.0, decay=-1.0)):
        with pytest.raises(UserInputError):
            call()
