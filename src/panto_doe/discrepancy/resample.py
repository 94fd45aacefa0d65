"""The measured input between its samples: linear, or band-limited.

A simulation driven by a sampled record needs the input at its integration sub-steps,
between the samples. Two reconstructions:

``linear``
    straight lines between the samples. It assumes nothing about how the record was
    acquired and never overshoots (steps stay steps), but as a filter it has the gain
    ``sinc²(f Δt)`` and passes images: at 20 samples per period of the input's band edge
    the gain there is 0.992, at 3.3 (a 15 Hz input sampled at 50 Hz) 0.74.
``bandlimited``
    the Whittaker–Shannon reconstruction: the samples of an input with no power at or above
    the Nyquist frequency ``1/(2Δt)`` — what an acquisition with an anti-aliasing filter
    records — determine it between them,
    ``u(t) = Σ_k u_k sinc((t − t_k)/Δt)``. In practice a windowed sinc of
    :data:`HALF_WIDTH` samples each side and a Kaiser window of shape :data:`KAISER_BETA`
    (Kaiser's design rules, Oppenheim & Schafer, *Discrete-Time Signal Processing*, 3rd
    ed., §7.6): stop-band and pass-band ripple δ = 10^(−A/20) with A = :data:`ATTENUATION_DB`,
    transition 2π(1 − b) wide in the record's radian frequency, so that the reconstruction
    is within ``n δ`` of every component below :data:`BAND_FRACTION` b of the Nyquist
    frequency (n the up-sampling factor: the pass-band ripple plus n − 1 images, each ≤ δ).
    The kernel is zero at the other samples, so the samples themselves are kept exactly.
    At the record's ends the missing samples are the record's point reflection
    ``2 u_0 − u_k`` (value and slope continuous), so the first and last
    :data:`HALF_WIDTH` samples are reconstructed less accurately.

If the input was *not* band-limited — a drive switched by a digital controller and recorded
without an anti-aliasing filter (a zero-order-hold staircase), a shock — the samples do not
determine it: the band-limited reconstruction rings next to each step (Gibbs, ≈ 9 % of the
step) where the true input is flat, and the linear one is the safer choice; an experiment
file says so with ``input_interpolation: linear``.
"""

from __future__ import annotations

import numpy as np

#: The reconstructions, by the name an experiment file and ``discrepancy.json`` use.
INTERPOLATIONS = ("bandlimited", "linear")
#: Samples each side of the reconstructed point (the windowed sinc has 2 · HALF_WIDTH taps).
HALF_WIDTH = 16
#: Design attenuation A [dB] of the Kaiser window: ripple δ = 10^(−A/20) = 1e-5, far below
#: a record's noise (the score table's force noise is 0.3 % of the range).
ATTENUATION_DB = 100.0
#: Kaiser's shape parameter for A > 50 dB: β = 0.1102 (A − 8.7).
KAISER_BETA = 0.1102 * (ATTENUATION_DB - 8.7)
#: Highest frequency, as a share of Nyquist, reconstructed within n δ: Kaiser's length rule
#: ``N − 1 = (A − 7.95) / (2.285 Δω)`` with N − 1 = 2 HALF_WIDTH n taps at the fine rate and
#: Δω = 2π (1 − b) / n gives ``1 − b = (A − 7.95) / (2.285 · 4π · HALF_WIDTH)``: b = 0.80.
BAND_FRACTION = 1.0 - (ATTENUATION_DB - 7.95) / (2.285 * 4.0 * np.pi * HALF_WIDTH)


def phase_weights(factor: int) -> np.ndarray:
    """Weights of the windowed sinc, one row per phase p = 0 … factor − 1.

    Row p reconstructs the point p / factor of a sample interval after sample k from the
    samples k − HALF_WIDTH + 1 … k + HALF_WIDTH. Each row is scaled to sum 1, so that a
    constant is reconstructed exactly (a bias subtracted before or after is the same).
    """
    offsets = np.arange(-HALF_WIDTH + 1, HALF_WIDTH + 1)
    s = offsets[None, :] - np.arange(factor)[:, None] / factor
    window = np.i0(KAISER_BETA * np.sqrt(np.clip(1.0 - (s / HALF_WIDTH) ** 2, 0.0, None)))
    w = np.sinc(s) * window / np.i0(KAISER_BETA)
    return w / w.sum(axis=1, keepdims=True)


def upsample(samples: np.ndarray, factor: int, interpolation: str) -> np.ndarray:
    """The input at ``factor`` points per sample interval, ``(n − 1) · factor + 1`` values.

    Value ``k · factor + p`` is the input at ``t_k + (p / factor) Δt`` (uniform sampling);
    the samples themselves are kept. ``interpolation``: one of :data:`INTERPOLATIONS`.
    """
    u = np.asarray(samples, dtype=float)
    if interpolation not in INTERPOLATIONS:
        raise ValueError(f"interpolation {interpolation!r}: one of {INTERPOLATIONS}")
    if factor == 1 or u.size < 2:
        return u.copy()
    fine = np.empty((u.size - 1, factor))
    if interpolation == "linear":
        fine[:] = u[:-1, None] + np.diff(u)[:, None] * (np.arange(factor) / factor)
    else:
        ext = np.pad(u, HALF_WIDTH, mode="reflect", reflect_type="odd")
        fine[:, 0] = u[:-1]  # phase 0 is the sample (the sinc's zeros, exact, not rounded)
        for p, w in enumerate(phase_weights(factor)[1:], start=1):
            fine[:, p] = np.correlate(ext, w, mode="valid")[1 : u.size]
    return np.append(fine.ravel(), u[-1])
