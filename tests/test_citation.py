"""Citable: the licence file, CITATION.cff, and the paper's reference wherever it is due."""

import tomllib
from pathlib import Path

import yaml

from compare import report
from compare.citation import PAPER, paper_reference

ROOT = Path(__file__).resolve().parents[1]


def test_license_file_is_bsd3_and_shipped():
    text = (ROOT / "LICENSE").read_text()
    assert text.startswith("BSD 3-Clause License") and "hertzshock developers" in text
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["license"] == "BSD-3-Clause" and project["license-files"] == ["LICENSE"]


def test_citation_cff_cites_the_software_and_the_paper():
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert cff["cff-version"] == "1.2.0" and cff["type"] == "software"
    assert str(cff["version"]) == project["version"] and cff["license"] == project["license"]
    (paper,) = cff["references"]
    assert paper["type"] == "article" and paper["title"] == PAPER["title"]
    assert paper["journal"] == PAPER["journal"] and paper["year"] == PAPER["year"]
    names = [f"{a['given-names']} {a['family-names']}" for a in paper["authors"]]
    assert names == list(PAPER["authors"])
    assert "doi" not in paper  # given only once verified


def test_the_paper_is_cited_in_reports_docs_and_readme():
    ref = paper_reference()
    assert all(part in ref for part in (*PAPER["authors"], PAPER["title"], PAPER["journal"],
                                         str(PAPER["year"])))
    assert ref in report.FOOTER
    for page in ("README.md", "docs/index.rst", "docs/ecosystem.md"):
        text = " ".join((ROOT / page).read_text().split())
        assert PAPER["title"] in text and PAPER["journal"] in text, page
