"""Paths for the bdflat pytest suite: the source tree (BDFLAT_SOURCE_DIR, else this file's
repository) and the built CLI (BDFLAT_EXE; tests that need it are skipped without it)."""
import os
import pathlib

import pytest

SOURCE = pathlib.Path(os.environ.get("BDFLAT_SOURCE_DIR",
                                     pathlib.Path(__file__).resolve().parents[2]))
DATA = SOURCE / "tests" / "data"


@pytest.fixture
def cli():
    exe = os.environ.get("BDFLAT_EXE")
    if not exe or not os.path.exists(exe):
        pytest.skip("BDFLAT_EXE (the built bdflat CLI) not set")
    return exe


def read_obj_soup(path):
    """V, F of an OBJ without any validation (to hand bad meshes to parametrize)."""
    import numpy as np
    V, F = [], []
    for line in open(path):
        t = line.split()
        if t and t[0] == "v":
            V.append([float(x) for x in t[1:4]])
        elif t and t[0] == "f":
            F.append([int(x.split("/")[0]) - 1 for x in t[1:4]])
    return np.array(V, dtype=float), np.array(F, dtype=np.int32)
