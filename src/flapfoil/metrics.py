"""Cycle metrics of a History, over the whole cycles after the settling cycles.

    mean thrust T_bar, C_T = T_bar / (1/2 rho U^2 c s), mean and peak |vertical force|,
    mean input power P_bar, efficiency eta = T_bar U / P_bar (NaN-free: 0 when P_bar <= 0, and
    when P_bar is round-off, |P_bar| <= 1e-9 mean |P(t)|, as for a quasi-steady pure pitch).
All reductions run over the last axis, so batches of cases reduce in one call."""

from __future__ import annotations

import numpy as np

from .history import History

ROUND_OFF = 1e-9
KEYS = ("mean_thrust_n", "mean_vertical_n", "peak_vertical_n", "thrust_coefficient",
        "mean_power_w", "mean_power_heave_w", "mean_power_pitch_w", "mean_power_camber_w",
        "efficiency", "peak_thrust_n", "outside_confident_fraction")
UNITS = {"mean_thrust_n": "N", "mean_vertical_n": "N", "peak_vertical_n": "N",
         "thrust_coefficient": "1", "mean_power_w": "W", "mean_power_heave_w": "W",
         "mean_power_pitch_w": "W", "mean_power_camber_w": "W", "efficiency": "1",
         "peak_thrust_n": "N", "outside_confident_fraction": "1",
         "extraction_efficiency": "1", "swept_height_m": "m"}


def cycle_metrics(history: History, density, chord, span) -> dict[str, np.ndarray]:
    """Dict of metric arrays (shape: the History's case axes)."""
    w = history.measured
    mean = lambda x: np.mean(x[..., w], axis=-1)  # noqa: E731
    trust = history.trust
    p_t = history.power
    means = {"thrust": mean(history.thrust), "vertical": mean(history.vertical), "power": mean(p_t),
             "abs_power": mean(np.abs(p_t)), "power_heave": mean(history.power_heave),
             "power_pitch": mean(history.power_pitch), "power_camber": mean(history.power_camber),
             "peak_vertical": np.max(np.abs(history.vertical[..., w]), axis=-1),
             "peak_thrust": np.max(history.thrust[..., w], axis=-1),
             "outside": mean((trust < 0.999).astype(float)) if trust is not None else None}
    U = np.asarray(history.speed)[..., 0] if np.ndim(history.speed) else history.speed
    return from_means(means, U, density, chord, span)


def from_means(means: dict[str, np.ndarray], speed, density, chord, span) -> dict[str, np.ndarray]:
    """The metrics from the cycle means of thrust, vertical, power, abs_power (of |P(t)|),
    power_heave, power_pitch, power_camber, the peaks peak_vertical (of |F_v|) and
    peak_thrust, and `outside` (the fraction of samples outside the polar's confident
    range; None: 0). Shared by cycle_metrics and the models' batch cycle_metrics."""
    thrust, power = means["thrust"], means["power"]
    q_ref = 0.5 * np.asarray(density) * speed**2 * np.asarray(chord) * np.asarray(span)
    q_ref = np.squeeze(q_ref, -1) if np.ndim(q_ref) > np.ndim(thrust) else q_ref
    positive = power > ROUND_OFF * means["abs_power"]
    efficiency = np.where(positive, thrust * speed / np.where(positive, power, 1.0), 0.0)
    outside = means["outside"]
    return {
        "mean_thrust_n": thrust,
        "mean_vertical_n": means["vertical"],
        "peak_vertical_n": means["peak_vertical"],
        "thrust_coefficient": thrust / q_ref,
        "mean_power_w": power,
        "mean_power_heave_w": means["power_heave"],
        "mean_power_pitch_w": means["power_pitch"],
        "mean_power_camber_w": means["power_camber"],
        "efficiency": efficiency,
        "peak_thrust_n": means["peak_thrust"],
        "outside_confident_fraction": outside if outside is not None else np.zeros_like(thrust),
    }


def as_floats(metrics: dict[str, np.ndarray]) -> dict[str, float]:
    return {k: float(np.asarray(v).squeeze()) for k, v in metrics.items()}


def extraction(history: History, motion, density, chord, span, pivot) -> dict[str, np.ndarray]:
    """Energy extraction (mean power < 0, the water drives the foil):
        eta_x = -P_bar / (1/2 rho U^3 d s),
    d the overall vertical extent swept by the leading and trailing edges over the measured
    cycles, y_LE = h + x_p c sin(theta), y_TE = h - (1 - x_p) c sin(theta); NaN where d = 0 (only
    the camber moves: no swept height to refer to)."""
    w = history.measured
    h, theta = np.asarray(motion.h)[..., w], np.asarray(motion.theta)[..., w]
    edges = np.stack([h + pivot * chord * np.sin(theta), h - (1 - pivot) * chord * np.sin(theta)])
    swept = np.max(edges, axis=(0, -1)) - np.min(edges, axis=(0, -1))
    U = np.asarray(history.speed)[..., 0] if np.ndim(history.speed) else history.speed
    power = np.mean(history.power[..., w], axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        eta = np.where(swept > 0, -power / (0.5 * density * U**3 * swept * span), np.nan)
    return {"extraction_efficiency": eta, "swept_height_m": swept}
