#!/usr/bin/env python3
"""Sweep the right incision angle alphaR of the symmetric reduction scene and plot the apex
(nipple) height after gravity against it.

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/sweep_alphaR.py
    PYTHONPATH=build/python /usr/bin/python3 docs/examples/sweep_alphaR.py --angles 20 30 40 --out /tmp/sweep.png

Each angle is one sutura.run() with the override {"breast.alphaR": angle}, exactly as
`sutura run scenes/reduction_symmetric.xml --set breast.alphaR=ANGLE` would run it; the apex
height is metrics.json's gravity probe (z of the apex point, m; z is up, 0 at the breast's
centre height). Writes the plot (PNG) and prints a table.
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import sutura

SCENE = pathlib.Path(__file__).resolve().parents[2] / "scenes" / "reduction_symmetric.xml"


def apex_height(angle):
    result = sutura.run(str(SCENE), {"breast.alphaR": angle})
    if not result.converged:
        raise RuntimeError(f"alphaR = {angle}: not converged: {result.not_converged}")
    return result["gravity"].metrics["probes"]["apex"]["position"][2]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--angles", type=float, nargs="+", default=[20, 25, 30, 35, 40, 45],
                        help="alphaR values, degrees (alphaL stays at the scene's 30)")
    parser.add_argument("--out", default="sweep_alphaR.png", help="the plot (PNG)")
    args = parser.parse_args()

    heights = [apex_height(a) for a in args.angles]
    print("alphaR (deg)  apex height after gravity (mm)")
    for a, z in zip(args.angles, heights):
        print(f"{a:12.1f}  {1000 * z:8.3f}")

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(args.angles, [1000 * z for z in heights], "o-")
    ax.set_xlabel("right incision angle alphaR (deg), alphaL = 30 deg")
    ax.set_ylabel("apex height after gravity (mm)")
    ax.set_title("reduction_symmetric: apex height against alphaR")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"plot: {args.out}")


if __name__ == "__main__":
    main()
