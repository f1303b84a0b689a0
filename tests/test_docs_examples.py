"""Every example in the README and docs runs and prints what the docs say it prints, and every preset
parameter has a documented source.

Each ```python block is followed by an ```output block (the next fenced block) with the lines it
prints, or the part of them that matters: each output line must match a printed line, in order
(printed lines in between are skipped), ``...`` matches any text, and every number matches within
its tolerance: the relative tolerance stated as "±X %" in the text between the two blocks (0.1 %
when none is stated), and at least one unit of the last printed digit (rounding).

Which blocks run: ```python (executed, output checked) and ```sh (every line a ``rotorlab`` command,
run, exit code 0). ```bash is for what is shown but too long for the suite (``make`` targets, example
scripts, long ``rotorlab`` runs whose parts are tested elsewhere): a ``rotorlab`` line is parsed by
the command's own parser (unknown options and bad values fail), ``make X`` must be a Makefile target
and ``python examples/X.py`` an existing script. ```output, ```text, ```yaml, ```toml and ```json are
data. Any other fence language fails, so no block is skipped silently. Pages: README.md and every
docs/**/*.md (new pages are covered without listing them).
"""

from __future__ import annotations

import contextlib
import io
import math
import re
import shlex
from pathlib import Path

import pytest
from typer.testing import CliRunner

from rotorlab.cli.app import app
from rotorlab.vehicles import load_preset, preset_names

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
LANGUAGES = {"python", "output", "sh", "bash", "text", "yaml", "toml", "json"}
FENCE = re.compile(r"```(\w+)\n(.*?)```", re.S)


def blocks(lang: str):
    for doc in DOCS:
        for k, match in enumerate(FENCE.finditer(doc.read_text(encoding="utf-8"))):
            if match.group(1) == lang:
                yield pytest.param(match.group(2), id=f"{doc.name}-{k}")


# a number: signed, or unsigned and not inside another number (so "..." cannot end in a number's middle)
NUMBER = re.compile(r"(?:[-+]|(?<![\d.]))(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
TOLERANCE = re.compile(r"±\s*([0-9.]+)\s*%")


def python_examples():
    """(code, expected output, relative tolerance) of every python block, the output block required."""
    for doc in DOCS:
        text = doc.read_text(encoding="utf-8")
        matches = list(FENCE.finditer(text))
        for k, match in enumerate(matches):
            if match.group(1) != "python":
                continue
            following = matches[k + 1] if k + 1 < len(matches) else None
            expected, rel = None, 1e-3
            if following is not None and following.group(1) == "output":
                expected = following.group(2)
                stated = TOLERANCE.search(text[match.end():following.start()])
                rel = float(stated.group(1)) / 100 if stated else rel
            yield pytest.param(match.group(2), expected, rel, id=f"{doc.name}-{k}")


def _last_digit(literal: str) -> float:
    """One unit of the last printed digit of a number literal (1e-3 for '0.123', 1e-7 for '1.2e-06')."""
    mantissa, _, exponent = literal.lower().partition("e")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return 10.0 ** (int(exponent or 0) - decimals)


def line_matches(expected: str, actual: str, rel: float) -> bool:
    """``actual`` has the text of ``expected`` (whitespace-insensitive, ``...`` any text) and its numbers
    within max(rel |e|, one unit of e's last digit)."""
    parts, numbers = [], []
    for k, segment in enumerate(expected.strip().split("...")):
        if k:
            parts.append(".*?")
        pos = 0
        for num in NUMBER.finditer(segment):
            parts.append(re.sub(r"\\\s+|\s+", r"\\s*", re.escape(segment[pos:num.start()])))
            parts.append(rf"\s*({NUMBER.pattern})\s*")
            numbers.append(num.group(0))
            pos = num.end()
        parts.append(re.sub(r"\\\s+|\s+", r"\\s*", re.escape(segment[pos:])))
    pattern = re.sub(r"(?:\\s\*)+", r"\\s*", r"\s*" + "".join(parts) + r"\s*")   # no \s*\s*: no backtracking blow-up
    found = re.fullmatch(pattern, actual)
    if not found:
        return False
    for literal, got in zip(numbers, found.groups()):
        e, a = float(literal), float(got)
        if not (math.isfinite(a) and abs(a - e) <= max(rel * abs(e), _last_digit(literal) * 1.000001)):
            return False
    return True


def check_output(expected: str, printed: str, rel: float):
    lines = printed.splitlines()
    i = 0
    for want in (w for w in expected.splitlines() if w.strip()):
        while i < len(lines) and not line_matches(want, lines[i], rel):
            i += 1
        assert i < len(lines), f"expected output line not printed (in order):\n  {want}\nprinted:\n{printed}"
        i += 1


def test_output_matching_is_strict_about_numbers_and_text():
    assert line_matches("hover collective 5.27 deg, residual ...", "hover collective 5.27 deg, residual 3.1e-12", 1e-3)
    assert line_matches("x = 1.2e-05 m", "x = 1.3e-05 m", 1e-3)                    # last printed digit
    assert not line_matches("x = 1.20e-05 m", "x = 1.30e-05 m", 1e-3)
    assert not line_matches("thrust 812.4 N", "thrust 815.0 N", 1e-3)
    assert line_matches("thrust 812.4 N", "thrust 815.0 N", 1e-2)
    assert not line_matches("stable", "unstable", 1e-3)
    assert line_matches("[0.1 0.2]", "[0.1  0.2]", 1e-3) and line_matches("[-5.98 -15.83] ...", "[ -5.98 -15.83 ] x", 1e-3)
    assert line_matches("residual ... 0.98933 0.98933", "residual 8.4e-07 0.9893262002631747 0.9893261946558906", 1e-3)
    assert line_matches("oscillation 0.148+0.779j 1/s", "oscillation 0.148+0.779j 1/s", 1e-3)


@pytest.mark.parametrize("code,expected,rel", list(python_examples()))
def test_python_examples_print_their_documented_output(code, expected, rel, tmp_path, monkeypatch):
    assert expected is not None, "a python example states its expected output in the ```output block after it"
    monkeypatch.chdir(tmp_path)
    (tmp_path / "out").mkdir()
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        # as a script: __name__ is "__main__" (code behind a `if __name__ == "__main__":` guard runs), and
        # compiled without this file's `from __future__ import annotations` (dont_inherit), as a script would be
        exec(compile(code, "<doc example>", "exec", dont_inherit=True), {"__name__": "__main__"})
    check_output(expected, printed.getvalue(), rel)


@pytest.mark.parametrize("script", list(blocks("sh")))
def test_shell_examples_run(script, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "examples").symlink_to(ROOT / "examples")      # commands may name examples/data/... files
    runner = CliRunner()
    for line in script.splitlines():
        line = line.split("#")[0].strip()
        if not line:
            continue
        words = shlex.split(line)
        assert words[0] == "rotorlab", f"shell examples use the rotorlab command: {line}"
        result = runner.invoke(app, words[1:])
        assert result.exit_code == 0, f"{line}\n{result.output}"


def test_every_fenced_block_has_a_known_language():
    """A block in an unknown language (```py, ```console, or none) would be neither run nor checked."""
    opening = re.compile(r"^\s*```(.*)$", re.M)
    bad = []
    for doc in DOCS:
        fences = opening.findall(doc.read_text(encoding="utf-8"))
        for info in fences[0::2]:                       # opening fences; closing ones are bare
            if info.strip() not in LANGUAGES:
                bad.append(f"{doc.relative_to(ROOT)}: ```{info}")
    assert not bad, "fenced blocks must be one of " + ", ".join(sorted(LANGUAGES)) + ":\n" + "\n".join(bad)


@pytest.mark.parametrize("script", list(blocks("bash")))
def test_bash_examples_name_real_commands_options_and_files(script, tmp_path, monkeypatch):
    import typer

    monkeypatch.chdir(tmp_path)
    (tmp_path / "examples").symlink_to(ROOT / "examples")
    root = typer.main.get_command(app)
    targets = set(re.findall(r"^([A-Za-z][\w-]*):", (ROOT / "Makefile").read_text(encoding="utf-8"), re.M))
    for line in script.splitlines():
        line = line.split("#")[0].strip()
        if not line:
            continue
        words = shlex.split(line)
        if words[0] == "rotorlab":
            ctx = typer.Context(root, info_name="rotorlab")
            command = root.get_command(ctx, words[1])
            assert command is not None, f"no command {words[1]!r}: {line}"
            command.make_context(words[1], words[2:], parent=ctx)      # parses options and values; runs nothing
        elif words[0] == "make":
            assert all(w in targets for w in words[1:] if "=" not in w), f"not a Makefile target: {line}"
        elif words[0].endswith("python"):
            assert (ROOT / words[1]).is_file(), f"no such script: {line}"
        else:
            raise AssertionError(f"bash examples are rotorlab, make or python lines: {line}")


@pytest.mark.parametrize("name", preset_names())
def test_every_preset_parameter_has_a_documented_source(name):
    text = (ROOT / "docs" / "presets.md").read_text(encoding="utf-8")
    section = text.split(f"## {name}\n", 1)
    assert len(section) == 2, f"docs/presets.md has no section for {name}"
    body = section[1].split("\n## ", 1)[0]
    for p in load_preset(name).parameters:
        assert f"`{p.name}`" in body, f"{name}: parameter {p.name} has no documented source"
