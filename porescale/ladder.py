"""The observed order and Richardson-extrapolated value of an SPH resolution ladder, with the
increments checked against the runs' own standard errors (the FEM ladder's counterpart is
femref.cells.richardson)."""

import math

# an increment counts only when it is at least this many combined standard errors
SIGNIFICANT = 2.0


def extrapolate(resolutions, values, standard_errors):
    """Observed order p, extrapolated value and error estimate from the three finest rungs
    of a ladder whose resolutions (particles across) grow by one ratio r.

    ``values`` and ``standard_errors`` are in one unit (e.g. k [m^2] and its absolute
    standard error). The ladder is asymptotic when both increments d1 = f2 - f1 and d2 = f3
    - f2 have one sign, |d2| < |d1|, and each is at least SIGNIFICANT combined standard
    errors; then p = ln(d1 / d2) / ln r, f_ext = f3 + d2 / (r^p - 1) and the error estimate
    is |f_ext - f3| with the finest's standard error added. Otherwise the order and the
    extrapolated value are None, the error estimate is max(|d2|, SIGNIFICANT standard
    errors of f3), and ``reason`` says why."""
    if len(values) < 3:
        return {"observed_order": None, "extrapolated": None, "error_estimate": None,
                "asymptotic": False, "reason": "fewer than three rungs"}
    (n1, n2, n3), (f1, f2, f3), (s1, s2, s3) = (resolutions[-3:], values[-3:],
                                                standard_errors[-3:])
    ratio = n2 / n1
    if not math.isclose(n3 / n2, ratio, rel_tol=1e-9):
        raise ValueError(f"resolutions {list(resolutions[-3:])} are not allowed; allowed: "
                         f"three rungs in one ratio")
    d1, d2 = f2 - f1, f3 - f2
    noise1, noise2 = math.hypot(s1, s2), math.hypot(s2, s3)
    reason = None
    if abs(d1) < SIGNIFICANT * noise1 or abs(d2) < SIGNIFICANT * noise2:
        reason = "an increment within two standard errors (noise)"
    elif d1 * d2 < 0.0:
        reason = "the increments change sign"
    elif abs(d2) >= abs(d1):
        reason = "the increments do not shrink"
    if reason:
        return {"observed_order": None, "extrapolated": None,
                "error_estimate": max(abs(d2), SIGNIFICANT * s3), "asymptotic": False,
                "reason": reason}
    order = math.log(d1 / d2) / math.log(ratio)
    extrapolated = f3 + d2 / (ratio**order - 1.0)
    return {"observed_order": order, "extrapolated": extrapolated,
            "error_estimate": abs(extrapolated - f3) + s3, "asymptotic": True, "reason": None}
