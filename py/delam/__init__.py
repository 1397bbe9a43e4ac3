"""Delamination of unidirectional CFRP laminates with the discrete element method.

Python front of the YADE plugin that implements the parallel-bond interface
models of Wan, Sheng, McCarthy and Yang (one-bond and seven-bond interfaces).
The C++ classes (``ParallelBondRole``, ``ParallelBondMat``,
``ParallelBondPhys``, ``Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys``,
``Law2_ScGeom_ParallelBondPhys_Brittle``) are loaded by YADE at start and live
in ``yade.wrapper`` like YADE's own classes.
"""

from delam.breaks import break_record, write_break_record  # noqa: F401
from delam.engines import bond_engines, check_engines, fast_bonds  # noqa: F401

__all__ = ["break_record", "write_break_record", "bond_engines", "check_engines", "fast_bonds"]
