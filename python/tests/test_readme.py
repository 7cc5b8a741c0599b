"""The README's Python example, extracted by tools/readme_block.py and run as written."""
import shutil
import subprocess
import sys

from conftest import DATA, SOURCE


def test_readme_python_example(tmp_path):
    code = subprocess.run([sys.executable, str(SOURCE / "tools" / "readme_block.py"),
                           str(SOURCE / "README.md"), "python-parametrize"],
                          check=True, capture_output=True, text=True).stdout
    (tmp_path / "tests" / "data").mkdir(parents=True)
    for name in ("cube.obj", "cube_Th_hat"):
        shutil.copy(DATA / name, tmp_path / "tests" / "data" / name)
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, check=True,
                         capture_output=True, text=True).stdout
    print(out)
    assert out.startswith("flat")
    assert (tmp_path / "cube_uv.obj").stat().st_size > 0
