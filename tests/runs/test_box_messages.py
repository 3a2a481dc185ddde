"""The four-bar box messages print plain margins: never "by -0 mm" (issue 11, item 10)."""

import pytest

from flexmech_problems import get_mechanism

_check_four_bar_box = get_mechanism("four-bar").check_box  # the box check lives in the mechanism's spec


def test_zero_margin_is_not_printed_as_minus_zero():
    # l1 + l2 < l3 + l4 fails by exactly 0 at the box's best corner (l1=200, l2=100, l3=l4=150)
    box = {"l1": (200.0, 300.0), "l2": (100.0, 200.0), "l3": (100.0, 150.0), "l4": (100.0, 150.0)}
    with pytest.raises(Exception) as err:
        _check_four_bar_box(box)
    msg = str(err.value)
    assert "by 0 mm" in msg and "-0 mm" not in msg
