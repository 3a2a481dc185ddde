"""``python -m flexmech_problems``: simulate the paper's Table I mechanisms and print a summary."""

from __future__ import annotations

import time

import numpy as np

from .mechanics import get_mechanism, simulate_four_bar, simulate_slider_crank

# the Table I designs, from package data through the mechanisms' specs
TABLE_I_SLIDER_CRANK = get_mechanism("slider-crank").reference_design().tolist()
TABLE_I_FOUR_BAR = get_mechanism("four-bar").reference_design().tolist()


def main() -> None:
    t0 = time.perf_counter()
    sc = simulate_slider_crank(TABLE_I_SLIDER_CRANK)
    fb = simulate_four_bar(TABLE_I_FOUR_BAR)
    elapsed = time.perf_counter() - t0
    print("Flexible slider-crank, Table I (l2=50 mm, l3=350 mm, h x a = 1.5 x 24 mm, Al):")
    print(f"  peak slider velocity       {np.abs(sc['slider_velocity']).max():9.4f} m/s")
    print(f"  peak slider acceleration   {np.abs(sc['slider_acceleration']).max():9.3f} m/s^2")
    print(f"  peak midpoint deflection   {np.abs(sc['rod_midpoint_deflection']).max() * 1e3:9.4f} mm")
    print(f"  rod bending modes (Hz)     {np.array2string(sc['bending_frequencies'], precision=1)}")
    print(f"  axial/slider modes (Hz)    {np.array2string(sc['axial_frequencies'], precision=1)}")
    print("Flexible four-bar, Table I (285/100/250/250 mm):")
    for link in ("coupler", "follower"):
        d = np.abs(fb[f"{link}_midpoint_deflection"]).max() * 1e3
        print(f"  peak {link} deflection  {d:9.4f} mm   bending modes (Hz) "
              f"{np.array2string(fb[f'{link}_bending_frequencies'], precision=1)}")
    print(f"(both simulated in {elapsed:.2f} s, including one-off compilation)")


if __name__ == "__main__":
    main()
