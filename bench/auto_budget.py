#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The automatic strategy within a frame budget, and with a maximum error, on the blunt fin
(issue 16): what `render --decimate auto --budget T` and `decimate --strategy auto --max-error E`
choose, the frame time and speed-up they reach, and the paper's full metric of the level:

  /usr/bin/python3 bench/auto_budget.py BUILD_DIR [--runs N] [--markdown FILE]

The undecimated frame (500 x 500, view 30,20, the bundled transfer function) is timed first
(median of N runs of `render --frames 6 --orbit 0`, after a warm-up frame); each budget is that
time over a wanted speed-up (1.5, 2, 2.5, 3). A chosen level is then timed the same way, and its
error measured by `polyvol error` (16 views, 500 x 500, two ramps).
"""
import json
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "examples", "data")
FIN = os.path.join(DATA, "bluntfinxyz.bin") + "+" + os.path.join(DATA, "bluntfinq.bin")
TF = os.path.join(DATA, "bluntfin_density_tf.json")
FRAME = ["--tf", TF, "--size", "500x500", "--view", "30,20"]


def run_json(polyvol, *args):
    p = subprocess.run([polyvol, *args, "--json"], capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"failed: {' '.join(args)}\n{p.stderr}")
    return json.loads(p.stdout)


def frame_ms(polyvol, runs, decimate=()):
    medians = []
    for _ in range(runs):
        j = run_json(polyvol, "render", FIN, *FRAME, "--frames", "6", "--orbit", "0", *decimate)
        medians.append(statistics.median(j["frame_seconds_all"][1:]))
    return 1e3 * statistics.median(medians)


def level_of(auto):
    """(name, strategy options, candidate) of auto's choice, from its JSON report: a paper
    strategy at its N, or the boundary refinement's own boundaries with isolated removals."""
    linear = auto["linear"]
    if "chosen_boundaries" in auto:
        b = auto["chosen_boundaries"]
        won = next(c for c in auto["candidates"] if c.get("boundaries") == b)
        args = ["user", "--boundaries", ",".join(repr(x) for x in b), "--linear", str(linear), "--isolated"]
        name = f"refined: {len(b)} boundaries ({', '.join(f'{x:.3f}' for x in b)}) + isolated linear {linear}"
        return name, args, won
    label = auto["chosen"]
    strategy = label[: -len("+linear")] if label.endswith("+linear") else label
    buckets = auto["chosen_buckets"]
    won = next(c for c in auto["candidates"] if c["strategy"] == strategy and c["buckets"] == buckets
               and c["linear"] == linear and "boundaries" not in c)
    args = [strategy, "--buckets", str(buckets)] + (["--linear", str(linear)] if linear is not None else [])
    return f"{strategy}{'+linear ' + str(linear) if linear is not None else ''} N={buckets}", args, won


def measure(polyvol, runs, full_ms, args):
    ms = frame_ms(polyvol, runs, ["--decimate", *args])
    e = run_json(polyvol, "error", FIN, "--strategy", *args)
    return ms, full_ms / ms, e["error"], e["decimation"]


def main():
    build = sys.argv[1]
    runs = int(sys.argv[sys.argv.index("--runs") + 1]) if "--runs" in sys.argv else 3
    markdown = sys.argv[sys.argv.index("--markdown") + 1] if "--markdown" in sys.argv else None
    polyvol = os.path.join(build, "cli", "polyvol")
    full_ms = frame_ms(polyvol, runs)
    rows = []
    for speedup in (1.5, 2.0, 2.5, 3.0):
        budget_ms = full_ms / speedup
        j = run_json(polyvol, "render", FIN, *FRAME, "--decimate", "auto", "--budget", f"{budget_ms:.3f}ms")
        auto = j["auto"]
        if auto["chosen"] == "none":
            rows.append((f"budget {budget_ms:.1f} ms ({speedup}x)", "none", "-", "-", "-", "-", "-", f"{auto['seconds']:.2f}"))
            continue
        name, args, won = level_of(auto)
        ms, got, err, dec = measure(polyvol, runs, full_ms, args)
        rows.append((f"budget {budget_ms:.1f} ms ({speedup}x)", name, f"{100 * dec:.1f}%",
                     f"{1e3 * won['predicted_seconds']:.1f}", f"{ms:.1f}", f"{got:.2f}x", f"{err:.4f}",
                     f"{auto['seconds']:.2f}"))
    for e_max in (0.03, 0.05, 0.08):
        j = run_json(polyvol, "decimate", FIN, "--strategy", "auto", "--max-error", str(e_max))
        name, args, _ = level_of(j["auto"])
        ms, got, err, dec = measure(polyvol, runs, full_ms, args)
        rows.append((f"max error {e_max} (judged {j['auto']['chosen_judged_error']:.4f})", name, f"{100 * dec:.1f}%", "-",
                     f"{ms:.1f}", f"{got:.2f}x", f"{err:.4f}", f"{j['auto']['seconds']:.2f}"))
    out = [f"Undecimated frame: {full_ms:.1f} ms (median of {runs} runs; {os.cpu_count()} cores; load "
           f"{os.getloadavg()[0]:.2f})", "",
           "| request | chosen | removed | predicted ms | frame ms | speed-up | x-ray error (16 views, 500 x 500) | auto s |",
           "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |"]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    text = "\n".join(out)
    print(text)
    if markdown:
        with open(markdown, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
