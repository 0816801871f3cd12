#!/usr/bin/python3
"""The dynamic inclinometer's err_deg against its real tilt error over time, on three simulator
profiles (random_rests, rotations, vehicle) with a typical ISM330DHCX: `clino simulate --sensor
ism330dhcx`, then `clino fuse --sensor ism330dhcx` (err_deg from the part's figures) and plain
`clino fuse` (the defaults, which do not know the part).

  /usr/bin/python3 python/figures/fig_err_deg_honesty.py [--clino BUILD/clino] [--out docs/figures]

Writes fig_err_deg_honesty.png and prints the RMS figures shown. Needs numpy and matplotlib
(Debian python3-numpy, python3-matplotlib).
"""
import argparse
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PART = "ism330dhcx"
PROFILES = [("random_rests", 300), ("rotations", 120), ("vehicle", 600)]
SETTLE_S = 5.0  # the start from one sample is not scored (as bench/fusion_honesty.cpp)


def read_csv(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def vec(d, prefix, suffix=""):
    return np.stack([d[f"{prefix}x{suffix}"], d[f"{prefix}y{suffix}"], d[f"{prefix}z{suffix}"]], axis=1)


def angle_deg(a, b):
    return np.degrees(np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.sum(a * b, axis=1)))


def rms(x):
    return float(np.sqrt(np.mean(x * x)))


def run(clino, work, profile, duration_s):
    sim = os.path.join(work, profile + ".csv")
    subprocess.run([clino, "simulate", "--sensor", PART, "--profile", profile, "--seed", "1", "--duration",
                    str(duration_s), "-o", sim], check=True)
    with_part = os.path.join(work, profile + ".part.csv")
    plain = os.path.join(work, profile + ".plain.csv")
    subprocess.run([clino, "fuse", sim, "--sensor", PART, "-o", with_part], check=True, stderr=subprocess.DEVNULL)
    subprocess.run([clino, "fuse", sim, "-o", plain], check=True, stderr=subprocess.DEVNULL)
    d, f, g = read_csv(sim), read_csv(with_part), read_csv(plain)
    t = d["time_s"]
    keep = t >= SETTLE_S
    real = angle_deg(vec(d, "true_up_"), vec(f, "up_"))
    return t[keep], real[keep], f["err_deg"][keep], g["err_deg"][keep]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--clino", default=os.path.join(ROOT, "build", "clino"))
    p.add_argument("--out", default=os.path.join(ROOT, "docs", "figures"))
    args = p.parse_args()
    if not os.access(args.clino, os.X_OK):
        sys.exit(f"fig_err_deg_honesty: no clino binary at {args.clino}")
    os.makedirs(args.out, exist_ok=True)
    fig, ax = plt.subplots(len(PROFILES), 1, figsize=(9, 8.5))
    with tempfile.TemporaryDirectory() as work:
        for a, (profile, duration_s) in zip(ax, PROFILES):
            t, real, err, plain = run(args.clino, work, profile, duration_s)
            ratio = rms(real) / rms(err)
            a.plot(t, real, color="C0", lw=0.8, label=f"real tilt error (RMS {rms(real):.2f} deg)")
            a.plot(t, err, color="C1", lw=1.2, label=f"err_deg, --sensor {PART} (RMS {rms(err):.2f} deg)")
            a.plot(t, plain, color="0.55", lw=1.0, ls="--", label=f"err_deg without --sensor (RMS {rms(plain):.2f} deg)")
            a.set_title(f"{profile}: real / predicted RMS = {ratio:.2f}", fontsize=10)
            a.set_ylabel("tilt error (deg)")
            a.set_ylim(0, 1.15 * max(float(np.max(real)), float(np.max(err))))
            a.legend(loc="upper right", fontsize=7)
            print(f"{profile}: real RMS {rms(real):.3f} deg, err_deg RMS {rms(err):.3f} deg (ratio {ratio:.2f}); "
                  f"without --sensor {rms(plain):.3f} deg")
    ax[-1].set_xlabel("time (s)")
    fig.suptitle(f"err_deg against the real error, simulated typical {PART.upper()} (clino fuse --sensor)")
    fig.tight_layout()
    path = os.path.join(args.out, "fig_err_deg_honesty.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(path)


if __name__ == "__main__":
    main()
