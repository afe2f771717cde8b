#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Rendering at the scale of today's CFD meshes (issue 14).

Builds blocks of N^3 points split 5 tetrahedra a hexahedron (N = 60, 127, 200: 1,026,895,
10,001,880 and 39,402,995 tetrahedra) with bench/make_block_vtk.py and `polyvol
tetrahedralize`, then renders each at 500 x 500, view 30,20, with bench/block_density_tf.json
(opacity unit 0.035, about the block's diagonal / 50): colour and x-ray, full and decimated
(uniform-range N=16). Records the median frame of 5 after a warm-up frame (--frames 6
--orbit 0), the renderer's set-up, faces drawn, fragments, fragments a pixel, and the peak
resident memory of the whole command (/usr/bin/time -v). Where python3-vtk9 is installed,
VTK's ray caster renders the 1M-tetrahedron block with the same camera, transfer function
and size in the same run, and the ratio is printed.

    /usr/bin/python3 bench/render_scale.py [--build build] [--sizes 60 127 200] [--tmp /tmp]

With --before OTHER_POLYVOL it measures instead, side by side in one run, the colour frame of
each block (full, not decimated) by that binary and by this build, alternating --runs times,
and prints the medians, their ratio and whether the images are the same bits.
"""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys

TF = "bench/block_density_tf.json"


def run_render(polyvol, mesh, extra, tmp):
    args = [polyvol, "render", mesh, "--size", "500x500", "--view", "30,20", "--frames", "6", "--orbit", "0",
            "--json"] + extra
    timed = subprocess.run(["/usr/bin/time", "-v"] + args, capture_output=True, text=True, check=True)
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", timed.stderr).group(1)) * 1024
    return json.loads(timed.stdout), rss


def median_after_warmup(j):
    return statistics.median(j["frame_seconds_all"][1:])


def side_by_side(before, after, mesh, tets, runs, tmp):
    frames = {before: [], after: []}
    images = {}
    for _ in range(runs):
        for b in (before, after):
            out = os.path.join(tmp, f"polyvol_render_scale_{'before' if b == before else 'after'}.png")
            j, _ = run_render(b, mesh, ["--tf", TF, "--out", out], tmp)
            frames[b].append(median_after_warmup(j))
            with open(j["out"][0], "rb") as f:
                images[b] = f.read()
    mb, ma = statistics.median(frames[before]), statistics.median(frames[after])
    each = " ".join(f"{1e3 * x:.0f}" for x in frames[before]) + " -> " + " ".join(f"{1e3 * x:.0f}" for x in frames[after])
    print(f"| {tets:,} | {1e3 * mb:.0f} | {1e3 * ma:.0f} | {mb / ma:.2f}x | {each} | "
          f"{'yes' if images[before] == images[after] else 'NO'} |", flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--sizes", type=int, nargs="+", default=[60, 127, 200])
    ap.add_argument("--tmp", default=os.environ.get("TMPDIR", "/tmp"))
    ap.add_argument("--before", help="another polyvol binary to measure side by side with this build")
    ap.add_argument("--runs", type=int, default=3, help="with --before: runs of each binary, alternating")
    a = ap.parse_args()
    os.chdir(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    polyvol = os.path.join(a.build, "cli", "polyvol")
    meshes = {}
    if not a.before:
        print("| tets | mode | decimated | frame ms (median of 5) | set-up ms | faces drawn | fragments "
              "| fragments a pixel (mean / max) | set-ups | peak memory | bytes a tet |")
        print("| ---: | --- | --- | ---: | ---: | ---: | ---: | ---: | --- | ---: | ---: |")
    else:
        print("| tets | before: frame ms (median) | after: frame ms (median) | before / after | frames of each run, before -> after | same image |")
        print("| ---: | ---: | ---: | ---: | --- | --- |")
    for n in a.sizes:
        mesh = os.path.join(a.tmp, f"polyvol_block_{n}.vtu")
        if not os.path.exists(mesh):
            vtk_file = os.path.join(a.tmp, f"polyvol_block_{n}.vtk")
            subprocess.run([sys.executable, "bench/make_block_vtk.py", vtk_file, str(n)], check=True)
            subprocess.run([polyvol, "tetrahedralize", vtk_file, mesh], check=True, stdout=subprocess.DEVNULL)
            os.remove(vtk_file)
        meshes[n] = mesh
        tets = 5 * (n - 1) ** 3
        if a.before:
            side_by_side(a.before, polyvol, mesh, tets, a.runs, a.tmp)
            continue
        for mode, mode_args in (("colour", ["--tf", TF]), ("xray", ["--xray", "0.5,1.5"])):
            for decimated, dec_args in (("no", []), ("uniform-range 16", ["--decimate", "uniform-range", "--buckets", "16"])):
                j, rss = run_render(polyvol, mesh, mode_args + dec_args, a.tmp)
                fpp = j["fragments_per_pixel"]
                print(f"| {tets:,} | {mode} | {decimated} | {1e3 * median_after_warmup(j):.0f} | "
                      f"{1e3 * j['setup_seconds']:.0f} | {j['faces_drawn']:,} | {j['fragments']:,} | "
                      f"{fpp['mean']:.1f} / {fpp['max']} | {'kept' if j['setups_stored'] else 'per tile'} | "
                      f"{rss / 1e9:.2f} GB | {rss // tets} |", flush=True)
    if a.before:
        return
    try:
        import vtk  # noqa: F401
    except ImportError:
        return
    if 60 not in meshes:
        return
    print("\nVTK's ray caster on the 1,026,895-tetrahedron block (same camera, colour map, size), then polyvol:")
    cmd = [sys.executable, "bench/vtk_compare.py", "--tets", meshes[60], "--tf", TF, "--frames", "5", "--only", "RayCast"]
    if shutil.which("xvfb-run"):
        cmd = ["xvfb-run", "-a"] + cmd
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    print(out.strip())
    vtk_ms = float(re.search(r"median (\d+) ms", out).group(1))
    j, _ = run_render(polyvol, meshes[60], ["--tf", TF], a.tmp)
    ms = 1e3 * median_after_warmup(j)
    print(f"polyvol, same run: median {ms:.0f} ms: {vtk_ms / ms:.1f}x faster than VTK's ray caster")


if __name__ == "__main__":
    main()
