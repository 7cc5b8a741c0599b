"""bdflat.parametrize and the readers/writer: the CLI's bytes, its messages, the hooks."""
import os
import signal
import subprocess
import threading

import numpy as np
import pytest

import bdflat
from conftest import DATA, read_obj_soup


def cube():
    V, F, _, _ = bdflat.read_mesh(DATA / "cube.obj")
    return V, F, bdflat.read_cones(DATA / "cube_Th_hat", V, F)


def test_result_is_byte_identical_to_the_cli(tmp_path, cli):
    cli_out = tmp_path / "cli.obj"
    subprocess.run([cli, "param", str(DATA / "cube.obj"), "--cones", str(DATA / "cube_Th_hat"),
                    "-o", str(cli_out), "--quiet"], check=True)
    V, F, theta = cube()
    r = bdflat.parametrize(V, F, theta)
    assert r.status == "flat", r.message
    assert r.report["status"] == "flat"
    py_out = tmp_path / "py.obj"
    bdflat.write_uv_obj(py_out, V, F, r.uv, r.fuv)
    assert py_out.read_bytes() == cli_out.read_bytes()
    assert r.uv.shape[1] == 2 and r.fuv.shape == F.shape
    assert r.sqrt_tau.shape == (len(F),) and r.k.shape == (len(F),)
    assert r.sqrt_tau.max() == pytest.approx(r.distortion["sqrt_tau"]["max"], rel=1e-12)
    assert r.flips == 0 and r.num_cones == 8
    assert np.array_equal(r.final_targets, theta)  # no free vertex: the targets as given


def test_free_corners_get_their_angles_from_the_optimization():
    V, F, theta = cube()
    corners = np.abs(theta - 2 * np.pi) > 1e-9
    free = theta.copy()
    free[corners] = np.nan
    r = bdflat.parametrize(V, F, free)
    assert r.status == "flat", r.message
    assert r.num_cones == 8
    assert np.sum(2 * np.pi - r.final_targets[corners]) == pytest.approx(4 * np.pi, rel=1e-9)
    assert np.array_equal(r.final_targets[~corners], theta[~corners])


def test_auto_cones_match_the_cli(tmp_path, cli):
    mesh = DATA / "cube_grid.obj"
    cli_out = tmp_path / "cli.obj"
    subprocess.run([cli, "param", str(mesh), "--auto-cones", "-o", str(cli_out), "--quiet"],
                   check=True)
    V, F = bdflat.read_mesh(mesh)[:2]
    r = bdflat.parametrize(V, F, auto_cones=True)
    assert r.status == "flat", r.message
    assert len(r.placed_cones) >= 3 and r.report["cone_placement"]["angles"] == "optimized"
    total = sum(2 * np.pi - final for _, _, final in r.placed_cones)
    assert total == pytest.approx(4 * np.pi, rel=1e-9)
    py_out = tmp_path / "py.obj"
    bdflat.write_uv_obj(py_out, V, F, r.uv, r.fuv)
    assert py_out.read_bytes() == cli_out.read_bytes()
    with pytest.raises(ValueError, match="cone_angles"):
        bdflat.parametrize(V, F, auto_cones=True, cone_angles="free")


def test_cone_prune_matches_the_cli(tmp_path, cli):
    mesh = DATA / "cube_grid.obj"
    cli_out = tmp_path / "cli.obj"
    subprocess.run([cli, "param", str(mesh), "--auto-cones", "--cone-prune", "-o", str(cli_out),
                    "--quiet"], check=True)
    V, F = bdflat.read_mesh(mesh)[:2]
    r = bdflat.parametrize(V, F, auto_cones=True, cone_prune=True)
    assert r.status == "flat", r.message
    pruning = r.report["cone_placement"]["pruning"]
    assert pruning["stop"] == "done" and len(pruning["rounds"]) >= 2
    assert len(r.placed_cones) == r.report["cone_placement"]["num_cones"]
    py_out = tmp_path / "py.obj"
    bdflat.write_uv_obj(py_out, V, F, r.uv, r.fuv)
    assert py_out.read_bytes() == cli_out.read_bytes()
    with pytest.raises(ValueError, match="prune"):
        bdflat.parametrize(V, F, auto_cones=True, cone_prune=True, cone_angles="placed")


def cli_error(cli, tmp_path, mesh):
    p = subprocess.run([cli, "param", str(mesh), "-o", str(tmp_path / "x.obj"), "--quiet"],
                       capture_output=True, text=True)
    assert p.returncode != 0
    return p.stderr


@pytest.mark.parametrize("name", ["nonmanifold_edge.obj", "moebius.obj", "nan_coordinate.obj",
                                  "inconsistent_orientation.obj", "index_out_of_range.obj"])
def test_bad_mesh_raises_value_error_with_the_cli_message(tmp_path, cli, name):
    path = DATA / "bad" / name
    with pytest.raises(ValueError) as e:
        bdflat.read_mesh(path)
    assert str(e.value) in cli_error(cli, tmp_path, path)
    if name in ("index_out_of_range.obj", "nan_coordinate.obj"):
        return  # the OBJ reader's own checks (1-based, with the token); in memory: the next test
    V, F = read_obj_soup(path)
    with pytest.raises(ValueError) as e:
        bdflat.parametrize(V, F)
    # In memory there is no file: the CLI's message without its "path:line: " prefix.
    assert str(e.value) in cli_error(cli, tmp_path, path)


def test_bad_arrays_raise_value_error():
    V, F, theta = cube()
    with pytest.raises(ValueError, match=r"^V must have 3 columns \(got 2\)$"):
        bdflat.parametrize(V[:, :2], F)
    bad = F.copy()
    bad[3, 1] = 1000
    with pytest.raises(ValueError, match="vertex index 1000 out of range"):
        bdflat.parametrize(V, bad)
    W = V.copy()
    W[5, 2] = np.nan
    with pytest.raises(ValueError, match="vertex 5 has a non-finite coordinate"):
        bdflat.parametrize(W, F)
    with pytest.raises(ValueError, match="Gauss-Bonnet violated on component 0"):
        bdflat.parametrize(V, F, np.full(len(V), 2 * np.pi))
    with pytest.raises(ValueError, match="no flat metric without cones"):
        bdflat.parametrize(V, F)  # a closed genus-0 mesh without cones
    with pytest.raises(ValueError, match="max_k must be > 1"):
        bdflat.parametrize(V, F, theta, max_k=1.0)
    with pytest.raises(ValueError, match="variant must be v1, v2, v3, v4 or v5"):
        bdflat.parametrize(V, F, theta, variant="v9")
    with pytest.raises(OSError):
        bdflat.read_mesh(DATA / "no_such_file.obj")


def test_progress_is_called_and_false_stops_not_flat():
    V, F, theta = cube()
    seen = []
    r = bdflat.parametrize(V, F, theta, progress=lambda rec: seen.append(rec))
    assert r.status == "flat" and len(seen) == len(r.history) and seen[0]["iteration"] == 1
    kinds = [h["kind"] for h in r.history]  # the cube: SCP steps, then a finisher
    assert kinds[0] == "scp" and kinds[-1] in {"cetm", "least_change"}
    assert set(kinds) <= {"scp", "endgame", "cetm", "least_change"}
    r = bdflat.parametrize(V, F, theta, progress=lambda rec: False)
    assert r.status == "not_flat"
    assert r.stop_reason == "stopped" and len(r.history) == 1


def test_exception_in_progress_propagates():
    V, F, theta = cube()

    def boom(rec):
        raise RuntimeError("from the callable")

    with pytest.raises(RuntimeError, match="from the callable"):
        bdflat.parametrize(V, F, theta, progress=boom)


def test_gil_released_while_solving():
    V, F, theta = cube()  # 16 iterations, ~40 ms
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(1)
            stop.wait(0.0005)

    t = threading.Thread(target=ticker)
    t.start()
    r = bdflat.parametrize(V, F, theta)
    stop.set()
    t.join()
    assert r.status == "flat"
    assert len(ticks) > 5  # the ticker ran while parametrize was solving


def test_ctrl_c_raises_keyboard_interrupt():
    V, F, theta = cube()
    first = threading.Event()
    seen = []

    def progress(rec):
        seen.append(rec)
        first.set()  # returns at once: the run goes back to C++ with the GIL released

    def interrupt():
        first.wait()
        os.kill(os.getpid(), signal.SIGINT)

    t = threading.Thread(target=interrupt)
    t.start()
    with pytest.raises(KeyboardInterrupt):
        bdflat.parametrize(V, F, theta, progress=progress)
    t.join()
    assert 1 <= len(seen) < 16  # stopped before the end (16 records uninterrupted)
