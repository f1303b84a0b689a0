"""The documentation site (mkdocs.yml, docs/, the generated pages of docs/hooks/generate.py) builds with
``mkdocs build --strict``: every link between pages and every #anchor resolves, every image exists,
and the generated references cover every command option and vehicle-file field.

The test builds with mkdocs' own theme and without the API pages (mkdocstrings renders every module's
docstrings: tens of CPU seconds), so it needs only ``mkdocs`` and ``pymdown-extensions`` (the ``test``
extra); ``make docs`` builds the full site with mkdocs-material and the API reference (the ``docs``
extra). A page missing from mkdocs.yml's nav does not fail: the hook adds it under "More".
"""

from __future__ import annotations

import logging
import re
import sys
from pathlib import Path

import pytest

pytest.importorskip("mkdocs", reason="the docs site test needs mkdocs (pip install -e '.[test]')")
pytest.importorskip("pymdownx", reason="the docs site test needs pymdown-extensions (pip install -e '.[test]')")

ROOT = Path(__file__).resolve().parents[1]
HOOKS = "docs/hooks/generate.py"                   # as mkdocs.yml names it (mkdocs registers it under that name)
pytestmark = pytest.mark.xdist_group("docs_site")  # one build per worker, shared by the tests below


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """The strict quick build: (its config, the site folder, the warnings logged)."""
    from mkdocs.commands.build import build
    from mkdocs.config import load_config
    from mkdocs.exceptions import Abort

    out = tmp_path_factory.mktemp("site")
    config = load_config(str(ROOT / "mkdocs.yml"), strict=True, site_dir=str(out), plugins=[],
                         theme={"name": "mkdocs"})
    records: list[logging.LogRecord] = []
    handler = logging.Handler(logging.WARNING)
    handler.emit = records.append
    logger = logging.getLogger("mkdocs")
    logger.addHandler(handler)
    try:
        build(config)
        stop = None
    except Abort as exc:
        stop = exc
    finally:
        logger.removeHandler(handler)
    return config, out, stop, [r.getMessage() for r in records]


def test_site_builds_strict_with_every_link_and_anchor_resolved(site):
    config, out, stop, warnings = site
    # the checks are on: a link to a missing page or anchor is a warning, and --strict fails on it
    links = config.validation.links
    assert (links.not_found, links.anchors, links.unrecognized_links) == (logging.WARNING,) * 3
    assert config.validation.nav.not_found == logging.WARNING
    assert stop is None and not warnings, f"mkdocs build --strict: {stop}\n" + "\n".join(warnings)
    for page in ("index.html", "getting-started.html", "reference/cli.html", "reference/vehicle-fields.html",
                 "figures/intermeshing-sticks-blade.png"):
        assert (out / page).is_file(), page
    # every docs page is built and in the navigation (mkdocs.yml's nav, or "More" added by the hook)
    nav = (out / "index.html").read_text(encoding="utf-8")
    for doc in sorted((ROOT / "docs").rglob("*.md")):
        rel = doc.relative_to(ROOT / "docs").with_suffix("").as_posix()
        if rel == "index":
            continue
        assert (out / f"{rel}.html").is_file(), rel
        assert f'href="{rel}.html"' in nav, f"{rel} is not in the site's navigation"


def test_the_command_reference_lists_every_option_that_help_prints(site):
    """The generated page against an independent rendering: each command's ``-h`` text, via the CLI."""
    from typer.testing import CliRunner

    from rotorlab.cli.app import app

    page = sys.modules[HOOKS].cli_reference()          # cached: the text the site was built from
    runner = CliRunner()
    top = runner.invoke(app, ["-h"]).output
    commands = re.findall(r"^\s{2}([a-z][a-z-]+)\s", top.split("Commands:")[-1], re.M)
    assert len(commands) >= 19 and "simulate" in commands
    for name in commands:
        assert f"### `rotorlab {name}`" in page, name
        section = page.split(f"### `rotorlab {name}`", 1)[1].split("\n### ", 1)[0]
        options = set(re.findall(r"(?<![\w-])--[a-z][a-z0-9-]*", runner.invoke(app, [name, "-h"]).output))
        missing = sorted(o for o in options if o not in section)
        assert not missing, f"rotorlab {name}: options in -h but not in the reference: {missing}"


def test_the_field_reference_has_every_field_of_the_description_and_of_every_load_type(site):
    from rotorlab.spec import VehicleSpec, load_spec_types

    fields = sys.modules[HOOKS].vehicle_field_reference()
    for cls in [VehicleSpec, *load_spec_types().values()]:
        assert f"## {cls.__name__} {{#{cls.__name__.lower()}}}" in fields
        section = fields.split(f"## {cls.__name__} ", 1)[1].split("\n## ", 1)[0]
        for name, info in cls.model_fields.items():
            assert f"| `{info.alias or name}` |" in section, f"{cls.__name__}.{name}"


def test_a_page_missing_from_the_nav_is_added_under_more_not_dropped(site, tmp_path):
    """A new docs page (another branch's, say) needs no mkdocs.yml edit to be built and reachable."""
    hooks = sys.modules[HOOKS]
    (tmp_path / "guide").mkdir()
    for page in ("index.md", "listed.md", "new-page.md", "guide/deep.md"):
        (tmp_path / page).write_text("# x\n", encoding="utf-8")
    config = {"nav": [{"Home": "index.md"}, {"Section": [{"Listed": "listed.md"}]}], "plugins": {},
              "docs_dir": str(tmp_path)}
    nav = hooks.on_config(config)["nav"]
    assert nav[-1] == {"More": ["guide/deep.md", "new-page.md"]}
    assert nav[:2] == [{"Home": "index.md"}, {"Section": [{"Listed": "listed.md"}]}]
