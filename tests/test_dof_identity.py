"""DOF identity as a value: a (point, direction) or (node, component) reference is
turned into a global index, and a global index back into a reference or a label, by the
DOF map alone (crankfe.core.model.dofmap); the result file records that map.

The reference is the model's own construction: on the installed I4 the engine block is
added after the webs' generalised nodes (crankfe.core.model.installation runs after
crankfe.core.model.placement), so its DOF are the last six but its node is not the
(n_dof − 6)/6-th — the case where ``divmod(dof, 6)`` named a node that does not exist.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import h5py
import numpy as np
import pytest
from _crankfe_io_fakes import fake_result

from crankfe.core.dynamics.frf import dof_index, dof_label
from crankfe.core.model.build import build_model
from crankfe.core.model.dofmap import COMPONENTS, DofRef, PointDof
from crankfe.core.model.model import FEModel
from crankfe.io import results as res
from crankfe.io.case import Case, load_case
from crankfe.io.results import file_dofmap

CASES = Path(__file__).resolve().parent.parent / "cases"


@pytest.fixture(scope="module")
def installed() -> tuple[Case, FEModel]:
    case = load_case(CASES / "i4_installed.yaml")
    return case, build_model(case.crankshaft, case.supports, case.mesh, case.points,
                             condense=False)  # fmt: skip


def test_block_dofs_are_labelled_block_not_a_node_beyond_the_model(installed) -> None:
    """The block's six DOF (the last six of the vector) are "block:ux" … "block:rz", and
    "block:ux" resolves to them; every "node n" label names a node that exists."""
    _, model = installed
    block = model.point("block").node
    last = range(model.n_dof - 6, model.n_dof)
    assert [dof_label(model, d) for d in last] == [f"block:{c}" for c in COMPONENTS]
    assert dof_index(model, "block", "ux") == model.n_dof - 6
    assert model.dofmap.ref(model.n_dof - 6) == DofRef(block, 0)
    assert (model.n_dof - 6) // 6 != block  # the old divmod would have named another node
    numbered = [int(lab.split(":")[0][5:]) for lab in model.dofmap.labels(range(model.n_dof))
                if lab.startswith("node ") and ":" in lab]  # fmt: skip
    assert max(numbered) < model.n_nodes


def test_every_dof_has_one_label_and_its_reference_resolves_back(installed) -> None:
    """index(ref(d)) = d for every DOF; the labels are all distinct (named points,
    "node n", "web3 mode k", "node n section shape k"), so each names one DOF."""
    _, model = installed
    dm = model.dofmap
    assert [dm.index(dm.ref(d)) for d in range(dm.n_dof)] == list(range(dm.n_dof))
    labels = dm.labels(range(dm.n_dof))
    assert len(set(labels)) == dm.n_dof
    web3 = next(se for se in model.superelements if se.name == "web3")
    mode_node = web3.nodes[-1]  # a web's modal amplitudes: its last node (placement)
    assert dm.label(dm.dof(mode_node, 1)) == "web3 mode 2"


def test_point_dof_value() -> None:
    """A reference is a value: "x" means ux, str() is its label and parse() reads it."""
    assert PointDof("J2", "y") == PointDof("J2", "uy") == PointDof.parse("J2:uy")
    assert str(PointDof("nose", "rz")) == "nose:rz"
    with pytest.raises(KeyError):
        PointDof("J2", "w")


def test_mode_shape_reads_back_through_the_file_map(tmp_path: Path, installed) -> None:
    """A shape whose entry at (node n, component k) is 1000 n + k, written to /modal/shapes
    and read back with /model's dof_start, dof_size and node_kind (the way
    docs/results-format.md gives), returns 1000 n + k at every node and component."""
    case, model = installed
    dm = model.dofmap
    code = np.array([1000.0 * r.node + r.component for r in map(dm.ref, range(dm.n_dof))])
    result = replace(fake_result(1), shapes=code[:, None], rigid_shapes=code[:, None])
    path = tmp_path / "m.h5"
    res.write_modal_h5(path, case, model, result)
    with h5py.File(path, "r") as f:
        g = f["model"]
        start, size = g["dof_start"][()], g["dof_size"][()]
        kind = g["node_kind"].asstr()[()]
        shape = f["modal/shapes"][()][:, 0]
        read = file_dofmap(g)
    assert list(kind) == list(dm.kinds()) and kind[model.point("block").node] == "displacement"
    assert set(kind[list(model.generalised_nodes)]) == {"generalised"}
    for n in range(model.n_nodes):
        np.testing.assert_array_equal(shape[start[n] : start[n] + size[n]],
                                      1000.0 * n + np.arange(size[n]))  # fmt: skip
    assert read.index(DofRef(model.point("block").node, 0)) == dm.n_dof - 6
    assert np.array_equal(read.generalised, dm.generalised)
