"""The documentation site: `mkdocs build --strict` passes (it fails on a broken link or a
missing figure). That the command reference is the parser's help is tests/values/
test_command_reference.py, which runs in process (and so under mutation testing)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_the_site_builds_strictly(tmp_path: Path) -> None:
    mkdocs = Path(sys.executable).with_name("mkdocs")
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    result = subprocess.run(
        [mkdocs, "build", "--strict", "--site-dir", tmp_path / "site"],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    assert (tmp_path / "site" / "figures" / "preview.png").is_file()
    assert "shgen bake" in (tmp_path / "site" / "cli" / "index.html").read_text(encoding="utf-8")


def test_a_missing_figure_fails_the_build(tmp_path: Path) -> None:
    docs = tmp_path / "docs"
    docs.mkdir()
    (docs / "index.md").write_text("# x\n\n![gone](figures/none.png)\n")
    (tmp_path / "mkdocs.yml").write_text("site_name: x\ndocs_dir: docs\nstrict: true\n")
    mkdocs = Path(sys.executable).with_name("mkdocs")
    result = subprocess.run([mkdocs, "build", "--strict"], cwd=tmp_path, capture_output=True, text=True, check=False)
    assert result.returncode != 0 and "figures/none.png" in result.stdout + result.stderr
