"""The response catalogue refuses unknown mechanisms and aliases with the registered names."""

import pytest

from flexmech_problems.synthesis.catalog import responses_of


@pytest.mark.parametrize("name", ["nope", "fourbar"])
def test_unknown_mechanisms_and_aliases_are_refused(name):
    with pytest.raises(ValueError) as info:
        responses_of(name)
    assert str(info.value) == f"mechanism must be one of ('slider-crank', 'four-bar', 'six-bar'); got {name!r}"
