import numpy as np
import pytest

import flexmech_problems as fm
from flexmech_problems.synthesis import Target

SC = [50, 350, 2660, 71e9, 1.5, 24]


def test_from_design_holds_every_response_in_si():
    tg = Target.from_design("slider-crank", SC)
    assert set(tg.available) == {"displacement", "velocity", "acceleration"}
    assert tg.responses["slider_velocity"].shape == (121,)
    fb = Target.from_design("four-bar", [285, 100, 250, 250])
    assert fb.responses["coupler_midpoint"].shape == (121, 2)
    with pytest.raises(ValueError, match="not valid"):
        Target.from_design("four-bar", [100, 200, 250, 250])


def test_csv_round_trip(tmp_path):
    for mech, x in (("slider-crank", SC), ("four-bar", [285, 100, 250, 250])):
        tg = Target.from_design(mech, x)
        path = tmp_path / f"{mech}.csv"
        tg.to_csv(path)
        back = Target.from_csv(path)
        assert back.mechanism == mech
        for k, v in tg.responses.items():
            np.testing.assert_array_equal(back.responses[k], v)
        np.testing.assert_array_equal(back.t, tg.t)


def test_csv_units_are_converted(tmp_path):
    t = np.linspace(0, 0.48, 241)
    v = 1.3 * np.sin(26.18 * t)
    p = tmp_path / "mm.csv"
    p.write_text("t [ms],slider_velocity [mm/s]\n" + "\n".join(f"{float(a) * 1e3!r},{float(b) * 1e3!r}" for a, b in zip(t, v)))
    tg = Target.from_csv(p)
    np.testing.assert_allclose(tg.t, t, rtol=1e-12)
    np.testing.assert_allclose(tg.responses["slider_velocity"], v, rtol=1e-12)
    assert tg.available == ("velocity",)
    # resampled onto the paper's grid
    on = tg.on_grid(fm.default_time_grid())["slider_velocity"]
    np.testing.assert_allclose(on, 1.3 * np.sin(26.18 * fm.default_time_grid()), atol=2e-4)


@pytest.mark.parametrize(
    "text,match",
    [
        ("t [s],slider_velocity [km/h]\n0,1\n0.1,2\n0.2,3\n0.3,4\n", "unit 'km/h'; expected one of m/s, mm/s"),
        ("t [s],slider_velocity\n0,1\n0.1,2\n0.2,3\n0.3,4\n", "column 2 header 'slider_velocity' must read 'name \\[unit\\]'"),
        ("t [s],slider_velocity [m/s]\n0,1\n0.1,nan\n0.2,3\n0.3,4\n", "line 3, column 'slider_velocity'.*not finite"),
        ("t [s],slider_velocity [m/s]\n0,1\n0.2,2\n0.1,3\n0.3,4\n", r"increase strictly: sample 2 \(line 4"),
        ("t [s],slider_velocity [m/s]\n0,1\n0.1,2\n", "at least 4 samples"),
        ("t [s],slider_velocity [m/s]\n0,1\n0.1\n0.2,3\n0.3,4\n", "line 3 has 1 values"),
        ("t [s],slider_speed [m/s]\n0,1\n0.1,2\n0.2,3\n0.3,4\n", "do not belong to one mechanism"),
        ("t [s],coupler_midpoint_x [m]\n0,1\n0.1,2\n0.2,3\n0.3,4\n", "needs both columns"),
        ("time [s],slider_velocity [m/s]\n0,1\n0.1,2\n0.2,3\n0.3,4\n", "first column must be the time"),
        ("t [s],slider_velocity [m/s]\n0,1\n0.1,x\n0.2,3\n0.3,4\n", "line 3.*'x' is not a number"),
    ],
)
def test_bad_csv_files_give_clear_errors(tmp_path, text, match):
    p = tmp_path / "bad.csv"
    p.write_text(text)
    with pytest.raises(ValueError, match=match):
        Target.from_csv(p)


def test_missing_file_and_short_span(tmp_path):
    with pytest.raises(FileNotFoundError, match="nope.csv"):  # issue 11: not a ValueError any more
        Target.from_csv(tmp_path / "nope.csv")
    with pytest.raises(ValueError, match="cannot read"):
        Target.from_csv(tmp_path)  # a directory
    t = np.linspace(0, 0.2, 50)
    tg = Target.from_arrays(t, slider_velocity=np.sin(t))
    with pytest.raises(ValueError, match="covers 0 to 0.2 s but the problem's grid needs 0 to 0.48 s"):
        fm.SliderCrankSynthesis("velocity", target=tg)


def test_partial_target_restricts_syntheses():
    t = fm.default_time_grid()
    tg = Target.from_arrays(t, slider_velocity=np.sin(t))
    p = fm.SliderCrankSynthesis("velocity", target=tg)
    assert p.error_names == ("velocity",)
    with pytest.raises(ValueError, match="no data for displacement, acceleration .*provides: velocity"):
        fm.SliderCrankSynthesis("combined", target=tg)


# -- issue 11: CSV encodings, duplicated columns, complex arrays ----------------------------------
def _velocity_csv(t, v):
    return "t [s],slider_velocity [m/s]\n" + "\n".join(f"{float(a)!r},{float(b)!r}" for a, b in zip(t, v))


def test_csv_with_a_byte_order_mark_is_read(tmp_path):
    t = np.linspace(0, 0.48, 121)
    p = tmp_path / "bom.csv"
    p.write_bytes(b"\xef\xbb\xbf" + _velocity_csv(t, np.sin(t)).encode())
    tg = Target.from_csv(p)
    np.testing.assert_allclose(tg.responses["slider_velocity"], np.sin(t))


def test_latin1_bytes_name_the_file(tmp_path):
    p = tmp_path / "latin.csv"
    p.write_bytes("t [s],slider_velocity [m/s]\n0,1 # vélocité\n".encode("latin-1"))
    with pytest.raises(ValueError, match=r"latin.csv: not UTF-8 text \(byte 0xe9"):
        Target.from_csv(p)


def test_duplicated_column_is_refused(tmp_path):
    p = tmp_path / "dup.csv"
    t = np.linspace(0, 0.48, 5)
    p.write_text("t [s],slider_velocity [m/s],slider_velocity [mm/s]\n" + "\n".join(f"{float(a)!r},1,2" for a in t))
    with pytest.raises(ValueError, match=r"dup.csv: column 'slider_velocity' appears twice \(columns 2 and 3\)"):
        Target.from_csv(p)


def test_complex_arrays_and_bad_paths_are_refused():
    t = np.linspace(0, 0.48, 121)
    with pytest.raises(ValueError, match="complex"):
        Target.from_arrays(t, slider_velocity=np.sin(t) + 1j * np.cos(t))
    with pytest.raises(ValueError, match="complex"):
        Target.from_arrays(t + 0j, slider_velocity=np.sin(t))
    with pytest.raises(ValueError, match="complex"):
        Target.from_design("slider-crank", np.array([50, 350, 2660, 71e9, 1.5, 24]) + 0j)
    with pytest.raises(TypeError, match="path"):
        Target.from_csv(None)
def _write(path, header, rows):
    path.write_text(header + "\n" + "\n".join(",".join(repr(float(v)) for v in r) for r in rows) + "\n")
    return path


def test_csv_path_columns_in_mm_are_converted_and_the_source_is_kept(tmp_path):
    # a coupler path in mm and a deflection in mm: both converted to m (times 1e-3)
    t = np.linspace(0.0, 0.48, 9)
    x, y, w = 0.2 + 0.01 * np.cos(t), 0.1 + 0.02 * np.sin(t), 1e-4 * np.sin(3 * t)
    p = _write(tmp_path / "fb.csv", "t [s],coupler_midpoint_x [mm],coupler_midpoint_y [mm],coupler_midpoint_deflection [mm]",
               np.column_stack([t, 1e3 * x, 1e3 * y, 1e3 * w]))
    tg = Target.from_csv(p)
    assert tg.mechanism == "four-bar" and tg.source == str(p)
    np.testing.assert_allclose(tg.responses["coupler_midpoint"], np.column_stack([x, y]), rtol=1e-12)
    np.testing.assert_allclose(tg.responses["coupler_midpoint_deflection"], w, rtol=1e-12)
    assert repr(tg) == (f"Target('four-bar', 9 samples over 0-0.48 s, "
                        f"responses={list(tg.responses)}, source={str(p)!r})")
    arrays = Target.from_arrays(t, slider_velocity=np.sin(t))
    assert arrays.source == "arrays" and arrays.mechanism == "slider-crank"


def test_csv_errors_name_the_file_the_column_and_what_is_allowed(tmp_path):
    rows = np.column_stack([np.linspace(0, 0.48, 5), np.ones(5), np.ones(5)])
    cases = [
        ("t [h],slider_velocity [m/s],slider_acceleration [m/s^2]", r"column 't' has unit 'h'; expected one of s, ms"),
        ("t [s],slider_velocity [km/s],slider_acceleration [m/s^2]",
         r"column 'slider_velocity' has unit 'km/s'; expected one of m/s, mm/s"),
        ("t [s],coupler_midpoint_x [m],coupler_midpoint_y [in]",
         r"column 'coupler_midpoint_y' has unit 'in'; expected one of m, mm"),
        ("time [s],slider_velocity [m/s],slider_acceleration [m/s^2]", r"the first column must be the time 't \[s\]'; got 'time \[s\]'"),
    ]
    for header, match in cases:
        p = _write(tmp_path / "bad.csv", header, rows)
        with pytest.raises(ValueError, match=match) as err:
            Target.from_csv(p)
        assert str(err.value).startswith(f"{p}: "), str(err.value)
    p = tmp_path / "nan.csv"
    p.write_text("t [s],slider_velocity [m/s]\n0.0,1.0\n0.1,abc\n")
    with pytest.raises(ValueError, match=r"line 3, column 'slider_velocity': 'abc' is not a number"):
        Target.from_csv(p)
    p = _write(tmp_path / "sc.csv", "t [s],slider_velocity [m/s],coupler_midpoint_x [m]", rows)
    with pytest.raises(ValueError, match=r"do not belong to one mechanism; allowed: \{'slider-crank': \['rod_midpoint"):
        Target.from_csv(p)
    p = _write(tmp_path / "fb.csv", "t [s],slider_velocity [m/s]", rows[:, :2])
    with pytest.raises(ValueError, match=r"unknown response column 'slider_velocity' for the four-bar; "
                                         r"allowed: \['coupler_midpoint', 'coupler_midpoint_deflection', 'crank_midpoint'"):
        Target.from_csv(p, mechanism="four-bar")
    (tmp_path / "empty.csv").write_text("\n\n")
    with pytest.raises(ValueError, match=r"empty\.csv: the file is empty"):
        Target.from_csv(tmp_path / "empty.csv")
    with pytest.raises(ValueError, match=r"^give at least one response, e\.g\. slider_velocity=array$"):
        Target.from_arrays(np.linspace(0, 1, 5))


def test_a_grid_may_overrun_the_target_by_1e_9_of_its_span_and_no_more():
    # a target over 10-20 s (span 10 s): the tolerance is 1e-8 s at either end, bounds included
    t = np.linspace(10.0, 20.0, 11)
    tg = Target.from_arrays(t, slider_velocity=np.sin(t))
    tol = 1e-9 * (20.0 - 10.0)
    for grid in (np.linspace(10.0, 20.0 + 9.5e-9, 21), np.linspace(10.0 - 9.5e-9, 20.0, 21),
                 np.linspace(10.0 - tol, 20.0 + tol, 21)):
        inside = tg.on_grid(grid)["slider_velocity"]
        assert inside.shape == (21,) and inside[10] == pytest.approx(np.sin(15.0), abs=0.1)
    with pytest.raises(ValueError, match=r"^the target covers 10 to 20 s but the problem's grid needs 10 to 20 s"):
        tg.on_grid(np.linspace(10.0, 20.0 + 2e-8, 21))
    with pytest.raises(ValueError, match="give data over the whole span"):
        tg.on_grid(np.linspace(10.0 - 2e-8, 20.0, 21))
    # a span below 1 s gets the tolerance of 1 s: 1e-9 s
    short = Target.from_arrays(np.linspace(0.0, 0.48, 13), slider_velocity=np.ones(13))
    short.on_grid(np.linspace(0.0, 0.48 + 0.9e-9, 25))
    with pytest.raises(ValueError, match="give data over the whole span"):
        short.on_grid(np.linspace(0.0, 0.48 + 1.5e-9, 25))


def test_a_missing_response_error_lists_what_the_target_provides():
    t = np.linspace(0.0, 0.48, 13)
    tg = Target.from_arrays(t, slider_velocity=np.sin(t), slider_acceleration=np.cos(t))
    with pytest.raises(ValueError, match=r"^the target has no data for displacement \(it provides: velocity, "
                                         r"acceleration\); give those responses or choose a synthesis among: "
                                         r"velocity, acceleration$"):
        tg.require(["velocity", "displacement"])
    tg.require(["acceleration"])  # present: no error


def test_on_grid_interpolates_paths_and_scalars_linearly_unless_the_grid_is_the_same():
    t = np.linspace(0.0, 1.0, 11)
    path = np.column_stack([2.0 * t + 1.0, t**2])
    defl = np.sin(3 * t)
    tg = Target.from_arrays(t, coupler_midpoint=path, coupler_midpoint_deflection=defl)
    fine = np.linspace(0.0, 1.0, 41)
    out = tg.on_grid(fine)
    assert out["coupler_midpoint"].shape == (41, 2)
    np.testing.assert_array_equal(out["coupler_midpoint"][:, 0], np.interp(fine, t, path[:, 0]))
    np.testing.assert_array_equal(out["coupler_midpoint"][:, 1], np.interp(fine, t, path[:, 1]))
    np.testing.assert_allclose(out["coupler_midpoint"][:, 0], 2.0 * fine + 1.0, rtol=1e-14)
    np.testing.assert_array_equal(out["coupler_midpoint_deflection"], np.interp(fine, t, defl))
    # the same number of samples at other times is interpolated too, however close the times
    for shift in (0.05, 1e-6, 5e-9):
        other = t.copy()
        other[1:-1] += shift
        got = tg.on_grid(other)
        np.testing.assert_array_equal(got["coupler_midpoint_deflection"], np.interp(other, t, defl))
        np.testing.assert_array_equal(got["coupler_midpoint"][:, 1], np.interp(other, t, path[:, 1]))
    # within the tolerance (1e-9 s here) the grid is the target's own: its data as they are
    same = tg.on_grid(t + 5e-10)
    np.testing.assert_array_equal(same["coupler_midpoint_deflection"], defl)


def test_from_design_stores_the_design_in_float_and_names_bad_mechanisms():
    tg = Target.from_design("four-bar", [285, 100, 250, 250])
    assert tg.design.dtype == np.float64
    np.testing.assert_array_equal(tg.design, [285.0, 100.0, 250.0, 250.0])
    with pytest.raises(ValueError, match=r"^mechanism must be one of \('slider-crank', 'four-bar', 'six-bar'\); got 'crank'$"):
        Target.from_design("crank", [1, 2, 3, 4])


def test_the_constructor_converts_to_float_and_checks_time_and_responses():
    tg = Target("slider-crank", [0, 1, 2, 3], {"slider_velocity": [1, 2, 3, 4]}, design=[50, 350, 2660, 71, 1, 24])
    assert tg.t.dtype == tg.responses["slider_velocity"].dtype == tg.design.dtype == np.float64
    assert tg.source == "" and tg.model_options == {}
    assert Target.from_arrays([0, 1, 2, 3], slider_velocity=[1, 2, 3, 4]).design is None
    assert Target.from_design("slider-crank", SC).source == "design"
    v = {"slider_velocity": np.zeros(6)}
    cases = [
        (("crank", np.arange(6.0), v), r"^mechanism must be one of \('slider-crank', 'four-bar', 'six-bar'\); got 'crank'$"),
        (("slider-crank", [0, 1, np.nan, 3, np.inf, 5], v),
         r"^the target's time has a non-finite value at sample 2 \(line 4 of a CSV\)$"),
        (("slider-crank", [0.0, 1.0, 2.0, 2.0, 4.0, 5.0], v),
         r"^the target's time must increase strictly: sample 3 \(line 5 of a CSV\) has t = 2 s after 2 s$"),
        (("slider-crank", [0.0, 1.0, 2.0, 3.0, 2.5, 5.0], v), r"sample 4 \(line 6 of a CSV\) has t = 2.5 s after 3 s$"),
        (("slider-crank", np.arange(6.0), {}), r"^the target holds no response$"),
        (("slider-crank", np.arange(6.0), {"coupler_midpoint": np.zeros((6, 2))}),
         r"^unknown response 'coupler_midpoint' for the slider-crank; allowed: \['rod_midpoint_deflection', "
         r"'slider_acceleration', 'slider_velocity'\]$"),
    ]
    for args, match in cases:
        with pytest.raises(ValueError, match=match):
            Target(*args)
    with pytest.raises(ValueError, match=r"^design must be one design vector; got shape \(2, 6\)$"):
        Target.from_design("slider-crank", [SC, SC])


def test_response_shapes_and_non_finite_values_are_reported_by_sample():
    t = np.arange(8.0)
    path = np.zeros((8, 2))
    path[3, 1] = np.nan  # first bad sample: 3 (y only); another at 6
    path[6, 0] = np.inf
    with pytest.raises(ValueError, match=r"^response 'coupler_midpoint' has a non-finite value at sample 3 "
                                         r"\(line 5 of a CSV\)$"):
        Target("four-bar", t, {"coupler_midpoint": path})
    w = np.zeros(8)
    w[[4, 7]] = np.nan
    with pytest.raises(ValueError, match=r"^response 'coupler_midpoint_deflection' has a non-finite value at sample 4 "):
        Target("four-bar", t, {"coupler_midpoint_deflection": w})
    with pytest.raises(ValueError, match=r"^response 'coupler_midpoint' must have shape \(8, 2\) to match t; "
                                         r"got \(8,\)$"):
        Target("four-bar", t, {"coupler_midpoint": np.zeros(8)})
    from flexmech_problems.synthesis import responses_of

    with pytest.raises(ValueError, match=r"^mechanism must be one of \('slider-crank', 'four-bar', 'six-bar'\); got 'crank'$"):
        responses_of("crank")
