"""bdflat.socp.solve in ECOS form: known optima (LP, SOCP, equality, quadratic) and the
infeasibility exit flags with ECOS-normalized certificates."""
import numpy as np
import pytest
import scipy.sparse as sp

from bdflat import socp


def test_lp():
    # min -x1 - x2  s.t. x1 + 2 x2 <= 4, 3 x1 + x2 <= 6, x >= 0  ->  (8/5, 6/5), -14/5
    G = sp.csc_matrix(np.array([[1, 2], [3, 1], [-1, 0], [0, -1]], dtype=float))
    sol = socp.solve(np.array([-1.0, -1.0]), G, np.array([4.0, 6, 0, 0]), {"l": 4, "q": []})
    assert sol["info"]["exitFlag"] == 0
    assert sol["info"]["infostring"] == "Optimal solution found"
    np.testing.assert_allclose(sol["x"], [1.6, 1.2], rtol=1e-7)
    assert sol["info"]["pcost"] == pytest.approx(-2.8, rel=1e-8)
    assert sol["info"]["dcost"] == pytest.approx(-2.8, rel=1e-7)
    assert set(sol) == {"x", "y", "s", "z", "info"}
    assert {"iter", "pres", "dres", "timing"} <= set(sol["info"])


def test_socp_disk():
    # min x0 + x1  s.t. ||(x0 - 1, x1 - 1)|| <= 1  ->  2 - sqrt(2)
    G = sp.csc_matrix(np.array([[0, 0], [-1, 0], [0, -1]], dtype=float))
    sol = socp.solve(np.ones(2), G, np.array([1.0, -1, -1]), {"l": 0, "q": [3]})
    assert sol["info"]["exitFlag"] == 0
    assert sol["info"]["pcost"] == pytest.approx(2 - np.sqrt(2), abs=1e-7)
    np.testing.assert_allclose(sol["x"], 1 - np.sqrt(0.5), atol=1e-6)


def test_socp_with_equality():
    # min ||x||  s.t. a'x = 1  ->  x = a/||a||^2, value 1/||a||; variables (t, x)
    a = np.array([1.0, -2.0, 0.5, 3.0])
    c = np.r_[1.0, np.zeros(4)]
    G = -sp.identity(5, format="csc")
    A = sp.csc_matrix(np.r_[0.0, a][None, :])
    sol = socp.solve(c, G, np.zeros(5), {"l": 0, "q": [5]}, A=A, b=np.array([1.0]))
    assert sol["info"]["exitFlag"] == 0
    assert sol["info"]["pcost"] == pytest.approx(1 / np.linalg.norm(a), rel=1e-7)
    np.testing.assert_allclose(sol["x"][1:], a / (a @ a), atol=1e-7)
    assert sol["y"].shape == (1,)


def test_quadratic_objective():
    # min 1/2 x^2 - x  s.t. x <= 10  ->  x = 1, value -1/2
    sol = socp.solve(np.array([-1.0]), sp.csc_matrix([[1.0]]), np.array([10.0]), {"l": 1},
                     P=sp.csc_matrix([[1.0]]))
    assert sol["info"]["exitFlag"] == 0
    assert sol["x"][0] == pytest.approx(1.0, abs=1e-7)


def test_primal_infeasible():
    # x >= 1 and x <= 0
    G = sp.csc_matrix(np.array([[-1.0], [1.0]]))
    h = np.array([-1.0, 0.0])
    sol = socp.solve(np.array([1.0]), G, h, {"l": 2, "q": []})
    assert sol["info"]["exitFlag"] == 1
    assert sol["info"]["infostring"] == "Primal infeasible"
    z = sol["z"]
    assert h @ z == pytest.approx(-1.0)  # ECOS's normalization
    assert abs(G.T @ z).max() < 1e-7 and z.min() >= -1e-9
    assert np.isnan(sol["x"]).all()


def test_dual_infeasible():
    # min -x  s.t. x >= 0: unbounded below
    c = np.array([-1.0])
    sol = socp.solve(c, sp.csc_matrix([[-1.0]]), np.array([0.0]), {"l": 1, "q": []})
    assert sol["info"]["exitFlag"] == 2
    assert c @ sol["x"] == pytest.approx(-1.0)
    assert np.isnan(sol["z"]).all()


def test_max_iters_and_bad_dims():
    G = sp.csc_matrix(np.array([[0, 0], [-1, 0], [0, -1]], dtype=float))
    sol = socp.solve(np.ones(2), G, np.array([1.0, -1, -1]), {"l": 0, "q": [3]}, max_iters=1)
    assert sol["info"]["exitFlag"] == -1
    with pytest.raises(ValueError, match="dims"):
        socp.solve(np.ones(2), G, np.array([1.0, -1, -1]), {"l": 1, "q": [3]})
    with pytest.raises(ValueError, match="G must be 3 x 2"):
        socp.solve(np.ones(2), G.T, np.array([1.0, -1, -1]), {"l": 0, "q": [3]})
