"""`cmake --install` puts a package that imports and runs outside the build tree."""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import carom
from conftest import THREE_CUSHION

BUILD = Path(carom.__file__).resolve().parents[2]


@pytest.mark.skipif(not (BUILD / "CMakeCache.txt").exists() or shutil.which("cmake") is None,
                    reason="carom is not imported from a build tree")
def test_installed_package_imports_from_its_site_folder(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", str(BUILD), "--prefix", str(prefix)], check=True, capture_output=True)
    site = subprocess.run([sys.executable, str(Path(__file__).parents[2] / "python" / "site_dir.py"), str(prefix)],
                          check=True, capture_output=True, text=True).stdout.strip()
    assert (Path(site) / "carom" / "__init__.py").exists()
    assert Path(site).is_relative_to(prefix)
    env = dict(os.environ, PYTHONPATH=site)
    code = ("import carom, sys; s = carom.simulate(sys.argv[1]); "
            "assert carom.__file__.startswith(sys.argv[2]), carom.__file__; print(len(s.events))")
    out = subprocess.run([sys.executable, "-c", code, str(THREE_CUSHION), site], env=env, cwd=tmp_path,
                         check=True, capture_output=True, text=True).stdout
    assert int(out) == len(carom.simulate(THREE_CUSHION).events)


def test_the_readme_line_imports_carom():
    # the README's second line after scripts/run.sh, run as written from the source tree
    root = Path(__file__).resolve().parents[2]
    lines = [l for l in (root / "README.md").read_text().splitlines() if l.startswith("PYTHONPATH=build/python ")]
    assert lines, "the README lost its import line"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    if not Path(carom.__file__).resolve().is_relative_to(root / "build" / "python"):
        pytest.skip("carom is not imported from the source tree's build/ (the README's)")
    out = subprocess.run(["bash", "-c", lines[0]], cwd=root, env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "Simulation(" in out.stdout
