"""Steady-state detection: an exponential-relaxation fit to the run's mean velocity."""

import math

import numpy as np


def fit_relaxation(times, values, t_now):
    """Least-squares fit of u(t) = u_inf - A exp(-lam (t - t_now)) to samples.

    Variable projection: for a given decay rate lam the model is linear in (u_inf, A), so the
    residual is minimised over lam alone, on a log grid refined around its best point.
    lam is searched between 0.3 / (window span) (slower: indistinguishable from a drift) and
    3 / (sample spacing). Returns (u_inf, A, lam, residual rms); A is the distance of the
    fitted curve from its limit at t_now.
    """
    t = np.asarray(times, dtype=float) - t_now
    u = np.asarray(values, dtype=float)
    span = t[-1] - t[0]
    spacing = span / (len(t) - 1)
    lo, hi = math.log(0.3 / span), math.log(3.0 / spacing)

    def solve(log_rates):
        e = np.exp(-np.exp(log_rates)[:, None] * t[None, :])     # (G, M)
        n = t.size
        se, see = e.sum(axis=1), (e * e).sum(axis=1)
        su, seu = u.sum(), (e * u).sum(axis=1)
        det = n * see - se * se
        det = np.where(det == 0.0, np.finfo(float).tiny, det)
        u_inf = (see * su - se * seu) / det
        amp = (se * su - n * seu) / det        # model u = u_inf - amp * e
        resid = u[None, :] - (u_inf[:, None] - amp[:, None] * e)
        return (resid * resid).sum(axis=1), u_inf, amp

    grid = np.linspace(lo, hi, 41)
    for _ in range(5):
        sse, u_inf, amp = solve(grid)
        k = int(np.argmin(sse))
        step = grid[1] - grid[0]
        best = grid[k]
        grid = np.linspace(max(best - step, lo), min(best + step, hi), 21)
    return float(u_inf[k]), float(amp[k]), math.exp(best), math.sqrt(sse[k] / t.size)


class SteadyDetector:
    """Steady-state test on the mean velocity, averaged over each sample interval.

    Near steady state a diffusive flow relaxes exponentially, u(t) = u_inf - A exp(-lam t)
    with lam set by its slowest mode. Over the last ``window`` samples this model is fitted
    by least squares (:func:`fit_relaxation`), and |A| / |u_inf| is the estimated remaining
    relative change. The run is steady when that estimate is below the tolerance for
    ``consecutive`` samples in a row. A fit over many samples, of interval averages,
    is insensitive to the acoustic noise of a weakly compressible fluid, which makes
    increment ratios of successive samples useless below ~1e-4 (measured on the 40 x 40
    Poiseuille channel: the fitted lam is 9.86 /s against the exact pi^2 nu / L^2 = 9.87 /s,
    and the estimate follows the series solution's remaining change down to ~5e-5).
    A drift slower than the window resolves fits with a large A, so it is never steady, and
    the estimate is never below the rms scatter of the samples about the fit, so a noisy
    signal (e.g. disordered particles in a porous cell) cannot pass for a steady one.
    """

    # the fit has three parameters (u_inf, A, lam): fewer samples than this leave none over
    MIN_WINDOW = 4

    def __init__(self, tolerance, consecutive, window=20):
        if int(window) != window or window < self.MIN_WINDOW:
            raise ValueError(f"run_control.steady_window = {window} is not allowed; allowed: an "
                             f"integer >= {self.MIN_WINDOW} (samples in the relaxation fit)")
        self.tolerance, self.consecutive, self.window = tolerance, consecutive, int(window)
        self.times, self.samples, self.remaining = [], [], []
        self.rate = math.nan
        self._streak = 0

    def add(self, value, sample_time, t_now):
        """Add an interval average at its mid-time; return True once steady at t_now."""
        self.times.append(sample_time)
        self.samples.append(value)
        remaining = math.inf
        if len(self.samples) >= self.window:
            u_inf, amp, self.rate, rms = fit_relaxation(self.times[-self.window:],
                                                         self.samples[-self.window:], t_now)
            # a noisy signal is never steadier than its own scatter about the fit
            if u_inf != 0.0:
                remaining = max(abs(amp), rms) / abs(u_inf)
            elif amp == 0.0 and rms == 0.0:
                remaining = 0.0
        self.remaining.append(remaining)
        self._streak = self._streak + 1 if remaining < self.tolerance else 0
        return self._streak >= self.consecutive

    def time_to_steady(self):
        """Simulated time [s] still needed if the relaxation continues (inf if unknown)."""
        rem = self.remaining[-1] if self.remaining else math.inf
        if not (math.isfinite(rem) and self.rate > 0.0):
            return math.inf
        return math.log(rem / self.tolerance) / self.rate if rem > self.tolerance else 0.0
