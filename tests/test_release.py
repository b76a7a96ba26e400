"""A release a user can install: one version, the schemas inside the wheel, ``schema NAME``.

The slow test builds the wheel from a copy of the sources, installs it into a fresh virtual
environment that reuses the running interpreter's installed dependencies (a ``.pth`` file, no
network), runs the installed ``friwalk-verify check --json`` outside the checkout and validates
its output against the schema the *installed* package prints.
"""

from __future__ import annotations

import json
import re
import shutil
import site
import subprocess
import sys
import sysconfig
import venv
from pathlib import Path

import jsonschema
import pytest

import friwalk_verify
from friwalk_verify import cli
from friwalk_verify.outcomes import EXIT_INPUT_ERROR, SCHEMA_NAMES, json_schema

ROOT = Path(__file__).resolve().parent.parent


def test_the_version_is_written_once_and_the_changelog_has_it() -> None:
    import tomllib

    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    assert "version" not in pyproject["project"]  # not a second copy
    assert "version" in pyproject["project"]["dynamic"]
    assert pyproject["tool"]["setuptools"]["dynamic"]["version"] == {
        "attr": "friwalk_verify.__version__"}
    assert re.fullmatch(r"\d+\.\d+\.\d+", friwalk_verify.__version__)
    changelog = (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")
    first = re.search(r"^## \[?(\d+\.\d+\.\d+)", changelog, re.M)
    assert first is not None and first.group(1) == friwalk_verify.__version__


@pytest.mark.parametrize("name", SCHEMA_NAMES)
def test_schema_prints_the_shipped_schema(name: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["schema", name]) == 0
    out = capsys.readouterr().out
    assert out == json_schema(name)
    schema = json.loads(out)
    jsonschema.validators.validator_for(schema).check_schema(schema)
    assert schema["$id"].endswith(f"/{name}.json")


def test_schema_refuses_an_unknown_name_with_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        cli.main(["schema", "chek"])
    assert exc.value.code == EXIT_INPUT_ERROR
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "invalid choice: 'chek'" in err and "'check'" in err
    with pytest.raises(ValueError, match="expected one of check, ci, design, robustness, simulate"):
        json_schema("../pyproject")


def test_schema_help_lists_the_names_and_exit_statuses(
    capsys: pytest.CaptureFixture[str],
) -> None:
    with pytest.raises(SystemExit):
        cli.main(["schema", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "schema names: check, ci, design, robustness, simulate" in out
    assert "exit status: 0 printed, 2 input error" in out


def test_the_ci_snippets_pin_a_commit_not_an_unpublished_tag() -> None:
    pins = []
    for path in [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]:
        for ref in re.findall(r"friwalk-verify\.git@([^\"'\s]+)|friwalk-verify@([^\"'\s]+)",
                              path.read_text(encoding="utf-8")):
            pins.append((path.name, "".join(ref)))
    assert pins, "no install snippet found"
    for where, ref in pins:
        assert re.fullmatch(r"[0-9a-f]{40}", ref), f"{where}: pin {ref!r} is not a commit"
        if (ROOT / ".git").exists() and shutil.which("git"):
            shallow = subprocess.run(["git", "rev-parse", "--is-shallow-repository"], cwd=ROOT,
                                     capture_output=True, text=True).stdout.strip()
            if shallow == "false":
                found = subprocess.run(["git", "cat-file", "-e", f"{ref}^{{commit}}"], cwd=ROOT)
                assert found.returncode == 0, f"{where}: commit {ref} is not in the history"


def test_make_demo_and_the_readme_say_how_to_run_the_cli() -> None:
    makefile = (ROOT / "Makefile").read_text(encoding="utf-8")
    assert re.search(r"^VENV\s*\?=\s*\.venv$", makefile, re.M)
    demo = makefile.split("\ndemo:")[1].split("\n\n")[0]  # the recipe, up to a blank line
    assert ". $(VENV)/bin/activate" in demo.splitlines()[-1]  # its last line
    assert ". .venv/bin/activate" in (ROOT / "README.md").read_text(encoding="utf-8")


def _dependency_dirs() -> list[str]:
    """The running interpreter's site directories (where the dependencies are installed)."""
    dirs = [*site.getsitepackages(), sysconfig.get_paths()["purelib"]]
    dirs += [p for p in sys.path if p.endswith("site-packages")]
    return list(dict.fromkeys(d for d in dirs if Path(d).is_dir()))


@pytest.mark.slow
def test_the_wheel_installs_and_its_check_output_fits_its_own_schema(tmp_path: Path) -> None:
    src = tmp_path / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, src / name)
    shutil.copytree(ROOT / "friwalk_verify", src / "friwalk_verify",
                    ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    dist = tmp_path / "dist"
    # build isolation: the build backend pinned in [build-system] (a local index suffices)
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(dist),
                    str(src)], check=True, timeout=300)
    (wheel,) = dist.glob("friwalk_verify-*.whl")
    assert wheel.name.startswith(f"friwalk_verify-{friwalk_verify.__version__}-")
    import zipfile

    shipped = {n for n in zipfile.ZipFile(wheel).namelist() if n.endswith(".json")}
    assert shipped == {f"friwalk_verify/schemas/{n}.json" for n in SCHEMA_NAMES}
    # the prose catalogues of the obligations (derivations.prose), read by `derive`
    catalogues = {n for n in zipfile.ZipFile(wheel).namelist() if n.endswith(".toml")}
    assert catalogues == {p.relative_to(ROOT).as_posix()
                          for p in (ROOT / "friwalk_verify").rglob("statements/*.toml")}
    assert len(catalogues) == 8

    env_dir = tmp_path / "venv"
    venv.EnvBuilder(with_pip=False).create(env_dir)
    py = env_dir / "bin" / "python"
    purelib = subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()"
                              "['purelib'])"], capture_output=True, text=True, check=True)
    # the dependencies of the running interpreter, appended after the venv's own site-packages
    Path(purelib.stdout.strip(), "_deps.pth").write_text("\n".join(_dependency_dirs()) + "\n")
    subprocess.run([str(py), "-m", "pip", "install", "--no-deps", "-q", str(wheel)],
                   check=True, timeout=300)

    work = tmp_path / "elsewhere"  # not the checkout: nothing of it on sys.path
    work.mkdir()
    where = subprocess.run([str(py), "-c", "import friwalk_verify, importlib.metadata as m;"
                            "print(friwalk_verify.__file__); print(m.version('friwalk-verify'))"],
                           cwd=work, capture_output=True, text=True, check=True).stdout.split()
    assert Path(where[0]).is_relative_to(env_dir), where  # the wheel's copy, not the checkout's
    assert where[1] == friwalk_verify.__version__  # the metadata read the one version
    loaded = subprocess.run([str(py), "-c", "from friwalk_verify.derivations.prose import prose;"
                             "print(prose('h-closed-loop', 'friwalk_verify.certify.closed_loop')"
                             ".fields['label'])"], cwd=work, capture_output=True, text=True)
    assert loaded.stdout.strip() == "th:StabProof", loaded.stderr  # a catalogue read from the wheel

    exe = str(env_dir / "bin" / "friwalk-verify")
    run = subprocess.run([exe, "check", "pi/2*tanh(l)", "--json", "--sample", "8"], cwd=work,
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    report = json.loads(run.stdout)
    assert report["verdict"] == "verified"
    schema = subprocess.run([exe, "schema", "check"], cwd=work, capture_output=True, text=True,
                            check=True).stdout
    jsonschema.validate(report, json.loads(schema))
    version = subprocess.run([exe, "--version"], cwd=work, capture_output=True, text=True)
    assert version.stdout.strip() == f"friwalk-verify {friwalk_verify.__version__}"
