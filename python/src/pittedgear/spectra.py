"""Spectra of the gear pair's signals and the features diagnostics use: lines at the mesh
harmonics n·f_m and their sidebands n·f_m + k·f1 (f1 the pinion's rotation frequency), RMS and
kurtosis."""

from __future__ import annotations

import math

import numpy as np

#: Sidebands kept per mesh harmonic: n·f_m + k·f1 for n in HARMONICS, k in ORDERS.
HARMONICS = (1, 2, 3)
ORDERS = (-2, -1, 0, 1, 2)
#: Mesh harmonics 1..MESH_LINES whose line amplitudes are features.
MESH_LINES = 10


def amplitude_spectrum(x: np.ndarray, fs: float) -> tuple[np.ndarray, np.ndarray]:
    """Single-sided amplitude spectrum 2|X|/N (DC and Nyquist are not doubled), no window."""
    n = len(x)
    amp = 2.0 * np.abs(np.fft.rfft(x)) / n
    amp[0] /= 2.0
    if n % 2 == 0:
        amp[-1] /= 2.0
    return np.fft.rfftfreq(n, 1.0 / fs), amp


def hann_amplitude_spectrum(x: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Single-sided amplitude spectrum with a Hann window (amplitude-corrected), mean removed:
    for records that do not hold whole revolutions."""
    x = np.asarray(x, dtype=float) - np.mean(x)
    w = np.hanning(len(x))
    spec = np.abs(np.fft.rfft(x * w)) * 2.0 / w.sum()
    return np.fft.rfftfreq(len(x), dt), spec


def line_amplitude(freqs: np.ndarray, amp: np.ndarray, hz: float) -> float:
    """The amplitude of the bin nearest `hz`."""
    return float(amp[int(round(hz / freqs[1]))])


def peak_near(f: np.ndarray, a: np.ndarray, f0: float, half_width: float) -> float:
    """Largest amplitude within f0 ± half_width."""
    sel = np.abs(f - f0) <= half_width
    return float(a[sel].max())


def sideband_lines(mesh_hz: float, shaft_hz: float) -> list[dict]:
    """The lines of the sideband table: n·f_m + k·f1, named the way the report prints them."""
    rows = []
    for n in HARMONICS:
        for k in ORDERS:
            base = "f_m" if n == 1 else f"{n}f_m"
            name = base if k == 0 else f"{base} {'+' if k > 0 else '−'} {abs(k)}f1"
            rows.append({"line": name, "harmonic": n, "order": k, "hz": n * mesh_hz + k * shaft_hz})
    return rows


def sideband_table(freqs: np.ndarray, amps: dict[str, np.ndarray], mesh_hz: float, shaft_hz: float) -> list[dict]:
    """One row per sideband line with the amplitude of each spectrum in `amps` (name → spectrum
    on the bins `freqs`)."""
    return [
        {**row, **{name: line_amplitude(freqs, amp, row["hz"]) for name, amp in amps.items()}}
        for row in sideband_lines(mesh_hz, shaft_hz)
    ]


def line_amplitudes(x: np.ndarray, fs: float, hz: np.ndarray) -> np.ndarray:
    """Single-sided amplitudes 2|Σ x_j e^{-2πi f j/fs}|/N of the mean-removed record at the
    frequencies `hz`: the FFT bin where f falls on one (a record of whole revolutions puts every
    n·f_m + k·f1 on a bin), the DFT at f itself where it does not."""
    x = np.asarray(x, dtype=float)
    return _centred_line_amplitudes(x - x.mean(), fs, hz)


def _centred_line_amplitudes(x: np.ndarray, fs: float, hz) -> np.ndarray:
    n = len(x)
    hz = np.asarray(hz, dtype=float)
    bins = hz * n / fs
    on_bin = np.abs(bins - np.round(bins)) < 1e-9
    out = np.empty(len(hz))
    k = np.round(bins[on_bin]).astype(np.int64)
    out[on_bin] = 2.0 * np.abs(_dft_at_bins(x, k)) / n
    off_bin = np.flatnonzero(~on_bin)
    if len(off_bin):
        out[off_bin] = 2.0 * np.abs(_dft_at(x, hz[off_bin] / fs)) / n
    return out


def _dft_at_bins(x: np.ndarray, k: np.ndarray) -> np.ndarray:
    """X[k] = Σ_j x_j e^{-2πi k j/n} for the integer bins `k`. When they are all multiples of
    g (g dividing n), only every g-th bin is needed, and X[gm] is the DFT of length n/g of x
    folded onto itself g times (its g segments of n/g samples summed). A gear's lines
    n·f_m + k·f1 are multiples of f1, so on a record of R whole revolutions they are multiples
    of bin R: for a second at 1500 rpm the FFT is of 2048 samples instead of 51 200, the most
    of what the features cost."""
    n = len(x)
    if len(k) == 0:
        return np.empty(0, dtype=complex)
    g = int(np.gcd.reduce(np.append(k, n)))
    folded = x.reshape(g, n // g).sum(axis=0) if g > 1 else x
    return np.fft.rfft(folded)[k // g]


def _dft_at(x: np.ndarray, cycles_per_sample: np.ndarray) -> np.ndarray:
    """Σ_j x_j e^{-2πi ν j} for each ν of `cycles_per_sample`, with j = kB + r split into blocks
    of B samples: Σ_k e^{-2πi ν kB} Σ_r x_{kB+r} e^{-2πi ν r}. Two matrix products and
    n/B + B complex exponentials per frequency instead of n (the exponentials were the cost:
    25 off-bin lines of a 51 200-sample record took tens of ms)."""
    n = len(x)
    block = max(1, int(np.sqrt(n)))
    rows = -(-n // block)
    padded = np.zeros(rows * block)
    padded[:n] = x
    nu = np.asarray(cycles_per_sample, dtype=float)
    within = np.exp(-2j * np.pi * np.outer(np.arange(block), nu))  # (B, lines)
    starts = np.exp(-2j * np.pi * np.outer(np.arange(rows) * block, nu))  # (rows, lines)
    return np.sum(starts * (padded.reshape(rows, block) @ within), axis=0)


def kurtosis(x: np.ndarray) -> float:
    """Pearson's kurtosis E[(x-μ)^4]/σ^4 (3 for a Gaussian signal)."""
    x = np.asarray(x, dtype=float)
    return _moments_of_centred(x - x.mean())[1]


def _moments_of_centred(d: np.ndarray) -> tuple[float, float]:
    """RMS and kurtosis of the centred record `d`, which is overwritten (squared in place
    twice, (d²)² rather than d**4: numpy's power is twice the cost of a product, and a
    temporary of the record's length costs as much as the product)."""
    np.square(d, out=d)
    m2 = float(np.mean(d))
    np.square(d, out=d)
    return math.sqrt(m2), (float(np.mean(d)) / (m2 * m2) if m2 > 0 else float("nan"))


def features(x: np.ndarray, fs: float, mesh_hz: float, shaft_hz: float) -> dict:
    """Per-record features: the sideband table's lines, the mesh harmonics, RMS and kurtosis
    (the record centred once for all of them: a sweep computes them for every case)."""
    lines = sideband_lines(mesh_hz, shaft_hz)
    side_hz = np.array([r["hz"] for r in lines])
    mesh = np.arange(1, MESH_LINES + 1) * mesh_hz
    x = np.asarray(x, dtype=float)
    d = x - x.mean()
    amps = _centred_line_amplitudes(d, fs, np.concatenate([side_hz, mesh]))
    rms, kurt = _moments_of_centred(d)
    return {
        "sideband": amps[: len(lines)],
        "sideband_hz": side_hz,
        "mesh_harmonic": amps[len(lines) :],
        "rms": rms,
        "kurtosis": kurt,
    }


def add_noise(x: np.ndarray, snr_db: float, seed: int) -> np.ndarray:
    """x plus white Gaussian noise of power mean((x-μ)²)/10^(snr/10): a sensor at the given
    signal-to-noise ratio. The noise depends only on `seed` and len(x); an infinite SNR adds none."""
    if not np.isfinite(snr_db):
        return x
    signal_rms = float(np.sqrt(np.mean(np.square(x - np.mean(x)))))
    sigma = signal_rms / 10.0 ** (snr_db / 20.0)
    return x + sigma * np.random.default_rng(seed).standard_normal(len(x))
