"""Every test starts from an empty YADE scene and leaves none behind."""
import pytest
from yade import O


@pytest.fixture(autouse=True)
def fresh_scene():
    O.reset()
    yield
    O.reset()
