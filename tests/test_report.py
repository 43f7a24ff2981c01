"""``busdyn.report``: one self-contained HTML5 file (parsed by html5lib, a parser that follows
the WHATWG HTML5 algorithm, in strict mode) with every table and figure, nothing external, and
the same page as ``busdyn report`` with the same options."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import html5lib  # type: ignore[import-untyped]
import pytest

import busdyn

NS = "{http://www.w3.org/1999/xhtml}"
SVG = "{http://www.w3.org/2000/svg}"

TABLES = [
    "provenance-table",
    "vehicle-parameters",
    "road-info",
    "table3",
    "comfort",
    "table4",
    "table6",
    "table7",
    "modes",
    "road-friendly",
    "spectral",
    "assessment-cases",
    "assessment-differences",
]
RUN_FIGURES = [
    "accelerations",
    "tyre_loads",
    "seat_contact_force",
    "psd_driver",
    "psd_axle_loads",
    "road_under_wheels",
]


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any]]:
    """The default study (the paper's 5 x 5 grid, nominal run) written once for the module."""
    path = tmp_path_factory.mktemp("report") / "report.html"
    summary = busdyn.report(path, threads=2)
    return path, dict(summary)


def parse(text: str) -> Any:
    """The document tree; strict mode raises on any HTML5 parse error."""
    return html5lib.HTMLParser(strict=True).parse(text)


def test_default_report_is_valid_html5_with_every_table_and_figure(
    built: tuple[Path, dict[str, Any]],
) -> None:
    path, summary = built
    text = path.read_text(encoding="utf-8")
    doc = parse(text)
    ids = {e.get("id") for e in doc.iter() if e.get("id")}
    for t in TABLES:
        assert t in summary["tables"], t
        tables = [e for e in doc.iter(f"{NS}table") if e.get("id") == t]
        assert len(tables) == 1, t
        assert len(list(tables[0].iter(f"{NS}tr"))) >= 2, f"{t} has rows"
    assert summary["sweep_cases"] == 25
    figures = summary["figures"]
    expected = [
        *RUN_FIGURES,
        "road_profile",
        "aw",
        "fig6a_driver_acceleration_stiffness",
        "fig11b_psd_axle_load_damping",
    ]
    for stem in expected:
        assert stem in figures, stem
    for stem in figures:
        assert f"figure-{stem}" in ids, stem
    # Every figure is an inline SVG inside its <figure>.
    svgs = list(doc.iter(f"{SVG}svg"))
    assert len(svgs) == len(figures)
    # The paper's Table 4 value at -50 % stiffness stands beside busdyn's.
    table4 = next(e for e in doc.iter(f"{NS}table") if e.get("id") == "table4")
    cells = [c.text for c in table4.iter(f"{NS}td")]
    assert "0.362" in cells
    assert path.stat().st_size == summary["bytes"] < 5_000_000


def test_report_has_no_external_references_or_scripts(
    built: tuple[Path, dict[str, Any]],
) -> None:
    path, _ = built
    text = path.read_text(encoding="utf-8")
    doc = parse(text)
    assert not list(doc.iter(f"{NS}script"))
    assert not list(doc.iter(f"{NS}link"))
    for e in doc.iter():
        for attr, value in e.attrib.items():
            name = attr.split("}")[-1]
            if name in ("src", "href"):
                assert value.startswith("#") or value.startswith("data:image/png;base64,"), (
                    e.tag,
                    value[:60],
                )
    assert not re.search(r"url\((?!#)", text), "CSS or SVG url() to something outside the page"
    assert "@import" not in text


def test_report_prints_on_a4_and_names_its_provenance(
    built: tuple[Path, dict[str, Any]],
) -> None:
    path, _ = built
    text = path.read_text(encoding="utf-8")
    assert "@media print" in text and "size: A4" in text
    assert f"busdyn version</th><td>{busdyn.__version__}" in text.replace("\n", "")
    assert "busdyn.report(" in text
    assert busdyn.DEFAULT_ROAD_LABEL in text  # the synthetic stand-in says so


def test_report_matches_the_cli(cli: Any, tmp_path: Path) -> None:
    """The same options give the same page, up to the provenance lines (command and date)."""
    py_path = tmp_path / "py.html"
    cli_path = tmp_path / "cli.html"
    busdyn.report(py_path, steps=3, duration=2.0, threads=2)
    cli.run("report", "--steps", "3", "--duration", "2", "-j", "2", "--out", cli_path)

    def body(p: Path) -> str:
        t = p.read_text(encoding="utf-8")
        t = re.sub(r"<tr><th>command</th><td>[^<]*</td></tr>", "", t)
        return re.sub(r"\d{4}-\d\d-\d\d \d\d:\d\d UTC", "DATE", t)

    assert body(py_path) == body(cli_path)


def test_report_errors_name_the_value(tmp_path: Path) -> None:
    with pytest.raises(busdyn.ParameterError, match="steps"):
        busdyn.report(tmp_path / "x.html", steps=1)
    with pytest.raises(busdyn.ParameterError, match="threads"):
        busdyn.report(tmp_path / "x.html", threads=0)
    assert not (tmp_path / "x.html").exists()


def test_every_svg_is_well_formed_xml(built: tuple[Path, dict[str, Any]]) -> None:
    path, _ = built
    text = path.read_text(encoding="utf-8")
    for m in re.finditer(r"<svg .*?</svg>", text, flags=re.S):
        ET.fromstring(m.group(0))
