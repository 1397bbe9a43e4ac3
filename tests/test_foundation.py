"""The plugin is built against headers that match the YADE binary it runs in."""
import re

import pytest
from yade import O, utils
from yade.wrapper import (AbiProbe, ForceResetter, Ig2_Sphere_Sphere_ScGeom, InteractionLoop,
                          Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys, LatticeBuilder,
                          Law2_ScGeom_ParallelBondPhys_Brittle, NewtonIntegrator,
                          ParallelBondBreakRecord, ParallelBondEngine, ParallelBondMat, ParallelBondPhys,
                          ParallelBondRole)

OUR_CLASSES = [ParallelBondRole, ParallelBondMat, ParallelBondPhys, ParallelBondEngine, ParallelBondBreakRecord,
               Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys,
               Law2_ScGeom_ParallelBondPhys_Brittle, AbiProbe, LatticeBuilder]


def two_bonded_spheres():
    mat = O.materials.append(ParallelBondMat(young=2e9, poisson=0.3, density=1600))
    O.bodies.append(utils.sphere((0, 0, 0), 0.4e-3, material=mat))
    O.bodies.append(utils.sphere((0.79e-3, 0.05e-3, -0.02e-3), 0.4e-3, material=mat))
    role = ParallelBondRole(kn=1e13, ks=4e12)
    probe = AbiProbe(bodyId=1, interactionIds=(0, 1))
    O.engines = [ForceResetter(),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom()],
                                 [Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys(bondRole=role)],
                                 [Law2_ScGeom_ParallelBondPhys_Brittle()]),
                 NewtonIntegrator(damping=0.1), probe]
    utils.createInteraction(0, 1)
    O.bodies[0].state.blockedDOFs = "xyzXYZ"
    O.bodies[1].state.vel = (0.3, -0.2, 0.1)
    O.dt = 3.7e-9
    return probe


def test_cpp_reads_core_fields_exactly_as_python():
    probe = two_bonded_spheres()
    O.run(17, True)
    b = O.bodies[1]
    i = O.interactions[0, 1]
    assert probe.found
    assert probe.dt == O.dt and probe.iter == O.iter - 1 and probe.time == pytest.approx(O.time - O.dt, rel=0, abs=0)
    assert probe.pos == b.state.pos and probe.vel == b.state.vel and probe.mass == b.state.mass
    assert probe.radius == b.shape.radius
    assert probe.penetrationDepth == i.geom.penetrationDepth and probe.normal == i.geom.normal
    assert probe.contactPoint == i.geom.contactPoint
    assert probe.kn == i.phys.kn and probe.ks == i.phys.ks
    assert probe.normalForce == i.phys.normalForce and probe.shearForce == i.phys.shearForce
    assert i.phys.normalForce.norm() > 0 and i.phys.shearForce.norm() > 0


def test_save_and_load_keep_bond_state(tmp_path):
    two_bonded_spheres()
    O.run(9, True)
    before = O.interactions[0, 1].phys.dict()
    path = str(tmp_path / "pair.yade.gz")
    O.save(path)
    O.load(path)
    after = O.interactions[0, 1].phys
    assert isinstance(after, ParallelBondPhys) and after.bonded
    for key in ("kn", "ks", "initialPenetration", "normalForce", "shearForce", "contactKn"):
        assert getattr(after, key) == before[key], key
    assert after.role.kn == 1e13 and after.role.sigmaC == (2 * 1e13 * 643) ** 0.5
    O.saveTmp("pair")
    O.loadTmp("pair")
    assert O.interactions[0, 1].phys.role.ks == 4e12


@pytest.mark.parametrize("cls", OUR_CLASSES, ids=lambda c: c.__name__)
def test_every_class_and_attribute_is_documented_with_a_unit(cls):
    assert len(cls.__doc__ or "") > 80
    own = set(cls().dict()) - set(cls.__base__().dict()) if cls.__base__.__name__ != "Serializable" \
        else set(cls().dict())
    assert own or cls in (ParallelBondMat, LatticeBuilder)
    for method in ("addSpheres", "addBonds", "bond", "clear", "adopt", "countIntact"):
        if hasattr(cls, method):
            assert len(getattr(cls, method).__doc__ or "") > 60, method
    for name in own:
        doc = getattr(cls, name).__doc__ or ""
        assert len(doc.split(":ydefault:")[0].strip()) > 10, f"{cls.__name__}.{name} is not documented"
        if re.search(r":yattrtype:`(bool|std::string|string|shared_ptr<[^`]*>)`", doc):
            continue  # flags, names and references have no unit
        assert re.search(r"\[[^\]]+\]", doc), f"{cls.__name__}.{name} has no unit in its docstring: {doc!r}"
