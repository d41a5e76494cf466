"""Shared fixtures: short episodes so that tests see autoresets."""

import pytest

SHORT = ["episode.seconds=0.5"]
"""100 control steps per episode."""


@pytest.fixture
def short() -> list[str]:
    return list(SHORT)
