"""The documentation a user reads in YADE: links that resolve, units on every number attribute,
and the paper cited in full where the method is described."""
import glob
import os
import re

import pytest
import yade
from yade import wrapper

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HEADERS = sorted(glob.glob(os.path.join(ROOT, "pkg", "*.hpp")))
PLUGIN_CLASSES = sorted({os.path.basename(h)[:-4] for h in HEADERS})
#: The reference of the method, as it must appear in the README, doc/ and the C++ class docs.
PAPER = ("A novel approach for 3D discrete element modelling the progressive delamination in "
         "unidirectional CFRP composites")
JOURNAL = "Engineering Fracture Mechanics 277 (2023) 108982"


def yref_targets():
    """(header, target) of every :yref:`text<target>` or :yref:`target` in the plugin's headers."""
    out = []
    for path in HEADERS:
        for ref in re.findall(r":yref:`([^`]*)`", open(path, encoding="utf-8").read()):
            out.append((os.path.basename(path), ref.split("<")[-1].rstrip(">")))
    return out


def resolve(target):
    """The object a YADE-style reference names: ``Class``, ``Class.attribute`` or ``yade.module.name``."""
    if target.startswith("yade."):
        import importlib
        module, name = target.rsplit(".", 1)
        return getattr(importlib.import_module(module), name)
    cls_name, _, attr = target.partition(".")
    cls = getattr(wrapper, cls_name)
    return getattr(cls, attr) if attr else cls


@pytest.mark.parametrize("header,target", yref_targets(), ids=lambda v: str(v))
def test_every_yref_link_resolves(header, target):
    try:
        resolve(target)
    except AttributeError as err:
        pytest.fail(f"{header}: :yref:`{target}` names nothing ({err})")


def test_every_number_attribute_of_the_plugin_states_its_unit():
    """Each Real or integer attribute a user sees has a unit in brackets in its docstring ([-] for a pure number)."""
    missing = []
    for path in HEADERS:
        text = open(path, encoding="utf-8").read()
        for kind, name, flags, doc in re.findall(
                r"\(\((Real|int|long|double|Vector3r),\s*(\w+),([^\"]*)\"((?:[^\"\\]|\\.)*)\"", text):
            if "hidden" not in flags and not re.search(r"\[[^\]]+\]", doc):
                missing.append(f"{os.path.basename(path)}: {name}")
    assert not missing, missing


def test_the_paper_is_cited_in_full():
    """Authors, title, journal and year in the README, in doc/ and in the C++ class docs."""
    readme = open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    results = open(os.path.join(ROOT, "doc", "results.md"), encoding="utf-8").read()
    for text in (readme, results, wrapper.Law2_ScGeom_ParallelBondPhys_Brittle.__doc__,
                 wrapper.ParallelBondRole.__doc__, wrapper.ParallelBondEngine.__doc__):
        flat = " ".join(text.split())
        assert PAPER in flat and JOURNAL in flat and "Wan" in flat and "McCarthy" in flat, flat[:200]


def test_plugin_classes_are_yade_classes():
    """Each header names one class, registered in YADE under that name."""
    for name in PLUGIN_CLASSES:
        assert hasattr(wrapper, name), name
    assert yade.__name__ == "yade"
