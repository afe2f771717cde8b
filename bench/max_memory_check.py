#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""--max-memory against measured peaks (issue 19): for each command on a mesh, the peak
resident memory of a run without a limit (/usr/bin/time), and the smallest --max-memory the
command accepts (bisection, 2% steps). The guard bounds the real peak when every limit below
the peak is refused (ratio peak / smallest accepted <= 1).

  /usr/bin/python3 bench/max_memory_check.py BUILD_DIR MESH [TF]
"""
import os
import re
import subprocess
import sys
import tempfile


def run(polyvol, args, limit=None):
    cmd = ["/usr/bin/time", "-f", "PEAK %M", polyvol] + (["--max-memory", "%dK" % limit] if limit else []) + args
    p = subprocess.run(cmd, capture_output=True, text=True)
    peak = int(re.findall(r"PEAK (\d+)", p.stderr)[-1])
    return p.returncode, peak


def main():
    build, mesh = sys.argv[1], sys.argv[2]
    polyvol = os.path.join(build, "cli", "polyvol")
    out = tempfile.mkdtemp(prefix="polyvol-maxmem-")
    tf = sys.argv[3] if len(sys.argv) > 3 else os.path.join(os.path.dirname(__file__), "block_density_tf.json")
    commands = {
        "info": ["info", mesh],
        "convert to .vtu": ["convert", mesh, os.path.join(out, "c.vtu")],
        "decimate": ["decimate", mesh, "--strategy", "features", "--buckets", "4"],
        "render 500x500": ["render", mesh, "--tf", tf, "--size", "500x500", "--out", os.path.join(out, "r.png")],
        "error (4 views, 200 px)": ["error", mesh, "--strategy", "features", "--buckets", "4", "--views", "4",
                                    "--size", "200"],
    }
    print("| command | peak, no limit | smallest accepted --max-memory | peak / smallest |")
    print("| --- | ---: | ---: | ---: |")
    for name, args in commands.items():
        code, peak = run(polyvol, args)
        assert code == 0, (name, code)
        lo, hi = 1000, 4 * peak  # KB: refused at lo, accepted at hi
        assert run(polyvol, args, hi)[0] == 0
        while hi - lo > max(64, hi // 50):
            mid = (lo + hi) // 2
            if run(polyvol, args, mid)[0] == 0:
                hi = mid
            else:
                lo = mid
        print("| %s | %.1f MB | %.1f MB | %.2f |" % (name, peak / 1e3, hi / 1e3, peak / hi), flush=True)


if __name__ == "__main__":
    main()
