"""What Target.from_csv says when it cannot read a file: the exception type, its attributes and
the hint in its message (the user-facing contract of issue 11's messages)."""

import csv
import errno
import os

import pytest

from flexmech_problems.synthesis import Target

GOOD = "t [s],slider_velocity [m/s]\n0,1\n0.004,2\n0.008,1.5\n0.012,1.2\n0.016,0.9\n"


class _PathLike:
    def __init__(self, path):
        self._path = path

    def __fspath__(self):
        return os.fspath(self._path)


def test_any_os_pathlike_is_a_path(tmp_path):
    p = tmp_path / "t.csv"
    p.write_text(GOOD, encoding="utf-8")
    tg = Target.from_csv(_PathLike(p), mechanism="slider-crank")
    assert tg.available == ("velocity",)


@pytest.mark.parametrize("value, name", [(3, "int"), (2.5, "float"), (["a.csv"], "list")])
def test_a_non_path_is_a_type_error_naming_its_type(value, name):
    with pytest.raises(TypeError, match=rf"path must be a file path \(str or os.PathLike\); got {name}$"):
        Target.from_csv(value)


def test_a_missing_file_is_a_file_not_found_error_with_errno_and_filename(tmp_path):
    missing = tmp_path / "nope.csv"
    with pytest.raises(FileNotFoundError) as info:
        Target.from_csv(missing)
    err = info.value
    assert err.errno == errno.ENOENT
    assert err.filename == str(missing)
    assert err.strerror == f"target file {missing} does not exist"


def test_an_unreadable_path_names_the_os_reason(tmp_path):
    with pytest.raises(ValueError) as info:
        Target.from_csv(tmp_path)  # a directory
    msg = str(info.value)
    assert msg.startswith(f"cannot read target file {tmp_path}: ")
    reason = msg.rpartition(": ")[2]
    assert reason == os.strerror(errno.EISDIR)  # the OS's words, not the exception's repr


def test_a_byte_order_mark_is_dropped_and_other_encodings_get_a_hint(tmp_path):
    p = tmp_path / "bom.csv"
    p.write_bytes(b"\xef\xbb\xbf" + GOOD.encode())
    assert Target.from_csv(p, mechanism="slider-crank").available == ("velocity",)
    q = tmp_path / "latin.csv"
    q.write_bytes(GOOD.encode() + "\u00e9".encode("latin-1"))
    with pytest.raises(ValueError) as info:
        Target.from_csv(q)
    assert str(info.value).endswith("save the file as UTF-8 (CSV UTF-8 in a spreadsheet)")
    assert f"{q}: not UTF-8 text (byte 0xe9 at offset" in str(info.value)


def test_a_field_beyond_the_csv_limit_names_the_file_and_the_csv_error(tmp_path):
    p = tmp_path / "huge.csv"
    p.write_text("t [s],slider_velocity [m/s]\n0," + "1" * (csv.field_size_limit() + 10) + "\n", encoding="utf-8")
    with pytest.raises(ValueError) as info:
        Target.from_csv(p)
    msg = str(info.value)
    assert msg.startswith(f"{p}: not a readable CSV file (")
    assert "field larger than field limit" in msg


def test_a_column_given_twice_is_refused_with_both_positions(tmp_path):
    p = tmp_path / "twice.csv"
    p.write_text("t [s],slider_velocity [m/s],slider_velocity [m/s]\n0,1,1\n", encoding="utf-8")
    with pytest.raises(ValueError) as info:
        Target.from_csv(p)
    assert str(info.value) == f"{p}: column 'slider_velocity' appears twice (columns 2 and 3); keep one"


@pytest.mark.parametrize("design, why", [([50, 350, "x", 71e9, 1.5, 24], "a numeric array; got dtype <U"),
                                         ([50, 350, 2660 + 1j, 71e9, 1.5, 24], "real; got a complex array")])
def test_a_bad_reference_design_is_named_design(design, why):
    with pytest.raises(ValueError, match=rf"^design must be {why}"):
        Target.from_design("slider-crank", design)


def test_target_arrays_that_are_not_real_numbers_are_named():
    t = [0.0, 0.004, 0.008, 0.012, 0.016]
    v = [1.0, 2.0, 1.5, 1.2, 0.9]
    with pytest.raises(ValueError, match=r"^t must be a numeric array; got dtype <U"):
        Target("slider-crank", ["0", "a", "b", "c", "d"], {"slider_velocity": v})
    with pytest.raises(ValueError, match=r"^slider_velocity must be real; got a complex array"):
        Target("slider-crank", t, {"slider_velocity": [1 + 1j] * 5})
    with pytest.raises(ValueError, match=r"^design must be a numeric array; got ragged or mixed data"):
        Target("slider-crank", t, {"slider_velocity": v}, design=[[1, 2], [3]])
