"""Test runner: run inside YADE, ``scripts/yade-env yade -n -x tests/run.py [pytest args]``.

Runs pytest on this folder in YADE's own Python, so that tests drive the real
``O`` with the plugin loaded, and exits with pytest's exit code.
"""
import os
import sys

import pytest

here = os.path.dirname(os.path.abspath(sys.argv[0]))  # YADE runs scripts with its own __file__
args = sys.argv[1:] or [here]
sys.exit(int(pytest.main(["-q", "-p", "no:cacheprovider", "-o", "console_output_style=classic"] + args)))
