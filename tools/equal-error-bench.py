#!/usr/bin/env python3
"""Equal-error speedup of `auto` (and any other runs) over the best uniform method.

Renders, in one run on this machine: a converged reference; the uniform method at a ladder of
ray counts; then each run. For each run it prints its time, rays, relMSE against the reference,
the stats' estimated relMSE, and the time (and rays) the uniform ladder needs for the same
relMSE, interpolated log-log between its rungs ("~": extrapolated along the last rung pair's
slope, past the ladder's end). Speedup = uniform's time at equal error / the run's time.

  tools/equal-error-bench.py --scene builtin:fig5 --effect shadows --uniform uniform \\
      --run "--shadows auto --shadow-rays 1024 --target-error 1e-4" ...
"""
import argparse
import json
import math
import os
import subprocess
import sys

RAYS_FLAG = {"aa": "--aa-rays", "shadows": "--shadow-rays", "glossy": "--glossy-rays",
             "motion": "--motion-rays", "dof": "--dof-rays"}


def render(cli, scene, flags, out, name, seed):
    exr = os.path.join(out, name + ".exr")
    stats = os.path.join(out, name + ".json")
    subprocess.run([cli, "render", scene, *flags, "--seed", str(seed), "-q", "-o", "",
                    "--exr", exr, "--stats", stats], check=True, stderr=subprocess.DEVNULL)
    with open(stats) as f:
        return exr, json.load(f)


def relmse(cli, exr, reference):
    out = subprocess.run([cli, "diff", exr, reference, "--json"], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out)["relmse"]


def interpolate(ladder, error, key):
    """ladder: [(relmse, value)] with relmse decreasing; log-log value at `error`."""
    pts = sorted(ladder, key=lambda p: -p[0])
    extrapolated = error < pts[-1][0] or error > pts[0][0]
    if error >= pts[0][0]:
        a, b = pts[0], pts[1]
    elif error <= pts[-1][0]:
        a, b = pts[-2], pts[-1]
    else:
        i = next(i for i in range(1, len(pts)) if pts[i][0] <= error)
        a, b = pts[i - 1], pts[i]
    la, lb = math.log(a[0]), math.log(b[0])
    t = 0.0 if la == lb else (math.log(error) - la) / (lb - la)
    return math.exp(math.log(a[key]) + t * (math.log(b[key]) - math.log(a[key]))), extrapolated


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--build", default="build")
    p.add_argument("--out", default="/tmp/equal-error")
    p.add_argument("--scene", required=True)
    p.add_argument("--effect", required=True, choices=sorted(RAYS_FLAG))
    p.add_argument("--uniform", required=True, help="the uniform method, e.g. stratified")
    p.add_argument("--size", default="160x120")
    p.add_argument("--common", default="", help="flags for every render")
    p.add_argument("--ladder", default="4,8,16,32,64,128,256,512,1024")
    p.add_argument("--reference-rays", type=int, default=4096)
    p.add_argument("--run", action="append", default=[], help="flags of a run to measure")
    a = p.parse_args()
    cli = os.path.join(a.build, "adaptrace")
    os.makedirs(a.out, exist_ok=True)
    width, height = a.size.split("x")
    common = ["--width", width, "--height", height, *a.common.split()]
    method = ["--" + a.effect, a.uniform]
    tag = a.scene.replace(":", "_").replace("/", "_") + "-" + a.effect
    ref_flags = common + method + [RAYS_FLAG[a.effect], str(a.reference_rays)]
    reference, _ = render(cli, a.scene, ref_flags, a.out, tag + "-reference", 99)

    ladder = []
    print(f"{a.scene} {a.effect}: {a.uniform} ladder, reference {a.uniform} "
          f"{a.reference_rays}")
    for n in a.ladder.split(","):
        exr, s = render(cli, a.scene, common + method + [RAYS_FLAG[a.effect], n], a.out,
                        f"{tag}-{a.uniform}-{n}", 1)
        e = relmse(cli, exr, reference)
        ladder.append((e, s["time_s"], s["rays"]["total"]))
        print(f"  {a.uniform:>10} {n:>5}  time {s['time_s']:7.3f} s  rays {s['rays']['total']:>10}"
              f"  relMSE {e:.3e}")
    print(f"  {'run':<58} {'time':>8} {'rays':>10} {'relMSE':>10} {'estimated':>10}"
          f" {'uniform t':>10} {'speedup':>8} {'rays x':>7}")
    for i, run in enumerate(a.run):
        exr, s = render(cli, a.scene, common + run.split(), a.out, f"{tag}-run{i}", 1)
        e = relmse(cli, exr, reference)
        t_eq, ext = interpolate(ladder, e, 1)
        r_eq, _ = interpolate(ladder, e, 2)
        est = s.get("estimated_relmse")
        est_text = f"{est:.3e}" if isinstance(est, (int, float)) else "-"
        mark = "~" if ext else " "
        print(f"  {run:<58} {s['time_s']:8.3f} {s['rays']['total']:>10} {e:10.3e} {est_text:>10}"
              f" {mark}{t_eq:9.3f} {mark}{t_eq / s['time_s']:7.2f} {mark}{r_eq / s['rays']['total']:6.2f}")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
