"""Full-resolution channel validation (the paper's 40 x 40): minutes, run with -m slow.

Fast counterparts: test_solver.py::test_early_poiseuille_profile_matches_series and
test_steady_poiseuille_coarse_bias_smaller_with_corrected_softening.
"""

import pytest

from porescale.config import scheme as scheme_config
from porescale import validation

pytestmark = pytest.mark.slow


def _run(config, flow, scheme):
    v = config["validation"]
    rec, _, _ = validation.run_channel(flow, 40, v["width"], config["fluid"],
                                       scheme_config(config, scheme), config["run_control"],
                                       v[flow], v["output_times"])
    assert rec["times"] == [0.01, 0.1, "steady"]
    return rec


@pytest.mark.parametrize("flow", ["poiseuille", "couette"])
def test_corrected_scheme_targets_at_40(config, flow):
    rec = _run(config, flow, "corrected")
    assert rec["l2_rel_error"][-1] <= 2e-3          # issue 2: <= 0.2% L2 at steady state
    assert max(rec["l2_rel_error"]) <= 3e-3         # and <= 0.3% at each time


@pytest.mark.parametrize("flow", ["poiseuille", "couette"])
def test_paper_scheme_under_one_percent_at_40(config, flow):
    assert max(_run(config, flow, "paper")["max_rel_error"]) < 1e-2
