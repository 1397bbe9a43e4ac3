"""Delamination of unidirectional CFRP laminates with the discrete element method.

Python front of the YADE plugin that implements the parallel-bond interface models of
L. Wan, Y. Sheng, E.D. McCarthy, D. Yang, "A novel approach for 3D discrete element modelling
the progressive delamination in unidirectional CFRP composites", Engineering Fracture
Mechanics 277 (2023) 108982 (one-bond and seven-bond interfaces). The C++ classes
(``ParallelBondRole``, ``ParallelBondMat``, ``ParallelBondPhys``,
``Ip2_ParallelBondMat_ParallelBondMat_ParallelBondPhys``, ``Law2_ScGeom_ParallelBondPhys_Brittle``,
``ParallelBondEngine``) are loaded by YADE at start and live in ``yade.wrapper`` like YADE's own.

Modules: ``packing`` (the lattice), ``dcb`` and ``els`` (the test scenes), ``engines`` (the engine
list), ``runner`` (running and recording), ``quasistatic`` and ``statics`` (linear statics),
``report`` (against LEFM, summaries, plots), ``lefm`` and ``elastica`` (references), ``vtk``.
"""

import ctypes
import ctypes.util


def _serial_blas():
    """Run the BLAS that numpy and scipy call on one thread. ``yade -j N`` sets OMP_NUM_THREADS,
    which a threaded OpenBLAS also reads: its dot products then sum in an order that depends on N,
    and the statics (``delam.quasistatic``), whose results steer a controlled run
    (``delam.control``), would differ in the last bit between 1 and N threads. The statics are
    sparse; BLAS threads gain them nothing. Returns whether a library took the setting."""
    for name in ("openblas", "openblas64_"):
        path = ctypes.util.find_library(name)
        if not path:
            continue
        try:
            lib = ctypes.CDLL(path)
            getattr(lib, "openblas_set_num_threads" if name == "openblas" else "openblas_set_num_threads64_")(1)
            return True
        except (OSError, AttributeError):
            continue
    return False


_serial_blas()

from delam.breaks import break_record, write_break_record  # noqa: E402,F401
from delam.engines import bond_loop, check_engines, fast_bonds, install  # noqa: E402,F401

__all__ = ["break_record", "write_break_record", "bond_loop", "check_engines", "fast_bonds", "install"]
