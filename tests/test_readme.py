"""The documentation: README.md as a manual whose results come from results/summary.json,
the decision records' form, config comments without history, and docs/method.md naming
functions that exist."""

import ast
import copy
import json
import re

import pytest
import yaml

from conftest import ROOT
from porescale import readme

README = ROOT / "README.md"
DECISIONS = ROOT / "docs" / "decisions.md"
METHOD = ROOT / "docs" / "method.md"
CONFIG = ROOT / "config" / "config.yaml"
PACKAGES = ("sphcore", "femref", "porescale")
# a backticked name with one of these endings is a file, not a module's function
FILE_SUFFIXES = (".py", ".md", ".yaml", ".json", ".csv", ".msh", ".vtu", ".png", ".tsv",
                 ".html", ".smk")
README_MAX_LINES = 320
# a git commit hash as the old texts cited them: 7 or more hex digits with at least one
# letter and one digit (so that plain numbers and words do not count)
COMMIT_HASH = re.compile(r"\b(?=[0-9a-f]*[a-f])(?=[0-9a-f]*[0-9])[0-9a-f]{7,40}\b")
# a number as the table prints it, not a digit inside a word or an exponent (L2, m^2)
NUMBER = re.compile(r"(?<![\w.^])[-+]?\d[\d,]*(?:\.\d+)?(?:e[-+]?\d+)?")

# a summary following ../shared/SUMMARY.md, with the numbers of a plausible full study
SUMMARY = {
    "software": {"python": "3.11.7", "numpy": "2.4.6", "numba": "0.68.1",
                 "scikit-fem": "12.0.2", "gmsh": "4.15.2", "snakemake": "9.27.1"},
    "machine": {"cpus": 2, "platform": "Linux-6.18-x86_64"},
    "validation": {
        name: {"resolution": 40, "times": [0.01, 0.1, "steady"],
               "l2_rel_error": [l2[0], l2[1], l2[2]], "max_rel_error": [mx[0], mx[1], mx[2]],
               "steps": 8544, "dt": 1.124e-4, "sound_speed": 0.0447, "steady_time": 0.96,
               "wall_s": 4.19, "compile_s": 0.44, "scheme": {"density": "summation"}}
        for name, l2, mx in (
            ("poiseuille", (2.9e-4, 5.4e-4, 1.12e-3), (9.0e-4, 9.7e-4, 1.18e-3)),
            ("couette", (1.16e-3, 2.3e-4, 2.0e-5), (3.29e-3, 3.3e-4, 4.0e-5)),
            ("poiseuille_paper", (3.4e-4, 1.81e-3, 6.24e-3), (9.4e-4, 1.98e-3, 8.29e-3)),
            ("couette_paper", (1.82e-3, 1.40e-3, 4.0e-5), (4.96e-3, 2.0e-3, 6.0e-5)))},
    "cells": {
        name: {"porosity": 0.75, "body_force": 0.2, "reynolds": re_,
               "sph": {"resolution": 64, "u_superficial": 1.0e-3, "u_intrinsic": 1.33e-3,
                       "k_darcy": k_sph, "steps": 11193, "wall_s": 15.6},
               "fem": {"dofs": 3386, "h_min": 1.0e-5, "u_superficial": 1.0e-3,
                       "u_intrinsic": 1.33e-3, "k_darcy": k_fem, "k_extrapolated": k_fem,
                       "k_navier_stokes": 0.999 * k_fem, "wall_s": 0.14},
               "k_rel_diff": k_sph / k_fem - 1.0,
               "profile_l2_rel_error": {"mid": 0.025, "outlet": 0.0128}}
        for name, re_, k_sph, k_fem in (("square", 1.74, 1.3237e-8, 1.30251e-8),
                                        ("cylinder", 1.60, 1.3812e-8, 1.37862e-8))},
    "media": {
        name: {"porosity": 0.5769, "percolates": True, "body_forces": [0.2, 0.4, 0.6, 0.8],
               "sph": {"resolution": 64, "u_superficial": [1.0e-4, 2.0e-4, 3.0e-4, 4.0e-4],
                       "u_intrinsic": [1.7e-4, 3.4e-4, 5.1e-4, 6.8e-4], "slope": 5.87e-4,
                       "intercept": 2.0e-6, "r2": r2, "k_darcy": k_sph, "k_eq11": 1.018e-9,
                       "wall_s": 69.0},
               "fem": {"dofs": 207000, "k_darcy": k_fem, "wall_s": 66.7},
               "k_rel_diff": k_sph / k_fem - 1.0, "k_paper": k_paper}
        for name, r2, k_sph, k_fem, k_paper in (
            ("berea", 0.99997, 5.870e-10, 5.814e-10, 2.74e-11),
            ("random", 0.999998, 6.997e-10, 6.756e-10, 4.64e-10))},
    "benchmark": [{"case": "poiseuille", "method": "sph", "resolution": 40, "error": 1.12e-3,
                   "error_kind": "steady L2", "wall_s": 4.2, "steps": 8544}],
    "stability": [{"case": "poiseuille", "parameter": "mach", "value": 0.3, "stable": True,
                   "reason": "ok", "steps": 9000, "max_density_deviation": 0.004}],
    "study": {"commit": "0123456789abcdef0123456789abcdef01234567", "dirty": False,
              "wall_s": 1262.0, "started": "2025-06-01T10:00:00+00:00",
              "finished": "2025-06-01T10:21:02+00:00",
              "stages": {"validation": 300.5, "fem": 93.2, "cells": 520.0, "media": 410.8,
                         "benchmark": 130.0, "stability": 240.4},
              "speed_benchmark_steps_per_s": 2713.4},
}


def _readme_parts():
    """(text outside the results block, text inside it) of README.md."""
    text = README.read_text()
    head, rest = text.split(readme.START)
    block, tail = rest.split(readme.END)
    return head + tail, block


def _ulp(token):
    """The unit in the last printed place of a number token."""
    mantissa, _, exponent = token.lstrip("+-").replace(",", "").partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 10.0 ** (int(exponent or 0) - decimals)


def _leaf_numbers(data):
    if isinstance(data, dict):
        for value in data.values():
            yield from _leaf_numbers(value)
    elif isinstance(data, list):
        for value in data:
            yield from _leaf_numbers(value)
    elif isinstance(data, (int, float)) and not isinstance(data, bool):
        yield float(data)


def _table_numbers(markdown):
    """Every number printed in the table rows (not the run line above them)."""
    rows = [line for line in markdown.splitlines() if line.startswith("| ")]
    return [token for row in rows[1:] for token in NUMBER.findall(row)]


# --- README.md -------------------------------------------------------------------------------

def test_readme_is_a_short_manual_without_commit_hashes_or_measured_percentages():
    text = README.read_text()
    assert len(text.splitlines()) <= README_MAX_LINES
    assert text.count(readme.START) == 1 and text.count(readme.END) == 1
    outside, block = _readme_parts()
    assert not COMMIT_HASH.findall(text), COMMIT_HASH.findall(text)
    # results (percentages) are only in the generated block
    assert "%" not in outside


def test_readme_block_has_the_form_the_script_writes(monkeypatch):
    """Without the run's summary (results/ is never committed) the block is either the
    script's no-summary line or a table in the script's form: the run line, then rows of
    case, quantity and value (`python -m porescale.readme --check` compares the values
    where the summary exists)."""
    _, block = _readme_parts()
    monkeypatch.chdir(ROOT)
    if (ROOT / readme.SUMMARY_PATH).exists():
        pytest.skip("a study summary exists: `python -m porescale.readme --check` compares it")
    if block.strip() == readme.render_file(readme.SUMMARY_PATH).strip():
        return
    lines = [line for line in block.strip().splitlines() if line.strip()]
    assert re.match(r"The study run finished \d{4}-\d\d-\d\d", lines[0]), lines[0]
    assert lines[1:3] == ["| case | quantity | value |", "|---|---|---|"]
    rendered_quantities = {row.split(" | ")[1] for row in readme.render(SUMMARY).splitlines()
                           if row.startswith("| ") and row.count(" | ") == 2}
    for row in lines[3:]:
        assert row.startswith("| ") and row.endswith(" |") and row.count(" | ") == 2, row
        assert row.split(" | ")[1] in rendered_quantities, row


# --- the headline table ------------------------------------------------------------------------

def test_table_renders_every_contract_section_from_the_summary():
    text = readme.render(SUMMARY)
    assert readme.MISSING not in text
    assert "finished 2025-06-01T10:21:02+00:00" in text and "`study.commit`" in text
    assert not COMMIT_HASH.findall(text)          # the commit is in the summary, not here
    for label in ("Poiseuille channel, study scheme, 40 across", "square cell, 64 across",
                  "cylinder cell, 64 across", "Berea model, 64 across",
                  "random medium, 64 across"):
        assert label in text
    assert "0.112% / 0.118%" in text                  # steady L2 / max of Poiseuille
    assert "+1.63%" in text and "+0.963%" in text     # square cell, Berea model
    assert "5.870e-10 (R² 0.999970) vs 5.814e-10" in text
    assert "21.0 min on 2 CPUs" in text and "2,713 steps/s" in text
    assert "validation 300 s, fem 93 s" in text


def test_every_number_in_the_table_is_a_value_of_the_summary():
    values = list(_leaf_numbers(SUMMARY))
    # a value is printed as it is, as a percentage or (wall time) in minutes
    candidates = [c for v in values for c in (v, 100.0 * v, v / readme.SECONDS_PER_MINUTE)]
    tokens = _table_numbers(readme.render(SUMMARY))
    assert tokens
    for token in tokens:
        number = float(token.replace(",", ""))
        assert any(abs(c - number) <= 0.51 * _ulp(token) for c in candidates), token


@pytest.mark.parametrize("path", [("cells", "square", "k_rel_diff"),
                                  ("media", "random", "sph", "r2"),
                                  ("validation", "couette", "l2_rel_error"),
                                  ("study", "stages"),
                                  ("study", "speed_benchmark_steps_per_s")])
def test_a_missing_value_is_declared_missing_not_guessed(path):
    summary = copy.deepcopy(SUMMARY)
    parent = readme.lookup(summary, *path[:-1])
    removed = parent.pop(path[-1])
    text = readme.render(summary)
    assert readme.MISSING in text
    # the removed value is printed nowhere
    printed = [float(t.replace(",", "")) for t in _table_numbers(text)]
    for value in _leaf_numbers(removed):
        for shown in (value, 100.0 * value):
            assert not any(abs(shown - p) <= 1e-9 * max(1.0, abs(p)) for p in printed
                           if p not in (40.0, 64.0, 2.0)), (path, value)


def test_a_summary_without_its_study_or_a_section_says_so():
    summary = {k: v for k, v in SUMMARY.items() if k not in ("study", "media")}
    text = readme.render(summary)
    assert "no `study` key" in text and "commit and date of its run are not in" in text
    assert "| media | the whole section | not in summary.json |" in text
    assert "min on" not in text


def test_a_summary_file_that_does_not_exist_yet_gives_the_command_that_fills_the_block(
        tmp_path):
    path = tmp_path / "summary.json"
    text = readme.render_file(path)
    assert readme.COMMAND in text and not NUMBER.findall(text.replace(str(path), ""))


def test_the_command_rewrites_only_the_block_and_checks_it(tmp_path, capsys):
    path = tmp_path / "summary.json"
    path.write_text(json.dumps(SUMMARY))
    page = tmp_path / "README.md"
    page.write_text(f"# title\n\n{readme.START}\nold\n{readme.END}\n\nrest\n")
    args = ["--summary", str(path), "--readme", str(page)]
    assert readme.main(args + ["--check"]) == 1
    assert readme.main(args) == 0
    text = page.read_text()
    assert text.startswith("# title\n\n") and text.endswith("\n\nrest\n")
    assert "old" not in text and "+1.63%" in text
    assert readme.main(args + ["--check"]) == 0
    capsys.readouterr()


def test_markers_missing_or_out_of_order_are_refused():
    with pytest.raises(ValueError, match="must each appear once"):
        readme.replace_block("no markers", "x")
    with pytest.raises(ValueError, match="comes before"):
        readme.replace_block(f"{readme.END}\n{readme.START}\n", "x")


# --- decision records ---------------------------------------------------------------------------

def _records():
    """{number: text} of the decision records."""
    parts = re.split(r"^## D(\d+)\. ", DECISIONS.read_text(), flags=re.MULTILINE)
    return {int(number): body for number, body in zip(parts[1::2], parts[2::2])}


def test_every_decision_record_has_its_context_and_its_decision():
    records = _records()
    assert sorted(records) == list(range(1, len(records) + 1))
    for number, body in records.items():
        assert "**Context.**" in body, f"D{number} has no Context"
        assert re.search(r"\*\*Decision( \(open\))?\.\*\*", body), f"D{number} has no Decision"


def test_every_record_the_config_and_the_docs_point_to_exists():
    records = _records()
    for path in (CONFIG, README, METHOD):
        text = path.read_text()
        cited = {int(n) for n in re.findall(r"\bD(\d+)\b", text)}
        for first, last in re.findall(r"\bD(\d+)-D(\d+)\b", text):
            cited |= set(range(int(first), int(last) + 1))
        assert cited <= set(records), (path.name, sorted(cited - set(records)))


# --- config/config.yaml ------------------------------------------------------------------------

def test_config_comments_hold_no_commit_hash():
    comments = [line.partition("#")[2] for line in CONFIG.read_text().splitlines()
                if "#" in line]
    found = [c for c in comments if COMMIT_HASH.search(c)]
    assert not found, found


# --- docs/method.md ------------------------------------------------------------------------------

def _definitions():
    """{module name: names it defines (functions, classes, assignments, class members as
    'Class.member')} of the three packages."""
    out = {}
    for package in PACKAGES:
        for path in (ROOT / package).glob("*.py"):
            names = set()
            for node in ast.parse(path.read_text()).body:
                if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
                    names.add(node.name)
                if isinstance(node, ast.ClassDef):
                    for member in node.body:
                        if isinstance(member, ast.FunctionDef):
                            names.add(f"{node.name}.{member.name}")
                        elif isinstance(member, ast.AnnAssign):
                            names.add(f"{node.name}.{member.target.id}")
                elif isinstance(node, ast.Assign):
                    names.update(t.id for t in node.targets if isinstance(t, ast.Name))
            out.setdefault(path.stem, set()).update(names)
            out.setdefault(f"{package}.{path.stem}", set()).update(names)
    return out


def test_method_names_functions_that_exist():
    defined = _definitions()
    every = set().union(*defined.values())
    config = yaml.safe_load(CONFIG.read_text())
    missing = []
    for text in (METHOD.read_text(), README.read_text()):
        for token in re.findall(r"`([A-Za-z_][\w.]*)(?:\([^`]*\))?`", text):
            parts = token.split(".")
            if token.endswith(FILE_SUFFIXES) or readme.lookup(config, *parts) is not None:
                continue                         # a file name or a configuration key
            for split in (2, 1):                 # package.module.name, module.name
                module = ".".join(parts[:split])
                if module in defined and len(parts) > split:
                    name = ".".join(parts[split:])
                    if name not in defined[module]:
                        missing.append(token)
                    break
            else:
                if len(parts) == 2 and parts[0][:1].isupper() and token not in every:
                    missing.append(token)        # Class.member
    assert not missing, missing
